#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "taws/core/Error.h"
#include "taws/task/PlanValidator.h"
#include "taws/task/TaskModel.h"

namespace taws {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Five waypoints on a line at x = 0..4 (travel = distance), plus wp5 cut off from the rest.
// dougnut_0 at wp1 or wp4, dougnut_1 at wp2 (no dwelling there) or wp4, dougnut_2 at wp3;
// dougnut_0 before dougnut_2; goal: all three of order_0.
TaskModel line_model() {
  TaskModel m;
  const std::size_t k = 6;
  m.travel.assign(k * k, kInf);
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < 5; ++j) m.travel[i * k + j] = float(std::abs(int(i) - int(j)));
  m.travel[5 * k + 5] = 0.0f;
  for (int i = 0; i < 3; ++i)
    m.activities.push_back({"dougnut_" + std::to_string(i), "inspect dougnut_" + std::to_string(i), 5.0});
  m.enabled = {{}, {0}, {1}, {2}, {0, 1}, {2}};
  m.may_dwell = {1, 1, 0, 1, 1, 1};
  m.penalty_rate = {0.0, 0.0, 0.0, 0.5, 0.0, 0.0};
  m.goal = {{"order_0", {0, 1, 2}, 3}};
  m.precedence = {{0, 2}};
  return m;
}

PlanStep go(WaypointId from, WaypointId to) {
  PlanStep s;
  s.kind = PlanStep::Kind::go;
  s.from = from;
  s.to = to;
  return s;
}

PlanStep act(ActivityId a, WaypointId w) {
  PlanStep s;
  s.kind = PlanStep::Kind::act;
  s.from = s.to = w;
  s.activity = a;
  return s;
}

// go wp0->wp1, inspect 0, go wp1->wp3, inspect 2, go wp3->wp4, inspect 1: 1+5+2+5+1+5 = 19 s, penalty 5*0.5.
Plan good_plan(const TaskModel& m) {
  return evaluate_plan(m, {go(0, 1), act(0, 1), go(1, 3), act(2, 3), go(3, 4), act(1, 4)});
}

void expect_rejected(const TaskModel& m, const Plan& plan, const std::string& fragment) {
  const PlanCheck check = validate_plan(m, plan);
  EXPECT_FALSE(check.valid);
  EXPECT_NE(check.reason.find(fragment), std::string::npos) << "reason: " << check.reason;
}

TEST(PlanValidator, AcceptsAValidPlanAndReportsItsDurationAndPenalty) {
  const TaskModel m = line_model();
  const PlanCheck check = validate_plan(m, good_plan(m));
  EXPECT_TRUE(check.valid) << check.reason;
  EXPECT_TRUE(check.reason.empty());
  EXPECT_DOUBLE_EQ(check.duration, 19.0);
  EXPECT_DOUBLE_EQ(check.penalty, 2.5);
}

TEST(PlanValidator, AcceptsIdleTimeBetweenSteps) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  for (std::size_t i = 3; i < plan.steps.size(); ++i) plan.steps[i].start += 2.0;
  plan.duration += 2.0;
  const PlanCheck check = validate_plan(m, plan);
  EXPECT_TRUE(check.valid) << check.reason;
  EXPECT_DOUBLE_EQ(check.duration, 21.0);
}

TEST(PlanValidator, RejectsAGoThatDoesNotStartWhereTheRobotIs) {
  const TaskModel m = line_model();
  const Plan plan = evaluate_plan(m, {go(0, 1), act(0, 1), go(2, 3), act(2, 3), go(3, 4), act(1, 4)});
  expect_rejected(m, plan, "step 2 (go wp2->wp3): the robot is at wp1, not wp2");
}

TEST(PlanValidator, RejectsAnActAwayFromTheRobot) {
  const TaskModel m = line_model();
  const Plan plan = evaluate_plan(m, {go(0, 1), act(0, 1), act(2, 3), go(1, 4), act(1, 4)});
  expect_rejected(m, plan, "step 2 (act 'inspect dougnut_2' at wp3): the robot is at wp1, not wp3");
}

TEST(PlanValidator, RejectsAGoWhoseDurationIsNotTheTravelTime) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.steps[2].duration = 1.5;  // travel wp1 -> wp3 is 2
  for (std::size_t i = 3; i < plan.steps.size(); ++i) plan.steps[i].start -= 0.5;
  plan.duration -= 0.5;
  expect_rejected(m, plan, "step 2 (go wp1->wp3): duration 1.5 differs from the travel time 2");
}

TEST(PlanValidator, RejectsAnActWhoseDurationIsNotTheActivitys) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.steps[1].duration = 4.0;
  for (std::size_t i = 2; i < plan.steps.size(); ++i) plan.steps[i].start -= 1.0;
  plan.duration -= 1.0;
  expect_rejected(m, plan, "step 1 (act 'inspect dougnut_0' at wp1): duration 4 differs from the activity's 5");
}

