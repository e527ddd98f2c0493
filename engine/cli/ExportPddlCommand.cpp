// taws export-pddl: one waypoint sample of a scenario as PDDL for any task
// planner (ROSPlan conventions), with its ROSPlan waypoint file and the exact
// task model (model.json) that `taws validate` checks plans against.
#include <iostream>

#include "cli/Commands.h"
#include "cli/Signals.h"
#include "taws/core/Error.h"
#include "taws/core/Log.h"
#include "taws/core/Random.h"
#include "taws/pddl/PddlExport.h"
#include "taws/pipeline/Workspace.h"
#include "taws/sampling/WaypointSampler.h"
#include "taws/scenario/Scenario.h"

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
  if (o.seed_given) sc.run.sampler.seed = o.seed;
  sc.run.plugins.calls = exiting_call_policy(sc.run.plugins.calls.call_limit);
  if (o.out.empty()) throw Error("-o: expected the output directory");
  {
    RunFiles files;
    add_scenario_inputs(sc, files);
    for (const std::string& name : task_export_file_names())
      files.add_output(std::filesystem::path(o.out) / name, "-o");
    if (!o.no_cache) files.add_output(sc.run.roadmap_cache, "roadmap.cache");
  }
  const Workspace ws(sc.run, {}, WorkspaceOptions{!o.no_cache});
  const TaskSpace& space = ws.space();
  if (const std::string why = space.infeasibility(); !why.empty())
    log_warning(why + " (the exported problem has no plan)");

  // The same draw the anytime loop's first call makes for this seed and size.
  std::vector<NodeId> nodes;
  if (space.fixed_only()) {
    nodes = space.with_fixed_nodes({});
  } else if (o.waypoints == 0) {
    nodes = space.with_fixed_nodes(space.candidate_nodes());
  } else {
    const WaypointSampler sampler(ws.roadmap(), space.combined_score(), sc.run.sampler);
    if (sampler.positive_count() == 0 && space.fixed_nodes().empty())
      throw Error(sc.file.string() + ": no roadmap node has a positive combined score; nothing to sample");
    Rng rng(sc.run.sampler.seed);
    nodes = space.with_fixed_nodes(sampler.draw(o.waypoints, rng));
  }
  TaskExport task;
  task.model = space.build_model(nodes);
  task.vocabulary = ws.pddl_vocabulary();
  // Planar roadmaps keep no heading: a fixed waypoint keeps the one its file gives.
  std::vector<RosWaypoint> given;
  if (!sc.run.waypoints.file.empty() && ws.roadmap().dimension() == 2)
    given = load_waypoint_file(sc.run.waypoints.file).waypoints;
  task.waypoints = model_waypoints(ws.roadmap(), nodes, given);
  task.meta = {{"scenario", std::filesystem::absolute(sc.file).string()},
               {"seed", sc.run.sampler.seed},
               {"requested_waypoints", o.waypoints},
               {"roadmap_nodes", nodes},
               {"robot_speed", sc.run.robot.speed}};
  const auto files = write_task_export(o.out, task);
  nlohmann::json written = nlohmann::json::object();
  for (const auto& [name, bytes] : files) written[name] = bytes;
  const nlohmann::json out = {{"status", "written"},
                              {"dir", o.out},
                              {"waypoints", nodes.size()},
                              {"fixed_waypoints", space.fixed_nodes().size()},
                              {"activities", task.model.activities.size()},
                              {"files", written}};
  std::cout << out.dump() << std::endl;
  return kExitOk;
}

}  // namespace

Command add_export_pddl_command(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export-pddl", "Write one waypoint sample as PDDL (domain, problem, waypoints.yaml) for any planner");
  sub->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  sub->add_option("-o,--out", o->out, "Output directory")->required();
  sub->add_option("--waypoints", o->waypoints, "Waypoints to draw besides the start (0 = every candidate node)");
  sub->add_option("--seed", o->seed, "Sampler seed (overrides sampler.seed)")->each([o](const std::string&) {
    o->seed_given = true;
  });
  sub->add_flag("--no-cache", o->no_cache, "Ignore roadmap.cache");
  sub->add_option("--threads", o->threads, "Worker threads (0 = all cores)");
  return {sub, [o] { return run_export(*o); }};
}

}  // namespace taws::cli
