#include <gtest/gtest.h>

#include <cmath>

#include "bench/TinyDataset.h"
#include "support/TestSupport.h"
#include "taws/anytime/Baselines.h"
#include "taws/pipeline/Workspace.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/scenario/RobisConverter.h"
#include "taws/scenario/Scenario.h"

namespace taws {
namespace {

// Baselines on the tiny two-room house, built like `taws bench` builds its problems.
class BaselinesTest : public ::testing::Test {
 protected:
  void SetUp() override { test::write_tiny_dataset(dir_.path()); }

  RunOptions scenario(int nn, int variant, const std::string& prefs, double time_limit, std::uint64_t seed = 1) const {
    char stem[64];
    std::snprintf(stem, sizeof stem, "simple_house_%02ddoughnuts_variant%02d", nn, variant);
    RobisInputs in;
    in.map = dir_ / "maps/simple_house.yaml";
    in.objects = dir_ / ("object_config/" + std::string(stem) + ".yaml");
    in.problem = dir_ / ("pddl_problems/problem_1goal_" + std::string(stem) + ".yaml.pddl");
    if (!prefs.empty()) in.prefs = dir_ / ("prefs/" + prefs);
    RunOptions sc = parse_scenario(convert_robis(in, dir_.path()), dir_ / "scenario.yaml").run;
    sc.anytime.time_limit = time_limit;
    sc.sampler.seed = seed;
    return sc;
  }

  static BaselineOptions options(const Workspace& ws) {
    BaselineOptions o;
    o.anytime = ws.options().anytime;
    o.seed = ws.options().sampler.seed;
    return o;
  }

  // Omega of the plan's activity at the configuration where it is done.
  static float omega_at(const Workspace& ws, std::size_t relevant, const double* q) {
    const ScoredActivity& act = ws.scores().activities()[ws.task().relevant[relevant]];
    const ActivityPlugin& plugin = *ws.space().activity_plugins()[act.plugin];
    std::size_t index = 0;
    while (plugin.activities()[index].id != act.info.id) ++index;
    float v = 0.0f;
    plugin.evaluate(std::span<const double>(q, 2), 2, index, 1, &v, 1);
    return v;
  }

  // Every activity is done where its plugin says it can be, and every goto
  // takes at least the straight-line time (costs come from connected roadmap paths).
  static void expect_plan_is_geometric(const Workspace& ws, const Solution& s) {
    const std::vector<double> q = solution_configs(ws.space(), s);
    ASSERT_FALSE(q.empty());
    for (const PlanStep& step : s.plan.steps) {
      if (step.kind == PlanStep::Kind::act) {
        EXPECT_GT(omega_at(ws, step.activity, q.data() + 2 * step.to), 0.0f);
      } else {
        const double straight =
            std::hypot(q[2 * step.to] - q[2 * step.from], q[2 * step.to + 1] - q[2 * step.from + 1]);
        EXPECT_TRUE(std::isfinite(step.duration));
        EXPECT_GE(step.duration, straight / ws.options().robot.speed - 1e-4);
      }
    }
    // The plan starts at the robot's configuration, not at a sampled waypoint.
    EXPECT_DOUBLE_EQ(q[0], ws.options().robot.start[0]);
    EXPECT_DOUBLE_EQ(q[1], ws.options().robot.start[1]);
  }

