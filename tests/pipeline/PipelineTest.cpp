// The engine as a library: runs described by typed options in code, stages
// used alone, parts reused between workspaces, a long plan stopped from
// another thread, and scenario files printed back as the options they hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "support/TestSupport.h"
#include "taws/map/MapIO.h"
#include "taws/pipeline/Approach.h"
#include "taws/pipeline/Workspace.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/report/PlanReport.h"
#include "taws/scenario/Scenario.h"

namespace taws {
namespace {

using Clock = std::chrono::steady_clock;

// A 10 m x 6 m room with three doughnuts to inspect, as typed options and as the equivalent scenario text.
class PipelineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    save_ros_map(
        test::make_grid(200, 120, 0.05, {{0, 0, 200, 2}, {0, 118, 200, 120}, {0, 0, 2, 120}, {198, 0, 200, 120}}),
        dir_ / "room.yaml");
  }

  RunOptions options() const {
    RunOptions run;
    run.origin = "room options";
    run.map = dir_ / "room.yaml";
    run.robot.start = {1.0, 1.0};
    run.roadmap.strategy = RoadmapStrategy::batch;
    run.roadmap.batch = {.nodes = 800, .k = 10, .seed = 3};
    Value instances = Value::list();
    for (const auto& [name, x, y] : {std::tuple{"a", 3.0, 3.0}, {"b", 7.0, 2.0}, {"c", 8.0, 4.5}})
      instances.push_back(Value::map({{"name", name}, {"x", x}, {"y", y}}));
    run.activities.push_back({.plugin = "ring",
                              .name = "d",
                              .options = Value::map({{"line_of_sight", false}, {"instances", instances}}),
                              .pddl_action = "do_ring"});
    run.task.groups = {{.name = "all", .activities = {"a", "b", "c"}}};
    run.sampler.separation_radius = 0.0;
    run.anytime.time_limit = 60;
    run.anytime.max_calls = 6;
    run.anytime.stop_when_optimal = false;
    return run;
  }

  std::string scenario_text() const {
    return "map: room.yaml\nrobot: {start: [1.0, 1.0]}\n"
           "roadmap: {strategy: batch, nodes: 800, k: 10, seed: 3}\n"
           "activities:\n  - plugin: ring\n    name: d\n    options:\n      line_of_sight: false\n"
           "      instances: [{name: a, x: 3, y: 3}, {name: b, x: 7, y: 2}, {name: c, x: 8, y: 4.5}]\n"
           "task: {groups: [{name: all, activities: [a, b, c]}]}\n"
           "sampler: {separation_radius: 0.0}\n"
           "anytime: {time_limit: 60, max_calls: 6, stop_when_optimal: false}\n";
  }

  static std::string plan_text(const Workspace& ws) {
    EmbeddedPlanner planner;
    const AnytimeResult r = run_approach(Approach::taws, ws, planner);
    EXPECT_EQ(r.status, PlanStatus::solved) << r.message;
    return r.best_solution() ? plan_popf_text(ws, *r.best_solution()) : std::string();
  }

  test::TempDir dir_;
};

TEST_F(PipelineTest, OptionsInCodePlanExactlyAsTheEquivalentScenarioFile) {
  test::write_text(dir_ / "s.yaml", scenario_text());
  const Workspace from_code(options());
  const Workspace from_file(load_scenario(dir_ / "s.yaml").run);
  const std::string a = plan_text(from_code), b = plan_text(from_file);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_EQ(from_code.roadmap().size(), from_file.roadmap().size());
}

TEST_F(PipelineTest, AWorkspaceBuiltFromAnothersPartsSharesItsRoadmapAndCostsAndPlansTheSame) {
  const Workspace first(options());
  RunOptions other = options();
  other.task.groups = {{.name = "two", .activities = {"a", "c"}}};
  const Workspace reused(other, {}, {}, first.parts());
  EXPECT_EQ(&reused.roadmap(), &first.roadmap());
  EXPECT_EQ(&reused.costs(), &first.costs());
  EXPECT_EQ(&reused.plugins(), &first.plugins());
  const Workspace fresh(other);
  EXPECT_EQ(plan_text(reused), plan_text(fresh));
  // A roadmap a caller brings with costs of another roadmap: the costs are computed again.
  WorkspaceParts mixed = first.parts();
  mixed.roadmap = std::make_shared<const Roadmap>(first.roadmap());
  const Workspace recomputed(other, {}, {}, mixed);
  EXPECT_NE(&recomputed.costs(), &first.costs());
  EXPECT_EQ(recomputed.costs().cost(0, 5), first.costs().cost(0, 5));
}

