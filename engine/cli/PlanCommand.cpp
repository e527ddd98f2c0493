// taws plan: the main job. Build (or reuse) the roadmap of a scenario, score it,
// run the anytime sampling loop with a task planner, and report the best plan.
#include <iostream>

#include "cli/Commands.h"
#include "cli/Signals.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Log.h"
#include "taws/pipeline/Approach.h"
#include "taws/pipeline/Workspace.h"
#include "taws/report/PlanReport.h"
#include "taws/scenario/Scenario.h"

namespace taws::cli {

namespace {

struct PlanOptions {
  std::string scenario, json, svg, plan, device;
  double time_limit = 0.0;
  std::uint64_t seed = 0;
  bool seed_given = false;
  bool reference = false;
  bool no_cache = false;
  bool print_scenario = false;
  std::size_t threads = 0;
  std::string planner, planner_command, planner_pddl;  // override the scenario's planner: section
};

void print_error_json(const std::string& message) {
  nlohmann::json j = {{"status", "error"}, {"message", message}};
  std::cout << j.dump() << std::endl;
}

// --planner / --planner-command / --planner-pddl replace the scenario's planner: section.
void apply_planner_options(const PlanOptions& o, Scenario& sc) {
  PlannerOptions& p = sc.run.planner;
  if (!o.planner.empty()) {
    if (o.planner == "embedded") {
      p = PlannerOptions{};
    } else {
      const auto preset = parse_planner_preset(o.planner);
      if (!preset)
        throw Error("--planner: expected embedded, popf, optic, lpg, fast-downward, enhsp or custom, got '" +
                    o.planner + "'");
      p.kind = PlannerKind::external;
      p.preset = *preset;
    }
  }
  if (!o.planner_command.empty()) {
    if (p.kind != PlannerKind::external)
      throw Error("--planner-command: needs an external planner (--planner popf, ...)");
    // A path given on the command line is relative to the current directory, not the scenario's.
    p.command = resolve_planner_command(p.preset, o.planner_command, std::filesystem::current_path());
  }
  if (!o.planner_pddl.empty()) {
    if (p.kind != PlannerKind::external) throw Error("--planner-pddl: needs an external planner (--planner popf, ...)");
    p.flavour = parse_pddl_flavour(o.planner_pddl);
    if (!p.flavour)
      fail(sc.file.string(), "planner.options.pddl",
           "expected temporal, classical or numeric, got '" + o.planner_pddl + "'");
  }
}

// The scenario with the command line's overrides applied.
Scenario scenario_for(const PlanOptions& o, const CLI::App& sub) {
  Scenario sc = load_scenario(o.scenario);
  if (sub.count("--time-limit")) {
    if (!(o.time_limit > 0)) throw Error("--time-limit: expected a positive number of seconds");
    sc.run.anytime.time_limit = o.time_limit;
  }
  if (o.seed_given) sc.run.sampler.seed = o.seed;
  if (sub.count("--device")) sc.run.device = *parse_device_request(o.device);
  if (!o.json.empty()) sc.output.json = o.json;
  if (!o.svg.empty()) sc.output.svg = o.svg;
  if (!o.plan.empty()) sc.output.plan = o.plan;
  require_output_dir(sc.output.json.string(), "output.json");
  require_output_dir(sc.output.svg.string(), "output.svg");
  require_output_dir(sc.output.plan.string(), "output.plan");
  apply_planner_options(o, sc);
  if (!o.print_scenario) {
    // No output may be written over an input of this run, nor over another output.
    RunFiles files;
    add_scenario_inputs(sc, files);
    files.add_output(sc.output.json, o.json.empty() ? "output.json" : "--json");
    files.add_output(sc.output.plan, o.plan.empty() ? "output.plan" : "--plan");
    files.add_output(sc.output.svg, o.svg.empty() ? "output.svg" : "--svg");
    if (!o.no_cache) files.add_output(sc.run.roadmap_cache, "roadmap.cache");
  }
  // A plugin call over plugins.call_limit ends the process (it cannot be stopped otherwise).
  sc.run.plugins.calls = exiting_call_policy(sc.run.plugins.calls.call_limit);
  return sc;
}

int run_plan(PlanOptions o, const CLI::App& sub) {
  set_thread_limit(o.threads);
  Scenario sc;
  try {
    sc = scenario_for(o, sub);
  } catch (const Error& e) {
    print_error_json(e.what());
    throw;
  }
  if (o.print_scenario) {
    std::cout << scenario_yaml(sc);
    return kExitOk;
  }
  // From here on SIGINT / SIGTERM stop the run: the roadmap, costs and scores
  // at their next check (nothing is written yet), the anytime loop and the
  // planner at theirs, with the best plan so far written below.
  install_stop_signals();
  const StopToken stop = process_stop().token();

  std::unique_ptr<Workspace> ws;
  try {
    ws = std::make_unique<Workspace>(sc.run, stop, WorkspaceOptions{!o.no_cache});
  } catch (const Interrupted&) {
    std::cout << nlohmann::json{{"status", "interrupted"}, {"message", "interrupted before the first plan"}}.dump()
              << std::endl;
    throw;
  } catch (const Error& e) {
    print_error_json(e.what());
    throw;
  }
  std::unique_ptr<Planner> planner;
  try {
    planner = make_planner(*ws);
  } catch (const Error& e) {
    print_error_json(e.what());
    throw;
  }
  const char* mode = o.reference ? "reference" : "taws";
  // The best plan so far stays on disk, so an interrupted run loses nothing.
  AnytimeHooks hooks;
  hooks.on_improvement = [&](const AnytimeResult& r) {
    const Solution* best = r.best_solution();
    if (!best) return;
    if (!sc.output.plan.empty()) write_file_atomic(sc.output.plan, plan_popf_text(*ws, *best));
    if (!sc.output.json.empty()) write_file_atomic(sc.output.json, run_json(*ws, r, mode).dump(2) + "\n");
  };
  const AnytimeResult result =
      run_approach(o.reference ? Approach::reference : Approach::taws, *ws, *planner, stop, hooks);
  const nlohmann::json out = run_json(*ws, result, mode);
  if (const Solution* best = result.best_solution(); best && !sc.output.plan.empty()) {
    write_file_atomic(sc.output.plan, plan_popf_text(*ws, *best));
  }
  if (!sc.output.json.empty()) write_file_atomic(sc.output.json, out.dump(2) + "\n");
  if (!sc.output.svg.empty()) write_file_atomic(sc.output.svg, plan_svg(*ws, result));
  std::cout << out.dump() << std::endl;
  if (stop.interrupted()) {
    log_warning("interrupted; the best plan found so far was kept");
    return kExitInterrupted;
  }
  if (result.status == PlanStatus::error) {
    std::fprintf(stderr, "taws: error: %s\n", printable(result.message).c_str());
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
  sub->add_option("--seed", o->seed, "Sampler seed (overrides sampler.seed)")->each([o](const std::string&) {
    o->seed_given = true;
  });
  sub->add_option("--json", o->json, "Also write the JSON report to a file");
  sub->add_option("--svg", o->svg, "Draw the map, scores, roadmap, waypoints and route");
  sub->add_option("--plan", o->plan, "Write the plan in POPF text form");
  sub->add_flag("--reference", o->reference,
                "Solve over the whole roadmap instead of samples (the optimality yardstick)");
  sub->add_flag("--no-cache", o->no_cache, "Ignore roadmap.cache");
  sub->add_flag("--print-scenario", o->print_scenario,
                "Print the scenario with every option resolved (defaults and overrides applied) as YAML, and exit");
  sub->add_option("--threads", o->threads, "Worker threads (0 = all cores)");
  sub->add_option("--planner", o->planner,
                  "embedded | popf | optic | lpg | fast-downward | enhsp | custom (overrides planner:)");
  sub->add_option("--planner-command", o->planner_command,
                  "The planner's binary, or a command template with {domain} {problem} {plan}");
  sub->add_option("--planner-pddl", o->planner_pddl, "PDDL for the external planner: temporal | classical | numeric");
  sub->add_option("--device", o->device,
                  "Where segment checks, all-pairs costs and built-in scoring run: cpu, cuda or auto "
                  "(overrides the scenario's device, default auto)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  return {sub, [o, sub] { return run_plan(*o, *sub); }};
}

}  // namespace taws::cli