  test::TempDir dir_;
};

TEST(SampleSizeRule, GrowsAfterPlansAndUnsolvableShrinksAfterTimeoutsNeverBelowOne) {
  AnytimeOptions s;
  s.step = 4;
  EXPECT_EQ(next_sample_size(1, PlanStatus::solved, s), 5u);
  EXPECT_EQ(next_sample_size(5, PlanStatus::unsolvable, s), 9u);
  EXPECT_EQ(next_sample_size(9, PlanStatus::timeout, s), 5u);
  EXPECT_EQ(next_sample_size(3, PlanStatus::timeout, s), 1u);
  EXPECT_EQ(next_sample_size(7, PlanStatus::error, s), 7u);
}

TEST_F(BaselinesTest, FwpgPlacesOneConnectedWaypointPerActivityDistractorsIncludedAndPlansOnce) {
  for (int variant = 0; variant < test::kTinyVariants; ++variant) {
    Workspace ws(scenario(4, variant, "", 10.0), {}, WorkspaceOptions{false});
    EmbeddedPlanner planner;
    const AnytimeResult r = run_fwpg(ws.space(), planner, options(ws));
    ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
    ASSERT_EQ(r.calls.size(), 1u);
    // The start plus one waypoint per doughnut: the task's one and the three distractors.
    EXPECT_EQ(r.calls[0].waypoints, 5u);
    const Solution& best = *r.best_solution();
    EXPECT_TRUE(best.nodes.empty());
    EXPECT_EQ(best.configs.size(), 2u * 5u);
    expect_plan_is_geometric(ws, best);
    // Never better than the whole-roadmap optimum by more than the roadmap's resolution.
    const AnytimeResult ref = run_reference(ws.space(), planner, 60.0);
    ASSERT_EQ(ref.status, PlanStatus::solved);
    EXPECT_GT(best.plan.duration, 0.8 * ref.best_solution()->plan.duration);
  }
}

TEST_F(BaselinesTest, PprmSolvesSmallProblemsWithTheTawsSizeRule) {
  Workspace ws(scenario(2, 0, "", 1.5), {}, WorkspaceOptions{false});
  EmbeddedPlanner planner;
  const AnytimeResult r = run_pprm(ws.space(), planner, options(ws));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  ASSERT_GE(r.calls.size(), 3u);
  // k0 = 1, then +step after every plan or "unsolvable" (the planner never times out here).
  EXPECT_EQ(r.calls[0].requested, 1u);
  // Capped at TAWS's largest sample: every DPRM node that can host a task activity.
  const std::size_t cap = std::max<std::size_t>(1, ws.space().candidate_nodes().size() - 1);
  for (std::size_t i = 1; i < r.calls.size(); ++i) {
    const std::size_t expected =
        std::min(next_sample_size(r.calls[i - 1].requested, r.calls[i - 1].status, ws.options().anytime), cap);
    EXPECT_EQ(r.calls[i].requested, expected) << "call " << i;
    // A fresh sparse PRM: k nodes plus the start at most (the start's component).
    EXPECT_LE(r.calls[i].waypoints, r.calls[i].requested + 1);
  }
  // Time stamps count from PPRM's own start and stay within its limit.
  for (const Solution& s : r.solutions) EXPECT_LE(s.seconds, 1.5 + 0.5);
  expect_plan_is_geometric(ws, *r.best_solution());
}

TEST_F(BaselinesTest, BaselinesNeverDoAnActivityInsideAHardRegion) {
  // dougnut_1's ring is partly covered by a hard region; over seeds, no plan uses it.
  std::size_t solved = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Workspace ws(scenario(1, 0, "prefs_test.yaml", 0.6, seed), {}, WorkspaceOptions{false});
    EmbeddedPlanner planner;
    for (const bool fwpg : {true, false}) {
      const AnytimeResult r =
          fwpg ? run_fwpg(ws.space(), planner, options(ws)) : run_pprm(ws.space(), planner, options(ws));
      if (r.status != PlanStatus::solved) continue;
      ++solved;
      for (const Solution& s : r.solutions) EXPECT_EQ(hard_violations(ws.space(), s), 0u) << (fwpg ? "fwpg" : "pprm");
    }
  }
  EXPECT_GE(solved, 10u);
}

TEST_F(BaselinesTest, BaselinePenaltiesAreTheEq2PenaltiesOfTheirWaypoints) {
  // dougnut_2 sits under a soft region: the penalty is real, from the stored preference values.
  Workspace ws(scenario(2, 0, "prefs_test.yaml", 1.0), {}, WorkspaceOptions{false});
  EmbeddedPlanner planner;
  const auto& prefs = ws.space().preference_plugins();
  ASSERT_EQ(prefs.size(), 1u);
  for (const bool fwpg : {true, false}) {
    const AnytimeResult r =
        fwpg ? run_fwpg(ws.space(), planner, options(ws)) : run_pprm(ws.space(), planner, options(ws));
    ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
    for (const Solution& s : r.solutions) {
      const std::vector<double> q = solution_configs(ws.space(), s);
      double expected = 0.0;
      for (const PlanStep& step : s.plan.steps) {
        if (step.kind != PlanStep::Kind::act) continue;
        std::vector<float> f(prefs[0]->function_count());
        prefs[0]->evaluate(std::span<const double>(q.data() + 2 * step.to, 2), 2, 0, f.size(), f.data(), 1);
        double rate = 0.0;
        for (float v : f) rate += 1.0 - v;
        expected += step.duration * rate;
      }
      EXPECT_NEAR(s.plan.penalty, expected, 1e-4 * std::max(1.0, expected)) << (fwpg ? "fwpg" : "pprm");
    }
  }
}

TEST_F(BaselinesTest, FwpgReportsUnsolvableWhenAnActivityHasNoRegion) {
  // A doughnut buried in the wall: no configuration can inspect it, and FWPG says so.
  test::write_text(dir_ / "object_config/simple_house_01doughnuts_variant00.yaml",
                   "bananas: []\ndoughnuts:\n- {name: dougnut_1, radius: 0.05, std_dev: 0.01, x: 4.5, y: 1.0}\n");
  Workspace ws(scenario(1, 0, "", 5.0), {}, WorkspaceOptions{false});
  EmbeddedPlanner planner;
  BaselineOptions o = options(ws);
  o.draws_per_activity = 2000;
  const AnytimeResult r = run_fwpg(ws.space(), planner, o);
  EXPECT_EQ(r.status, PlanStatus::unsolvable);
  EXPECT_NE(r.message.find("dougnut_1"), std::string::npos) << r.message;
}

TEST_F(BaselinesTest, PprmTimesOutOnAProblemNoSampleCanSolve) {
  // Random samples prove nothing: PPRM keeps trying until its limit and says it found no plan.
  test::write_text(dir_ / "object_config/simple_house_01doughnuts_variant00.yaml",
                   "bananas: []\ndoughnuts:\n- {name: dougnut_1, radius: 0.05, std_dev: 0.01, x: 4.5, y: 1.0}\n");
  Workspace ws(scenario(1, 0, "", 0.5), {}, WorkspaceOptions{false});
  EmbeddedPlanner planner;
  const AnytimeResult r = run_pprm(ws.space(), planner, options(ws));
  EXPECT_EQ(r.status, PlanStatus::timeout) << r.message;
  EXPECT_TRUE(r.solutions.empty());
  EXPECT_GE(r.calls.size(), 2u);
  EXPECT_NE(r.message.find("no plan found within 0.5 s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("every sample unsolvable"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace taws
