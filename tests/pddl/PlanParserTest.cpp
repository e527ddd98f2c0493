// Planner outputs: the timed and sequential plan forms, every recorded run of
// a real planner (POPF, Fast Downward), and the validator refusing each kind of
// broken plan.
#include <gtest/gtest.h>

#include "pddl/TestModels.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/pddl/PddlDomain.h"
#include "taws/pddl/PddlModel.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/pddl/PlanParser.h"
#include "taws/planners/EmbeddedPlanner.h"

namespace taws {
namespace {

TEST(PlanParser, ReadsPopfLpgAndEnhspLinesAndKeepsEveryPlan) {
  const std::string text =
      "Resorting to best-first search\n"
      "b (2.000 | 12.669)b (1.000 | 17.669)g;;;; Solution Found\n"
      "; Time 0.04\n"
      "0.000: (goto_waypoint kenny wp0 wp3)  [0.623]\n"
      "0.624: (inspect_doughnut kenny wp3 dougnut_1 order_0)  [5.000]\n"
      "\n"
      ";;;; Solution Found\n"
      "0.0003:   (GOTO_WAYPOINT KENNY WP0 WP1) [D:1.7770; C:0.1000]\n"
      "1.78: (inspect_doughnut kenny wp1 dougnut_1 order_0) ; a comment\n";
  const PlannerOutput out = parse_planner_output(text);
  ASSERT_EQ(out.plans.size(), 2u);
  EXPECT_FALSE(out.plans[0].at_end);
  EXPECT_TRUE(out.plans[1].at_end);
  const PlanAction& a = out.plans[0].actions[1];
  EXPECT_EQ(a.name, "inspect_doughnut");
  EXPECT_EQ(a.args, (std::vector<std::string>{"kenny", "wp3", "dougnut_1", "order_0"}));
  EXPECT_DOUBLE_EQ(*a.start, 0.624);
  EXPECT_DOUBLE_EQ(*a.duration, 5.0);
  EXPECT_EQ(a.line, 5u);
  const PlanAction& lpg = out.plans[1].actions[0];
  EXPECT_EQ(lpg.name, "goto_waypoint");  // PDDL is case-insensitive
  EXPECT_EQ(lpg.args[2], "wp1");
  EXPECT_DOUBLE_EQ(*lpg.duration, 1.777);
  EXPECT_FALSE(out.plans[1].actions[1].duration.has_value());
  EXPECT_TRUE(out.unsolvable.empty());
  // Progress lines are not plans; the unsolvable messages are recognised.
  EXPECT_TRUE(
      parse_planner_output("b (2.000 | 11.625)b (1.000 | 16.625)g\n(goto_waypoint kenny wp0 wp1)\n").plans.empty());
  EXPECT_EQ(parse_planner_output("x\n;; Problem unsolvable!\n; Time 0.01\n").unsolvable, ";; Problem unsolvable!");
  EXPECT_EQ(parse_planner_output("Search stopped without finding a solution.\n").unsolvable,
            "Search stopped without finding a solution.");
}

TEST(PlanParser, ReadsSasPlansAndRefusesJunkInPlanFiles) {
  const auto actions = parse_plan_file(
      "(goto_waypoint kenny wp0 wp1)\n\n(inspect_doughnut kenny wp1 dougnut_1 order_0)\n"
      "; cost = 1663 (general cost)\n",
      "sas_plan");
  ASSERT_EQ(actions.size(), 2u);
  EXPECT_FALSE(actions[0].start.has_value());
  EXPECT_EQ(actions[1].args.size(), 4u);
  try {
    parse_plan_file("(goto_waypoint kenny wp0 wp1)\nSolution found.\n", "sas_plan");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sas_plan: line 2"), std::string::npos) << e.what();
  }
}

// ---- the recorded runs ----------------------------------------------------

PddlTask recorded_task(const std::filesystem::path& problem, const std::filesystem::path& domain) {
  return model_from_pddl(load_pddl_domain(domain.string()), load_pddl_problem(problem.string()), problem.string());
}

TEST(RecordedOutputs, EveryPopfRunParsesAndItsPlansPassTheValidator) {
  TAWS_REQUIRE_PLANNER_OUTPUTS();
  const auto dir = test::planner_outputs_dir() / "popf";
  const auto domain = test::robis_dir() / "domain_turtlebot_demo.pddl";
  std::size_t runs = 0, plans = 0, unsolvable = 0, without = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".stdout") continue;
    const std::string stem = e.path().stem().string();
    SCOPED_TRACE(stem);
    ++runs;
    const PddlTask task = recorded_task(dir / (stem + ".problem.pddl"), domain);
    const PlannerOutput out = parse_planner_output(read_file(e.path()));
    if (stem.find("unsolvable") != std::string::npos) {
      EXPECT_EQ(out.unsolvable, ";; Problem unsolvable!");
      EXPECT_TRUE(out.plans.empty());
      // The engine agrees: one doughnut of the order is visible from no waypoint.
      EXPECT_EQ(EmbeddedPlanner().solve(task.model, StopToken::after(5)).status, PlanStatus::unsolvable);
      ++unsolvable;
      continue;
    }
    if (out.plans.empty()) {
      ++without;  // killed by `timeout` with only progress lines
      continue;
    }
    ++plans;
    const ExternalPlanCheck check = check_external_plan(out.plans.back().actions, task.model, task.names, true);
    ASSERT_TRUE(check.valid) << check.reason;
    // POPF's plan, re-timed by the model, is never shorter than the embedded planner's optimum.
    const PlannerResult best = EmbeddedPlanner().solve(task.model, StopToken::after(10));
    ASSERT_EQ(best.status, PlanStatus::solved);
    EXPECT_LE(best.plan.duration, check.plan.duration + 1e-6);
  }
  EXPECT_EQ(runs, 4u);
  EXPECT_EQ(plans, 2u);
  EXPECT_EQ(unsolvable, 1u);
  EXPECT_EQ(without, 1u);
}