TEST(PlanValidator, RejectsOverlappingSteps) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.steps[3].start -= 1.0;  // starts before the go to wp3 has ended
  expect_rejected(m, plan, "step 3 (act 'inspect dougnut_2' at wp3): starts at 7 but the previous step ends at 8");
}

TEST(PlanValidator, RejectsStartTimesThatGoBackwards) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.steps[2].start = 0.0;
  expect_rejected(m, plan, "step 2 (go wp1->wp3): starts at 0, before the previous step's start 1");
}

TEST(PlanValidator, RejectsAnActivityNotEnabledAtItsWaypoint) {
  const TaskModel m = line_model();
  const Plan plan = evaluate_plan(m, {go(0, 1), act(0, 1), go(1, 4), act(2, 4)});
  const PlanCheck check = validate_plan(m, plan);
  EXPECT_FALSE(check.valid);
  EXPECT_EQ(check.reason, "step 3 (act 'inspect dougnut_2' at wp4): not enabled at wp4");
}

TEST(PlanValidator, RejectsAnActWhereTheRobotMayNotStop) {
  const TaskModel m = line_model();
  const Plan plan = evaluate_plan(m, {go(0, 1), act(0, 1), go(1, 2), act(1, 2)});
  expect_rejected(m, plan, "step 3 (act 'inspect dougnut_1' at wp2): the robot may not stop at wp2");
}

TEST(PlanValidator, RejectsAnActivityBeforeItsPredecessor) {
  const TaskModel m = line_model();
  const Plan plan = evaluate_plan(m, {go(0, 3), act(2, 3), go(3, 4), act(0, 4), act(1, 4)});
  expect_rejected(m, plan,
                  "step 1 (act 'inspect dougnut_2' at wp3): its predecessor 'inspect dougnut_0' is not done yet");
}

TEST(PlanValidator, RejectsAnActivityDoneTwice) {
  const TaskModel m = line_model();
  const Plan plan = evaluate_plan(m, {go(0, 1), act(0, 1), go(1, 3), act(2, 3), go(3, 4), act(0, 4), act(1, 4)});
  expect_rejected(m, plan, "step 5 (act 'inspect dougnut_0' at wp4): already done earlier in the plan");
}

TEST(PlanValidator, RejectsAPlanThatDoesNotReachTheGoal) {
  const TaskModel m = line_model();
  const Plan plan = evaluate_plan(m, {go(0, 1), act(0, 1), go(1, 3), act(2, 3)});
  expect_rejected(m, plan, "goal not reached: group 'order_0' has 2 of the 3 activities it needs");
}

TEST(PlanValidator, RejectsNonFiniteTimes) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.steps[4].start = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(m, plan, "step 4 (go wp3->wp4): start and duration must be finite");
}

TEST(PlanValidator, RejectsTravelToAnUnreachableWaypoint) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.steps[4] = go(3, 5);
  plan.steps[4].start = 13.0;
  plan.steps[4].duration = 1.0;
  expect_rejected(m, plan, "step 4 (go wp3->wp5): wp5 is unreachable from wp3");
}

TEST(PlanValidator, RejectsAClaimedDurationOtherThanTheLastStepsEnd) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.duration = 18.0;
  expect_rejected(m, plan, "plan duration 18 differs from the end of its last step 19");
}

TEST(PlanValidator, RejectsAClaimedPenaltyOtherThanTheStepsPenalty) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.penalty = 0.0;
  expect_rejected(m, plan, "plan penalty 0 differs from its steps' penalty 2.5");
}

TEST(PlanValidator, AcceptsTheEmptyPlanOnlyWhenNothingIsRequired) {
  TaskModel m = line_model();
  expect_rejected(m, Plan{}, "goal not reached");
  m.goal[0].at_least = 0;
  EXPECT_TRUE(validate_plan(m, Plan{}).valid);
}

TEST(PlanValidator, AcceptsSmallTimingErrorsWithinTheTolerance) {
  const TaskModel m = line_model();
  Plan plan = good_plan(m);
  plan.steps[2].duration += 0.5 * kPlanTimeTolerance;
  EXPECT_TRUE(validate_plan(m, plan).valid);
  plan.steps[2].duration += 2.0 * kPlanTimeTolerance;
  EXPECT_FALSE(validate_plan(m, plan).valid);
}