TEST_F(PipelineTest, StagesUsedAloneMakeATaskSpaceTheLoopPlansOn) {
  const RunOptions run = options();
  const Scene scene = load_scene(run, DeviceKind::cpu);
  bool from_cache = true;
  const Roadmap roadmap = load_or_build_roadmap(*scene.checker, run, {}, false, &from_cache);
  EXPECT_FALSE(from_cache);
  const TravelCosts costs(roadmap);
  const PluginSet plugins(run, *scene.checker);
  const RoadmapScores scores = score_roadmap(roadmap, plugins, DeviceKind::cpu);
  const ResolvedTask task = resolve_task(run.task, activity_names(scores), run.origin);
  TaskSpace::Parts parts;
  parts.checker = scene.checker.get();
  parts.roadmap = &roadmap;
  parts.costs = &costs;
  parts.activity_plugins = plugins.activity_views();
  parts.scores = &scores;
  parts.task = &task;
  const TaskSpace space(parts);
  EXPECT_EQ(space.infeasibility(), "");
  EmbeddedPlanner planner;
  const AnytimeResult r = run_anytime(space, planner, run.anytime, run.sampler);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_EQ(r.calls.size(), 6u);
  EXPECT_STREQ(to_string(r.stop_reason), "call limit");
  // Parts that do not fit together are refused.
  const TravelCosts other(Roadmap(2, {0.0, 0.0, 1.0, 0.0}, {{0, 1, 1.0f}}, 0));
  parts.costs = &other;
  EXPECT_THROW(TaskSpace{parts}, Error);
}

TEST_F(PipelineTest, ALongPlanStopsWithin50MillisecondsOfARequestFromAnotherThread) {
  RunOptions run = options();
  run.anytime.max_calls = 0;
  run.anytime.stagnation_calls = 0;
  run.anytime.time_limit = 120;
  const Workspace ws(run);
  EmbeddedPlanner planner;
  std::vector<double> latency_ms;
  for (int trial = 0; trial < 5; ++trial) {
    const StopSource stop;
    Clock::time_point requested{};
    std::thread requester([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(200 + 50 * trial));
      requested = Clock::now();
      stop.request_stop();
    });
    const AnytimeResult r = run_approach(Approach::taws, ws, planner, stop.token());
    const Clock::time_point returned = Clock::now();
    requester.join();
    EXPECT_STREQ(to_string(r.stop_reason), "interrupted");
    EXPECT_EQ(r.status, PlanStatus::solved) << "the best plan so far is kept";
    latency_ms.push_back(std::chrono::duration<double, std::milli>(returned - requested).count());
  }
  std::sort(latency_ms.begin(), latency_ms.end());
  // Judged by the median over five requests at different moments of the run
  // (a loaded machine may delay one), and a bound on the slowest.
  EXPECT_LT(latency_ms[2], 50.0 * test::kTimeScale) << "median of five";
  EXPECT_LT(latency_ms.back(), 250.0 * test::kTimeScale) << "slowest of five";
}

TEST_F(PipelineTest, AStopRequestedDuringTheBuildInterruptsTheWorkspace) {
  RunOptions run = options();
  run.roadmap.batch.nodes = 200000;
  const StopSource stop;
  std::thread requester([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop.request_stop();
  });
  const Clock::time_point start = Clock::now();
  EXPECT_THROW(Workspace(run, stop.token()), Interrupted);
  requester.join();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 5.0 * test::kTimeScale);
}

TEST_F(PipelineTest, APrintedScenarioReadsBackToTheSameOptionsAndPlan) {
  test::write_text(dir_ / "s.yaml",
                   scenario_text() +
                       "preferences:\n  - plugin: zone\n    options:\n      regions:\n"
                       "        - {name: '007', kind: hard, shape: disc, x: 3, y: 4.3, radius: 0.6}\n");
  const Scenario sc = load_scenario(dir_ / "s.yaml");
  const std::string printed = scenario_yaml(sc);
  test::write_text(dir_ / "printed.yaml", printed);
  const Scenario back = load_scenario(dir_ / "printed.yaml");
  EXPECT_EQ(scenario_yaml(back), printed);
  // A quoted text value that reads like a number stays text.
  EXPECT_EQ(back.run.preferences[0].options.find("regions")->items()[0].find("name")->type(), Value::Type::text);
  EXPECT_EQ(plan_text(Workspace(back.run)), plan_text(Workspace(sc.run)));
}

}  // namespace
}  // namespace taws