TEST(RecordedOutputs, TheFastDownwardPlanPassesTheValidatorOnTheClassicalTask) {
  TAWS_REQUIRE_PLANNER_OUTPUTS();
  const auto dir = test::planner_outputs_dir() / "fast-downward";
  const PddlTask task = recorded_task(dir / "house08v02_classical.problem.pddl",
                                      test::planner_outputs_dir() / "domain_turtlebot_demo_classical.pddl");
  EXPECT_EQ(task.model.waypoint_count(), 15u);
  EXPECT_NEAR(task.model.travel_time(0, 1), 2.96, 1e-6);  // centimetres -> seconds at 1 m/s
  ASSERT_EQ(task.model.goal.size(), 1u);
  EXPECT_EQ(task.model.goal[0].at_least, 2u);
  const auto actions = parse_plan_file(read_file(dir / "house08v02_classical.sas_plan"), "sas_plan");
  ASSERT_EQ(actions.size(), 4u);
  const ExternalPlanCheck check = check_external_plan(actions, task.model, task.names, false);
  ASSERT_TRUE(check.valid) << check.reason;
  EXPECT_NEAR(check.plan.duration, 16.63, 1e-4);  // cost 1663 in centiseconds
  // Its console output holds no timed plan and no "unsolvable".
  const PlannerOutput out = parse_planner_output(read_file(dir / "house08v02_classical.stdout"));
  EXPECT_TRUE(out.plans.empty());
  EXPECT_TRUE(out.unsolvable.empty());
}

// ---- broken plans -----------------------------------------------------------

struct Broken {
  std::string what, plan, reason;
};

void expect_rejected(const TaskModel& m, const PddlNames& names, const std::vector<Broken>& cases) {
  for (const Broken& b : cases) {
    SCOPED_TRACE(b.what);
    const PlannerOutput out = parse_planner_output(b.plan);
    ASSERT_EQ(out.plans.size(), 1u) << b.plan;
    const ExternalPlanCheck check = check_external_plan(out.plans[0].actions, m, names, true);
    EXPECT_FALSE(check.valid);
    EXPECT_NE(check.reason.find(b.reason), std::string::npos) << check.reason;
  }
}

