// The bundled factory delivery (examples/factory), planned from C++ alone:
// typed options, no scenario file. Usage: plan_factory [FACTORY_DIR]
#include <taws/taws.hpp>

#include <iostream>

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "examples/factory";
  taws::RunOptions run;
  run.map = dir / "factory.yaml";
  run.robot = {.start = {11.975, 7.975}, .radius = 0.2, .speed = 0.8};
  run.roadmap.strategy = taws::RoadmapStrategy::batch;
  run.roadmap.batch = {.nodes = 3000, .sampler = taws::SampleSequence::halton, .k = 12};
  const taws::Value machines =
      taws::Value::map({{"file", (dir / "factory.features.yaml").string()}, {"key", "machines"}});
  run.activities.push_back({.plugin = "rcll_machine",
                            .options = taws::Value::map({{"machines", machines}, {"reach", 0.6}}),
                            .pddl_action = "use_machine"});
  run.task.groups = {{.name = "delivery", .activities = {"C-BS.output", "C-CS1.input", "C-CS1.output", "C-DS.input"}}};
  run.task.precedence = {
      {"C-BS.output", "C-CS1.input"}, {"C-CS1.input", "C-CS1.output"}, {"C-CS1.output", "C-DS.input"}};
  run.anytime.time_limit = 10;

  const taws::Workspace ws(run);
  const auto planner = taws::make_planner(ws);
  const taws::AnytimeResult result = taws::run_approach(taws::Approach::taws, ws, *planner);
  if (const taws::Solution* best = result.best_solution()) {
    std::cout << taws::plan_popf_text(ws, *best);
    return 0;
  }
  std::cerr << "no plan: " << result.message << "\n";
  return 1;
}
