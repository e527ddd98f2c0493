// One roadmap and its all-pairs travel costs, built once, reused for many
// tasks: each machine visit of the factory (examples/factory) as its own
// task, planned on the same workspace parts. The second and later
// workspaces build no roadmap and compute no costs.
// Usage: reuse_roadmap [FACTORY_DIR]
#include <taws/taws.hpp>

#include <iostream>

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "examples/factory";
  taws::RunOptions run;
  run.map = dir / "factory.yaml";
  run.robot = {.start = {11.975, 7.975}, .radius = 0.2, .speed = 0.8};
  run.roadmap.strategy = taws::RoadmapStrategy::batch;
  run.roadmap.batch = {.nodes = 3000, .sampler = taws::SampleSequence::halton, .k = 12};
  run.densify.nodes = 0;  // keep the roadmap as built, so that every task shares it
  const taws::Value machines =
      taws::Value::map({{"file", (dir / "factory.features.yaml").string()}, {"key", "machines"}});
  run.activities.push_back({.plugin = "rcll_machine",
                            .options = taws::Value::map({{"machines", machines}, {"reach", 0.6}}),
                            .pddl_action = "use_machine"});
  run.anytime.time_limit = 5;

  taws::WorkspaceParts parts;  // empty: the first workspace builds everything
  int solved = 0;
  for (const char* activity : {"C-BS.output", "C-CS1.input", "C-CS1.output", "C-DS.input"}) {
    run.task.groups = {{.name = "visit", .activities = {activity}}};
    const taws::Workspace ws(run, {}, {}, parts);
    const bool reused = parts.roadmap.get() == &ws.roadmap() && parts.costs.get() == &ws.costs();
    parts = ws.parts();  // the roadmap, its costs and the plugins, for the next task
    const auto planner = taws::make_planner(ws);
    const taws::AnytimeResult r = taws::run_approach(taws::Approach::taws, ws, *planner);
    const taws::Solution* best = r.best_solution();
    std::cout << activity << ": " << (best ? std::to_string(best->plan.duration) + " s" : r.message) << " (roadmap of "
              << ws.roadmap().size() << " nodes and its costs " << (reused ? "reused" : "built") << ")\n";
    solved += best != nullptr;
  }
  return solved == 4 ? 0 : 1;
}