TEST(PlanCheck, TheValidatorRejectsEachKindOfBrokenPlan) {
  const TaskModel m = test::doughnut_model();
  const PddlNames names = make_pddl_names(m, test::doughnut_vocabulary());
  char t01[32], t13[32];
  std::snprintf(t01, sizeof t01, "%.3f", m.travel_time(0, 1));
  std::snprintf(t13, sizeof t13, "%.3f", m.travel_time(1, 3));
  const std::string go01 = "0.000: (goto_waypoint kenny wp0 wp1)  [" + std::string(t01) + "]\n";
  const double after = m.travel_time(0, 1) + 0.001;
  char at[32], at2[32], at3[32];
  std::snprintf(at, sizeof at, "%.3f", after);
  std::snprintf(at2, sizeof at2, "%.3f", after + 5.001);
  std::snprintf(at3, sizeof at3, "%.3f", after + 5.002 + m.travel_time(1, 3));
  const std::string inspect1 = std::string(at) + ": (inspect_doughnut kenny wp1 dougnut_1 order_0)  [5.000]\n";
  // A valid plan first: wp1 (dougnut_1), then wp3 (dougnut_3).
  const std::string good = go01 + inspect1 + std::string(at2) + ": (goto_waypoint kenny wp1 wp3)  [" + t13 + "]\n" +
                           std::string(at3) + ": (inspect_doughnut kenny wp3 dougnut_3 order_0)  [5.000]\n";
  const PlannerOutput ok = parse_planner_output(good);
  ASSERT_TRUE(check_external_plan(ok.plans[0].actions, m, names, true).valid)
      << check_external_plan(ok.plans[0].actions, m, names, true).reason << "\n"
      << good;

  expect_rejected(
      m, names,
      {
          {"the robot is elsewhere", "0.000: (goto_waypoint kenny wp1 wp3)  [1.000]\n", "the robot is at wp0, not wp1"},
          {"the robot is elsewhere for the activity",
           "0.000: (inspect_doughnut kenny wp1 dougnut_1 order_0)  [5.000]\n", "the robot is at wp0, not wp1"},
          {"not doable from that waypoint",
           go01 + std::string(at) + ": (inspect_doughnut kenny wp1 dougnut_2 order_0)  [5.000]\n",
           "not enabled at wp1"},
          {"travel shorter than the model", "0.000: (goto_waypoint kenny wp0 wp1)  [0.500]\n",
           "differs from the travel time"},
          {"activity shorter than the model",
           go01 + std::string(at) + ": (inspect_doughnut kenny wp1 dougnut_1 order_0)  [4.000]\n",
           "differs from the activity's 5"},
          {"overlapping actions", go01 + "0.100: (inspect_doughnut kenny wp1 dougnut_1 order_0)  [5.000]\n",
           "(overlap)"},
          {"done twice",
           go01 + inspect1 + std::string(at2) + ": (inspect_doughnut kenny wp1 dougnut_1 order_0)  [5.000]\n",
           "already done"},
          {"goal not reached", go01 + inspect1, "goal not reached: group 'order_0' has 1 of the 2"},
          {"unknown action", "0.000: (fly kenny wp0 wp1)  [1.000]\n", "unknown action"},
          {"unknown waypoint", "0.000: (goto_waypoint kenny wp0 wp9)  [1.000]\n", "'wp9' is not a waypoint"},
          {"unknown robot", "0.000: (goto_waypoint bob wp0 wp1)  [1.000]\n", "robot 'bob'"},
          {"unknown activity", go01 + std::string(at) + ": (inspect_doughnut kenny wp1 dougnut_9 order_0)  [5.000]\n",
           "'dougnut_9' is not an activity"},
          {"another order than its part_of",
           go01 + std::string(at) + ": (inspect_doughnut kenny wp1 dougnut_1 order_7)  [5.000]\n",
           "'dougnut_1' is part of order_0, not 'order_7'"},
      });

  // Precedence and forbidden waypoints need the mixed model.
  const TaskModel x = test::mixed_model();
  const PddlNames xn = make_pddl_names(x, test::mixed_vocabulary());
  char x01[32], x05[32];
  std::snprintf(x01, sizeof x01, "%.3f", x.travel_time(0, 1));
  std::snprintf(x05, sizeof x05, "%.3f", x.travel_time(0, 5));
  expect_rejected(x, xn,
                  {
                      {"predecessor not done",
                       "0.000: (goto_waypoint robbie wp0 wp1)  [" + std::string(x01) +
                           "]\n3.000: (use_machine robbie wp1 c-bs_output delivery)  [8.000]\n",
                       "its predecessor 'use 3rd' is not done yet"},
                      {"forbidden waypoint",
                       "0.000: (goto_waypoint robbie wp0 wp5)  [" + std::string(x05) +
                           "]\n3.000: (use_machine robbie wp5 activity_3rd ungrouped)  [8.000]\n",
                       "may not stop at wp5"},
                      {"wrong template", "0.000: (inspect_doughnut robbie wp0 c-bs_output delivery)  [8.000]\n",
                       "done by action use_machine"},
                  });
}

}  // namespace
}  // namespace taws
