// taws export-pddl: one waypoint sample of a scenario as PDDL for any task
// planner (ROSPlan conventions), with its ROSPlan waypoint file and the exact
// task model (model.json) that `taws validate` checks plans against.
#include <iostream>

#include "cli/Commands.h"
#include "taws/core/Error.h"
#include "taws/core/Log.h"
#include "taws/core/Random.h"
#include "taws/pddl/PddlExport.h"
#include "taws/sampling/WaypointSampler.h"
#include "taws/scenario/Scenario.h"
#include "taws/pipeline/Workspace.h"

namespace taws::cli {

namespace {

// Waypoints drawn when --waypoints is not given (plus the start and any fixed ones).
constexpr std::size_t kDefaultWaypoints = 10;

struct ExportOptions {
  std::string scenario, out;
  std::size_t waypoints = kDefaultWaypoints;
  std::uint64_t seed = 0;
  bool seed_given = false;
  bool no_cache = false;
  std::size_t threads = 0;
};

int run_export(const ExportOptions& o) {
  set_thread_limit(o.threads);
  Scenario sc = load_scenario(o.scenario);
  if (o.seed_given) sc.sampler.seed = o.seed;
  if (o.out.empty()) throw Error("-o: expected the output directory");
  Workspace ws(sc, WorkspaceOptions{!o.no_cache});
  if (const std::string why = ws.infeasibility(); !why.empty())
    log_warning(why + " (the exported problem has no plan)");

  // The same draw the anytime loop's first call makes for this seed and size.
  std::vector<NodeId> nodes;
  if (ws.fixed_only()) {
    nodes = ws.with_fixed_nodes({});
  } else if (o.waypoints == 0) {
    nodes = ws.with_fixed_nodes(ws.candidate_nodes());
  } else {
    SamplerOptions so;
    so.separation_radius = sc.sampler.separation_radius;
    so.suppression = sc.sampler.suppression;
    so.uniform_fallback = sc.sampler.uniform_fallback;
    const WaypointSampler sampler(ws.roadmap(), ws.combined_score(), so);
    if (sampler.positive_count() == 0 && ws.fixed_nodes().empty())
      throw Error(sc.file.string() +
                  ": no roadmap node has a positive combined score; nothing to sample");
    Rng rng(sc.sampler.seed);
    nodes = ws.with_fixed_nodes(sampler.draw(o.waypoints, rng));
  }
  TaskExport task;
  task.model = ws.build_model(nodes);
  task.vocabulary = pddl_vocabulary(ws);
  task.waypoints = model_waypoints(ws, nodes);
  task.meta = {{"scenario", std::filesystem::absolute(sc.file).string()},
               {"seed", sc.sampler.seed},
               {"requested_waypoints", o.waypoints},
               {"roadmap_nodes", nodes},
               {"robot_speed", sc.speed}};
  const auto files = write_task_export(o.out, task);
  nlohmann::json written = nlohmann::json::object();
  for (const auto& [name, bytes] : files) written[name] = bytes;
  const nlohmann::json out = {{"status", "written"},
                              {"dir", o.out},
                              {"waypoints", nodes.size()},
                              {"fixed_waypoints", ws.fixed_nodes().size()},
                              {"activities", task.model.activities.size()},
                              {"files", written}};
  std::cout << out.dump() << std::endl;
  return kExitOk;
}

}  // namespace

Command add_export_pddl_command(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export-pddl",
      "Write one waypoint sample as PDDL (domain, problem, waypoints.yaml) for any planner");
  sub->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  sub->add_option("-o,--out", o->out, "Output directory")->required();
  sub->add_option("--waypoints", o->waypoints,
                  "Waypoints to draw besides the start (0 = every candidate node)");
  sub->add_option("--seed", o->seed, "Sampler seed (overrides sampler.seed)")
      ->each([o](const std::string&) { o->seed_given = true; });
  sub->add_flag("--no-cache", o->no_cache, "Ignore roadmap.cache");
  sub->add_option("--threads", o->threads, "Worker threads (0 = all cores)");
  return {sub, [o] { return run_export(*o); }};
}

}  // namespace taws::cli
