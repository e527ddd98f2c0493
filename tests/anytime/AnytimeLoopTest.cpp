#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <deque>

#include "support/TestSupport.h"
#include "taws/anytime/AnytimeLoop.h"
#include "taws/anytime/Baselines.h"
#include "taws/anytime/Refinement.h"
#include "taws/map/MapIO.h"
#include "taws/pipeline/Workspace.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/plugins/RoadmapScores.h"
#include "taws/report/PlanReport.h"
#include "taws/scenario/Scenario.h"

namespace taws {
namespace {

// A 10 m x 6 m room with three doughnuts to inspect and a hard zone.
class AnytimeFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    save_ros_map(
        test::make_grid(200, 120, 0.05, {{0, 0, 200, 2}, {0, 118, 200, 120}, {0, 0, 2, 120}, {198, 0, 200, 120}}),
        dir_ / "room.yaml");
  }
  RunOptions scenario(const std::string& extra = "", bool preferences = false) const {
    std::string text =
        "map: room.yaml\nrobot: {start: [1.0, 1.0]}\n"
        "roadmap: {strategy: batch, nodes: 800, k: 10, seed: 3}\n"
        "activities:\n  - plugin: ring\n    name: d\n    options:\n      line_of_sight: false\n"
        "      instances: [{name: a, x: 3, y: 3}, {name: b, x: 7, y: 2}, {name: c, x: 8, y: 4.5}]\n"
        "task: {groups: [{name: all, activities: [a, b, c]}]}\n"
        "sampler: {separation_radius: 0.0}\n";
    if (preferences) {
      text +=
          "preferences:\n  - plugin: zone\n    options:\n      regions:\n"
          "        - {name: keep_out, kind: hard, shape: disc, x: 3, y: 4.3, radius: 0.6}\n"
          "        - {name: quiet, kind: soft, shape: disc, x: 7, y: 0.8, radius: 0.5, profile: epsilon, epsilon: "
          "0.4}\n";
    }
    return parse_scenario(text + extra, dir_ / "s.yaml").run;
  }
  // The loop with the embedded planner and the scenario's settings.
  static AnytimeResult run_loop(const Workspace& ws) {
    EmbeddedPlanner planner;
    return run_anytime(ws.space(), planner, ws.options().anytime, ws.options().sampler);
  }
  test::TempDir dir_;
};

// A planner that returns scripted statuses and records the model sizes it saw.
class ScriptedPlanner final : public Planner {
 public:
  explicit ScriptedPlanner(std::deque<PlanStatus> script) : script_(std::move(script)) {}
  std::string name() const override { return "scripted"; }
  PlannerResult solve(const TaskModel& model, const StopToken& stop) override {
    sizes.push_back(model.waypoint_count());
    PlannerResult r;
    r.status = script_.empty() ? PlanStatus::timeout : script_.front();
    if (!script_.empty()) script_.pop_front();
    if (r.status == PlanStatus::solved) {
      // Any valid plan will do: let the real planner make one.
      r = EmbeddedPlanner().solve(model, stop);
      if (r.status != PlanStatus::solved) r.status = PlanStatus::unsolvable;
      r.optimal = false;
    }
    return r;
  }
  std::vector<std::size_t> sizes;

 private:
  std::deque<PlanStatus> script_;
};

TEST_F(AnytimeFixture, SizeGrowsAfterPlansAndUnsolvableAndShrinksAfterTimeouts) {
  Workspace ws(scenario("anytime: {initial_size: 9, step: 4, time_limit: 30}\n"));
  ScriptedPlanner planner({PlanStatus::unsolvable, PlanStatus::solved, PlanStatus::timeout, PlanStatus::timeout,
                           PlanStatus::timeout, PlanStatus::timeout, PlanStatus::solved, PlanStatus::error,
                           PlanStatus::error, PlanStatus::error});
  const AnytimeResult r = run_anytime(ws.space(), planner, ws.options().anytime, ws.options().sampler);
  // Requested k: 9 -> (unsolvable) 13 -> (solved) 17 -> (timeout) 13 -> 9 -> 5 -> 1 -> (solved) 5 -> error
  // (k kept) 5 -> error 5 -> error: three planner errors in a row end the loop.
  std::vector<std::size_t> requested;
  for (const auto& c : r.calls) requested.push_back(c.requested);
  EXPECT_EQ(requested, (std::vector<std::size_t>{9, 13, 17, 13, 9, 5, 1, 5, 5, 5}));
  // Each model holds the start plus the drawn nodes.
  for (std::size_t i = 0; i < r.calls.size(); ++i) EXPECT_EQ(planner.sizes[i], r.calls[i].waypoints);
  // The plans found before the errors are kept.
  EXPECT_EQ(r.status, PlanStatus::solved);
  EXPECT_STREQ(to_string(r.stop_reason), "planner errors");
  EXPECT_FALSE(r.solutions.empty());
}

