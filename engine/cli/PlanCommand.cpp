// taws plan: the main job. Build (or reuse) the roadmap of a scenario, score it,
// run the anytime sampling loop with a task planner, and report the best plan.
#include <iostream>

#include "taws/anytime/AnytimeLoop.h"
#include "cli/Commands.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Interrupt.h"
#include "taws/core/Log.h"
#include "taws/pddl/PddlExport.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/planners/ExternalPlanner.h"
#include "taws/report/PlanReport.h"
#include "taws/scenario/Scenario.h"
#include "taws/pipeline/Workspace.h"

namespace taws::cli {

namespace {

std::atomic<bool>& interrupted = interrupt_flag();

struct PlanOptions {
  std::string scenario, json, svg, plan, device;
  double time_limit = 0.0;
  std::uint64_t seed = 0;
  bool seed_given = false;
  bool reference = false;
  bool no_cache = false;
  std::size_t threads = 0;
  std::string planner, planner_command, planner_pddl;  // override the scenario's planner: section
};

void print_error_json(const std::string& message) {
  nlohmann::json j = {{"status", "error"}, {"message", message}};
  std::cout << j.dump() << std::endl;
}

// --planner / --planner-command / --planner-pddl replace the scenario's planner: section.
void apply_planner_options(const PlanOptions& o, Scenario& sc) {
  if (!o.planner.empty()) {
    if (o.planner == "embedded") {
      sc.planner = PlannerSettings{};
    } else {
      if (!parse_planner_preset(o.planner))
        throw Error("--planner: expected embedded, popf, optic, lpg, fast-downward, enhsp or custom, got '" +
                    o.planner + "'");
      sc.planner.kind = "external";
      sc.planner.preset = o.planner;
    }
  }
  if (!o.planner_command.empty()) {
    if (sc.planner.kind != "external")
      throw Error("--planner-command: needs an external planner (--planner popf, ...)");
    // A path given on the command line is relative to the current directory, not the scenario's.
    const bool binary_only =
        sc.planner.preset != "custom" && o.planner_command.find('{') == std::string::npos;
    sc.planner.command =
        binary_only && o.planner_command.find('/') != std::string::npos
            ? std::filesystem::absolute(o.planner_command).lexically_normal().string()
            : o.planner_command;
  }
  if (!o.planner_pddl.empty()) {
    if (sc.planner.kind != "external")
      throw Error("--planner-pddl: needs an external planner (--planner popf, ...)");
    YAML::Node options = sc.planner.options && sc.planner.options.IsMap()
                             ? YAML::Clone(sc.planner.options)
                             : YAML::Node(YAML::NodeType::Map);
    options["pddl"] = o.planner_pddl;
    sc.planner.options = options;
  }
}

int run_plan(PlanOptions o, const CLI::App& sub) {
  set_thread_limit(o.threads);
  Scenario sc;
  try {
    sc = load_scenario(o.scenario);
    if (sub.count("--time-limit")) {
      if (!(o.time_limit > 0)) throw Error("--time-limit: expected a positive number of seconds");
      sc.anytime.time_limit = o.time_limit;
    }
    if (o.seed_given) sc.sampler.seed = o.seed;
    if (sub.count("--device")) sc.device = o.device;
    if (!o.json.empty()) sc.output.json = o.json;
    if (!o.svg.empty()) sc.output.svg = o.svg;
    if (!o.plan.empty()) sc.output.plan = o.plan;
    require_output_dir(sc.output.json.string(), "output.json");
    require_output_dir(sc.output.svg.string(), "output.svg");
    require_output_dir(sc.output.plan.string(), "output.plan");
    apply_planner_options(o, sc);
  } catch (const Error& e) {
    print_error_json(e.what());
    throw;
  }
  // From here on SIGINT / SIGTERM stop the run: the roadmap, costs and scores
  // at their next check (nothing is written yet), the anytime loop and the
  // planner at theirs, with the best plan so far written below.
  install_interrupt_handlers();

  std::unique_ptr<Workspace> ws;
  try {
    ws = std::make_unique<Workspace>(sc, WorkspaceOptions{!o.no_cache});
  } catch (const Interrupted&) {
    std::cout << nlohmann::json{{"status", "interrupted"}, {"message", "interrupted before the first plan"}}.dump()
              << std::endl;
    throw;
  } catch (const Error& e) {
    print_error_json(e.what());
    throw;
  }
  std::unique_ptr<Planner> chosen;
  try {
    chosen = make_planner(sc.planner, pddl_vocabulary(*ws), sc.file.string(), sc.base_dir);
  } catch (const Error& e) {
    print_error_json(e.what());
    throw;
  }
  Planner& planner = *chosen;
  AnytimeResult result;
  // The best plan so far stays on disk, so an interrupted run loses nothing.
  const auto keep_best = [&](const AnytimeResult& r) {
    const Solution* best = r.best_solution();
    if (!best) return;
    if (!sc.output.plan.empty()) write_file_atomic(sc.output.plan, plan_popf_text(*ws, *best));
    if (!sc.output.json.empty()) write_file_atomic(sc.output.json, run_json(*ws, r, o.reference ? "reference" : "taws").dump(2) + "\n");
  };
  if (o.reference) {
    result = run_reference(*ws, planner, sc.anytime.time_limit, &interrupted);
  } else {
    AnytimeOptions ao;
    ao.settings = sc.anytime;
    ao.sampler = sc.sampler;
    ao.on_improvement = keep_best;
    ao.interrupt = &interrupted;
    result = run_anytime(*ws, planner, ao);
  }
  const nlohmann::json out = run_json(*ws, result, o.reference ? "reference" : "taws");
  if (const Solution* best = result.best_solution(); best && !sc.output.plan.empty()) {
    write_file_atomic(sc.output.plan, plan_popf_text(*ws, *best));
  }
  if (!sc.output.json.empty()) write_file_atomic(sc.output.json, out.dump(2) + "\n");
  if (!sc.output.svg.empty()) write_file_atomic(sc.output.svg, plan_svg(*ws, result));
  std::cout << out.dump() << std::endl;
  if (interrupted.load()) {
    log_warning("interrupted; the best plan found so far was kept");
    return kExitInterrupted;
  }
  if (result.status == PlanStatus::error) {
    std::fprintf(stderr, "taws: error: %s\n", result.message.c_str());
    return kExitBadInput;
  }
  return result.status == PlanStatus::solved ? kExitOk : kExitFailure;
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand("plan", "Sample task-aware waypoints and plan (the main job)");
  sub->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  sub->add_option("--time-limit", o->time_limit, "Total seconds, roadmap included (overrides anytime.time_limit)");
  sub->add_option("--seed", o->seed, "Sampler seed (overrides sampler.seed)")->each([o](const std::string&) { o->seed_given = true; });
  sub->add_option("--json", o->json, "Also write the JSON report to a file");
  sub->add_option("--svg", o->svg, "Draw the map, scores, roadmap, waypoints and route");
  sub->add_option("--plan", o->plan, "Write the plan in POPF text form");
  sub->add_flag("--reference", o->reference, "Solve over the whole roadmap instead of samples (the optimality yardstick)");
  sub->add_flag("--no-cache", o->no_cache, "Ignore roadmap.cache");
  sub->add_option("--threads", o->threads, "Worker threads (0 = all cores)");
  sub->add_option(
      "--planner", o->planner,
      "embedded | popf | optic | lpg | fast-downward | enhsp | custom (overrides planner:)");
  sub->add_option("--planner-command", o->planner_command,
                  "The planner's binary, or a command template with {domain} {problem} {plan}");
  sub->add_option("--planner-pddl", o->planner_pddl,
                  "PDDL for the external planner: temporal | classical | numeric");
  sub->add_option("--device", o->device, "Where segment checks, all-pairs costs and built-in scoring run: cpu, cuda or auto "
                                         "(overrides the scenario's device, default auto)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  return {sub, [o, sub] { return run_plan(*o, *sub); }};
}

}  // namespace taws::cli