TEST(TaskModel, EvaluatePlanTimesStepsBackToBackFromZero) {
  const TaskModel m = line_model();
  std::vector<PlanStep> steps = {go(0, 1), act(0, 1), go(1, 3)};
  for (PlanStep& s : steps) s.start = 100.0;  // ignored
  const Plan plan = evaluate_plan(m, steps);
  ASSERT_EQ(plan.steps.size(), 3u);
  EXPECT_DOUBLE_EQ(plan.steps[0].start, 0.0);
  EXPECT_DOUBLE_EQ(plan.steps[0].duration, 1.0);
  EXPECT_DOUBLE_EQ(plan.steps[1].start, 1.0);
  EXPECT_DOUBLE_EQ(plan.steps[1].duration, 5.0);
  EXPECT_DOUBLE_EQ(plan.steps[2].start, 6.0);
  EXPECT_DOUBLE_EQ(plan.steps[2].duration, 2.0);
  EXPECT_DOUBLE_EQ(plan.duration, 8.0);
  EXPECT_DOUBLE_EQ(plan.penalty, 0.0);
}

TEST(TaskModel, EvaluatePlanChargesPenaltyForTimeSpentActingAtAWaypoint) {
  const Plan plan = good_plan(line_model());
  EXPECT_DOUBLE_EQ(plan.penalty, 2.5);  // 5 s at wp3, rate 0.5
  EXPECT_DOUBLE_EQ(plan.duration, 19.0);
}

TEST(TaskModel, EvaluatePlanRejectsOutOfRangeIds) {
  const TaskModel m = line_model();
  EXPECT_THROW(evaluate_plan(m, {go(0, 9)}), Error);
  EXPECT_THROW(evaluate_plan(m, {act(7, 1)}), Error);
}

TEST(TaskModel, ValidateModelAcceptsAConsistentModel) {
  EXPECT_NO_THROW(validate_model(line_model()));
}

void expect_invalid(const TaskModel& m, const std::string& fragment) {
  try {
    validate_model(m);
    ADD_FAILURE() << "accepted; expected an error containing '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(TaskModel, ValidateModelNamesEachInconsistency) {
  {
    TaskModel m = line_model();
    m.travel.pop_back();
    expect_invalid(m, "travel: expected 6 x 6 entries");
  }
  {
    TaskModel m = line_model();
    m.may_dwell.pop_back();
    expect_invalid(m, "may_dwell");
  }
  {
    TaskModel m = line_model();
    m.penalty_rate.push_back(0.0);
    expect_invalid(m, "penalty_rate");
  }
  {
    TaskModel m = line_model();
    m.penalty_rate[2] = -1.0;
    expect_invalid(m, "penalty_rate[2]");
  }
  {
    TaskModel m = line_model();
    m.enabled[4] = {1, 0};
    expect_invalid(m, "enabled[4]: activity ids must be ascending and unique");
  }
  {
    TaskModel m = line_model();
    m.enabled[4] = {0, 3};
    expect_invalid(m, "enabled[4]: activity id 3 out of range");
  }
  {
    TaskModel m = line_model();
    m.activities[1].duration = -1.0;
    expect_invalid(m, "'dougnut_1': duration must be finite and >= 0");
  }
  {
    TaskModel m = line_model();
    m.activities[1].duration = std::numeric_limits<double>::infinity();
    expect_invalid(m, "duration must be finite");
  }
  {
    TaskModel m = line_model();
    m.travel[1 * 6 + 1] = 1.0f;
    expect_invalid(m, "travel[1][1]: the diagonal must be 0");
  }
  {
    TaskModel m = line_model();
    m.travel[1 * 6 + 2] = -1.0f;
    expect_invalid(m, "travel[1][2]: must be >= 0 or +inf");
  }
  {
    TaskModel m = line_model();
    m.travel[1 * 6 + 2] = std::numeric_limits<float>::quiet_NaN();
    expect_invalid(m, "travel[1][2]");
  }
  {
    TaskModel m = line_model();
    m.goal.push_back({"order_1", {2}, 1});
    expect_invalid(m, "also in goal[0] 'order_0' (groups must be disjoint)");
  }
  {
    TaskModel m = line_model();
    m.goal[0].activities = {0, 0};
    m.goal[0].at_least = 1;
    expect_invalid(m, "listed twice");
  }
  {
    TaskModel m = line_model();
    m.goal[0].at_least = 4;
    expect_invalid(m, "at_least 4 exceeds the group's 3 activities");
  }
  {
    TaskModel m = line_model();
    m.goal[0].activities.push_back(8);
    expect_invalid(m, "activity id 8 out of range");
  }
  {
    TaskModel m = line_model();
    m.precedence.push_back({0, 5});
    expect_invalid(m, "precedence[1]: activity id out of range");
  }
  {
    TaskModel m;
    expect_invalid(m, "no waypoints");
  }
}

}  // namespace
}  // namespace taws