TEST_F(AnytimeFixture, OnePlannerErrorDoesNotEndTheRunButRepeatedErrorsDo) {
  Workspace ws(scenario("anytime: {initial_size: 13, step: 2, time_limit: 30}\n"));
  // An error between good calls is passed over; three in a row with no plan end the run as an error.
  ScriptedPlanner planner({PlanStatus::error, PlanStatus::solved, PlanStatus::error, PlanStatus::error,
                           PlanStatus::unsolvable, PlanStatus::error, PlanStatus::error, PlanStatus::error});
  const AnytimeResult r = run_anytime(ws.space(), planner, ws.options().anytime, ws.options().sampler);
  EXPECT_EQ(r.calls.size(), 8u);
  ASSERT_EQ(r.calls[1].status, PlanStatus::solved);
  EXPECT_EQ(r.status, PlanStatus::solved);
  EXPECT_STREQ(to_string(r.stop_reason), "planner errors");
  ScriptedPlanner failing({PlanStatus::error, PlanStatus::error, PlanStatus::error});
  const AnytimeResult f = run_anytime(ws.space(), failing, ws.options().anytime, ws.options().sampler);
  EXPECT_EQ(f.calls.size(), 3u);
  EXPECT_EQ(f.status, PlanStatus::error);
  EXPECT_TRUE(f.solutions.empty());
}

TEST_F(AnytimeFixture, TimeoutsNeverShrinkBelowOne) {
  Workspace ws(scenario("anytime: {initial_size: 2, step: 4, time_limit: 30}\n"));
  ScriptedPlanner planner({PlanStatus::timeout, PlanStatus::timeout, PlanStatus::timeout, PlanStatus::error,
                           PlanStatus::error, PlanStatus::error});
  const AnytimeResult r = run_anytime(ws.space(), planner, ws.options().anytime, ws.options().sampler);
  std::vector<std::size_t> requested;
  for (const auto& c : r.calls) requested.push_back(c.requested);
  EXPECT_EQ(requested, (std::vector<std::size_t>{2, 1, 1, 1, 1, 1}));
}

TEST_F(AnytimeFixture, SolutionsAreTimeStampedFromTheStartRoadmapIncluded) {
  Workspace ws(scenario("anytime: {time_limit: 5}\n"));
  EmbeddedPlanner planner;
  const AnytimeResult r = run_anytime(ws.space(), planner, ws.options().anytime, ws.options().sampler);
  ASSERT_EQ(r.status, PlanStatus::solved);
  EXPECT_STREQ(to_string(r.stop_reason), "optimal");
  EXPECT_TRUE(r.proven_optimal);
  const double build = ws.phases().roadmap + ws.phases().apsp + ws.phases().scoring;
  double last = 0.0;
  for (const Solution& s : r.solutions) {
    EXPECT_GE(s.seconds, build);
    EXPECT_GE(s.seconds, last);
    last = s.seconds;
  }
  // Proven optimal on the whole candidate set: the reference can do no better
  // on the roadmap, and the refinement off the roadmap only shortens it.
  const AnytimeResult ref = run_reference(ws.space(), planner, ws.clock().seconds() + 10);
  ASSERT_EQ(ref.status, PlanStatus::solved);
  double best_on_roadmap = 1e300;
  for (const Solution& s : r.solutions)
    if (s.configs.empty()) best_on_roadmap = std::min(best_on_roadmap, s.plan.duration);
  EXPECT_NEAR(best_on_roadmap, ref.best_solution()->plan.duration, 1e-6);
  EXPECT_TRUE(r.refined);
  EXPECT_LT(r.best_solution()->plan.duration, ref.best_solution()->plan.duration);
}

// The scores of a solution's waypoints, evaluated by the workspace's plugins at their configurations.
RoadmapScores scores_at(const Workspace& ws, const Solution& s) {
  return ws.space().score_points(Roadmap(ws.roadmap().dimension(), solution_configs(ws.space(), s), {}, 0));
}

TEST_F(AnytimeFixture, HardConstraintsAreNeverViolatedAndPenaltiesCount) {
  Workspace ws(scenario("anytime: {time_limit: 5}\n", true));
  const AnytimeResult r = run_loop(ws);
  ASSERT_EQ(r.status, PlanStatus::solved);
  for (const Solution& s : r.solutions) {
    // Roadmap nodes, or the configurations of a refined plan, scored by the same plugins.
    const std::vector<double> configs = solution_configs(ws.space(), s);
    const RoadmapScores at = scores_at(ws, s);
    EXPECT_EQ(hard_violations(ws.space(), s), 0u);
    for (const PlanStep& step : s.plan.steps) {
      if (step.kind != PlanStep::Kind::act) continue;
      EXPECT_TRUE(at.may_dwell(step.to));
      const double dx = configs[2 * step.to] - 3.0, dy = configs[2 * step.to + 1] - 4.3;
      EXPECT_GT(dx * dx + dy * dy, 0.6 * 0.6) << "stopped inside the keep-out disc";
    }
    // The penalty is Eq. 2: seconds spent at each stop times the sum of (1 - f).
    double expected = 0.0;
    for (const PlanStep& step : s.plan.steps)
      if (step.kind == PlanStep::Kind::act) expected += step.duration * at.penalty_rate(step.to);
    EXPECT_NEAR(s.plan.penalty, expected, 1e-4);
  }
}

TEST_F(AnytimeFixture, RefinedPlansAreValidMotionsToStopsThatEnableTheirActivities) {
  Workspace ws(scenario("anytime: {time_limit: 5}\n", true));
  const AnytimeResult r = run_loop(ws);
  ASSERT_EQ(r.status, PlanStatus::solved);
  ASSERT_TRUE(r.refined);
  const Solution& best = *r.best_solution();
  ASSERT_TRUE(best.nodes.empty());
  const std::vector<double>& c = best.configs;
  const RoadmapScores at = scores_at(ws, best);
  std::size_t g = 0;
  double go_seconds = 0.0, route_metres = 0.0;
  for (const PlanStep& step : best.plan.steps) {
    if (step.kind == PlanStep::Kind::act) {
      bool enabled = false;
      for (const NodeValue& v : at.activity_nodes(ws.task().relevant[step.activity]))
        if (v.node == step.to && v.value > ws.options().sampler.enable_threshold) enabled = true;
      EXPECT_TRUE(enabled) << "activity " << step.activity << " at stop " << step.to;
      EXPECT_TRUE(at.may_dwell(step.to));
      continue;
    }
    ASSERT_LT(g, best.routes.size());
    const std::vector<double>& route = best.routes[g++];
    ASSERT_GE(route.size(), 4u);
    // From the stop to the stop, through valid straight motions.
    EXPECT_EQ(route[0], c[2 * step.from]);
    EXPECT_EQ(route[1], c[2 * step.from + 1]);
    EXPECT_EQ(route[route.size() - 2], c[2 * step.to]);
    EXPECT_EQ(route[route.size() - 1], c[2 * step.to + 1]);
    const std::size_t legs = route.size() / 2 - 1;
    std::vector<std::uint8_t> ok(legs);
    ws.checker().check_motions({route.data(), 2 * legs}, {route.data() + 2, 2 * legs}, ok);
    for (std::size_t k = 0; k < legs; ++k) {
      EXPECT_TRUE(ok[k]) << "route segment " << k << " of goto " << g;
      route_metres += std::hypot(route[2 * k + 2] - route[2 * k], route[2 * k + 3] - route[2 * k + 1]);
    }
    go_seconds += step.duration;
  }
  EXPECT_EQ(g, best.routes.size());
  EXPECT_NEAR(go_seconds * ws.options().robot.speed, route_metres, 1e-4 * std::max(1.0, route_metres));
  EXPECT_NEAR(plan_distance(ws, best), route_metres, 1e-6 * std::max(1.0, route_metres));
}

TEST_F(AnytimeFixture, RefinementShortensTheRoadmapOptimumAcrossRoadmapSeeds) {
  // The roadmap's optimum is bound to its nodes; off them the same plan gets
  // shorter. Judged over several roadmaps: never longer, shorter on most.
  int shorter = 0, longer = 0;
  for (int seed = 1; seed <= 5; ++seed) {
    RunOptions sc = scenario("anytime: {time_limit: 5}\n");
    sc.roadmap.batch.seed = std::uint64_t(seed);
    Workspace ws(std::move(sc));
    EmbeddedPlanner planner;
    const AnytimeResult r = run_loop(ws);
    const AnytimeResult ref = run_reference(ws.space(), planner, ws.clock().seconds() + 10);
    ASSERT_EQ(r.status, PlanStatus::solved);
    ASSERT_EQ(ref.status, PlanStatus::solved);
    const double got = r.best_solution()->plan.duration, optimum = ref.best_solution()->plan.duration;
    shorter += got < optimum - 1e-6;
    longer += got > optimum + 1e-6;
  }
  EXPECT_EQ(longer, 0);
  EXPECT_GE(shorter, 4);
}

TEST_F(AnytimeFixture, RefinementIsTheSameWithOneOrTwoThreadsAndCanBeTurnedOff) {
  const auto run = [&](std::size_t threads, const std::string& extra) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    Workspace ws(scenario("anytime: {time_limit: 5" + extra + "}\n", true));
    return run_loop(ws);
  };
  const AnytimeResult one = run(1, ""), two = run(2, "");
  ASSERT_TRUE(one.refined);
  EXPECT_EQ(one.best_solution()->plan.duration, two.best_solution()->plan.duration);
  EXPECT_EQ(one.best_solution()->configs, two.best_solution()->configs);
  const AnytimeResult off = run(2, ", refine: false");
  EXPECT_FALSE(off.refined);
  for (const Solution& s : off.solutions) EXPECT_TRUE(s.configs.empty());
  EXPECT_GT(off.best_solution()->plan.duration, one.best_solution()->plan.duration);
}

TEST(AnytimeMetrics, BestIsLeastPenaltyThenShortestWithPreferencesAndShortestWithout) {
  Plan a, b;
  a.duration = 10;
  a.penalty = 1;
  b.duration = 20;
  b.penalty = 0;
  EXPECT_TRUE(better_solution(b, a, true));
  EXPECT_FALSE(better_solution(a, b, true));
  EXPECT_TRUE(better_solution(a, b, false));
  Plan c = a;
  c.duration = 9;
  EXPECT_TRUE(better_solution(c, a, true));  // equal penalty: the shorter wins
}

TEST(AnytimeMetrics, DurationAndPenaltyOfAHandMadePlan) {
  // wp0 -> wp1 (4 s), do x (5 s) at wp1 (rate 0.25), do y (3 s) at wp1, -> wp2 (2 s), do z (1 s) at wp2 (rate 0).
  TaskModel m;
  m.travel = {0, 4, 6, 4, 0, 2, 6, 2, 0};
  m.activities = {{"x", "x", 5}, {"y", "y", 3}, {"z", "z", 1}};
  m.enabled = {{}, {0, 1}, {2}};
  m.may_dwell = {1, 1, 1};
  m.penalty_rate = {0, 0.25, 0};
  m.goal = {{"g", {0, 1, 2}, 3}};
  std::vector<PlanStep> steps = {{PlanStep::Kind::go, 0, 0, 0, 1, 0},
                                 {PlanStep::Kind::act, 0, 0, 1, 1, 0},
                                 {PlanStep::Kind::act, 0, 0, 1, 1, 1},
                                 {PlanStep::Kind::go, 0, 0, 1, 2, 0},
                                 {PlanStep::Kind::act, 0, 0, 2, 2, 2}};
  const Plan p = evaluate_plan(m, steps);
  EXPECT_DOUBLE_EQ(p.duration, 4 + 5 + 3 + 2 + 1);
  EXPECT_DOUBLE_EQ(p.penalty, (5 + 3) * 0.25);
  EXPECT_DOUBLE_EQ(p.steps[3].start, 12.0);
}

TEST_F(AnytimeFixture, AnInterruptStopsTheLoopAndKeepsTheBest) {
  Workspace ws(scenario("anytime: {time_limit: 30, stop_when_optimal: false, stagnation_calls: 0}\n"));
  EmbeddedPlanner planner;
  const StopSource stop;
  AnytimeHooks hooks;
  std::size_t improvements = 0;
  hooks.on_improvement = [&](const AnytimeResult&) {
    ++improvements;
    stop.request_stop();
  };
  Stopwatch clock;
  const AnytimeResult r =
      run_anytime(ws.space(), planner, ws.options().anytime, ws.options().sampler, stop.token(), hooks);
  EXPECT_LT(clock.seconds(), 5.0);
  EXPECT_STREQ(to_string(r.stop_reason), "interrupted");
  EXPECT_EQ(r.status, PlanStatus::solved);
  EXPECT_EQ(improvements, 1u);
}

}  // namespace
}  // namespace taws
