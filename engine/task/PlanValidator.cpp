// Deliberately shares no code with the planners: it re-derives every condition
// from the model alone, so a planner bug cannot hide behind a shared helper.
#include "taws/task/PlanValidator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace taws {

namespace {

// Penalties are sums of products; compare them relative to their size.
constexpr double kPenaltyRelativeTolerance = 1e-6;

std::string wp(WaypointId w) {
  return "wp" + std::to_string(w);
}

std::string activity_text(const TaskModel& model, ActivityId a) {
  if (a >= model.activities.size()) return "activity #" + std::to_string(a);
  const TaskActivity& activity = model.activities[a];
  if (!activity.name.empty()) return activity.name;
  if (!activity.id.empty()) return activity.id;
  return "activity #" + std::to_string(a);
}

std::string describe(const TaskModel& model, std::size_t index, const PlanStep& step) {
  std::ostringstream out;
  out << "step " << index << " (";
  if (step.kind == PlanStep::Kind::go) {
    out << "go " << wp(step.from) << "->" << wp(step.to);
  } else {
    out << "act '" << activity_text(model, step.activity) << "' at " << wp(step.to);
  }
  out << ")";
  return out.str();
}

std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

PlanCheck rejected(std::string reason) {
  PlanCheck check;
  check.reason = std::move(reason);
  return check;
}

}  // namespace

PlanCheck validate_plan(const TaskModel& model, const Plan& plan, double tolerance) {
  const std::size_t k = model.waypoint_count();
  const std::size_t n = model.activities.size();
  if (k == 0 || model.travel.size() != k * k || model.may_dwell.size() != k || model.penalty_rate.size() != k)
    return rejected("the model's sizes are inconsistent");

  // Who must come first: predecessors per activity.
  std::vector<std::vector<ActivityId>> before(n);
  for (const Precedence& pair : model.precedence) {
    if (pair.before < n && pair.after < n) before[pair.after].push_back(pair.before);
  }

  std::vector<char> done(n, 0);
  WaypointId at = 0;  // the robot starts at waypoint 0
  double previous_start = 0.0;
  double previous_end = 0.0;
  double penalty = 0.0;
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const PlanStep& step = plan.steps[i];
    const std::string what = describe(model, i, step);
    const auto fail = [&](const std::string& why) { return rejected(what + ": " + why); };

    if (!std::isfinite(step.start) || !std::isfinite(step.duration)) return fail("start and duration must be finite");
    if (step.duration < 0.0) return fail("negative duration " + number(step.duration));
    if (step.start < -tolerance) return fail("starts before time 0 (at " + number(step.start) + ")");
    if (step.start < previous_start - tolerance)
      return fail("starts at " + number(step.start) + ", before the previous step's start " + number(previous_start));
    if (step.start < previous_end - tolerance)
      return fail("starts at " + number(step.start) + " but the previous step ends at " + number(previous_end) +
                  " (overlap)");
    if (step.from >= k || step.to >= k) return fail("waypoint out of range (" + std::to_string(k) + " waypoints)");
    if (step.from != at) return fail("the robot is at " + wp(at) + ", not " + wp(step.from));

    if (step.kind == PlanStep::Kind::go) {
      const double travel = double(model.travel[std::size_t(step.from) * k + step.to]);
      if (!std::isfinite(travel)) return fail(wp(step.to) + " is unreachable from " + wp(step.from));
      if (std::abs(step.duration - travel) > tolerance)
        return fail("duration " + number(step.duration) + " differs from the travel time " + number(travel));
      at = step.to;
    } else {
      const WaypointId w = step.to;
      const ActivityId a = step.activity;
      if (step.from != step.to) return fail("an act step must have from == to");
      if (a >= n) return fail("activity id out of range (" + std::to_string(n) + " activities)");
      const auto& list = model.enabled[w];
      if (std::find(list.begin(), list.end(), a) == list.end()) return fail("not enabled at " + wp(w));
      if (!model.may_dwell[w]) return fail("the robot may not stop at " + wp(w) + " (hard preference)");
      if (done[a]) return fail("already done earlier in the plan");
      for (ActivityId b : before[a]) {
        if (!done[b]) return fail("its predecessor '" + activity_text(model, b) + "' is not done yet");
      }
      const double expected = model.activities[a].duration;
      if (std::abs(step.duration - expected) > tolerance)
        return fail("duration " + number(step.duration) + " differs from the activity's " + number(expected));
      done[a] = 1;
      penalty += expected * model.penalty_rate[w];
    }
    previous_start = step.start;
    previous_end = step.start + step.duration;
  }

  for (std::size_t g = 0; g < model.goal.size(); ++g) {
    const RequirementGroup& group = model.goal[g];
    std::size_t count = 0;
    for (ActivityId a : group.activities) count += a < n && done[a] ? 1 : 0;
    if (count < group.at_least)
      return rejected("goal not reached: group '" + group.name + "' has " + std::to_string(count) + " of the " +
                      std::to_string(group.at_least) + " activities it needs");
  }

  const double duration = plan.steps.empty() ? 0.0 : previous_end;
  if (std::abs(plan.duration - duration) > tolerance)
    return rejected("plan duration " + number(plan.duration) + " differs from the end of its last step " +
                    number(duration));
  if (std::abs(plan.penalty - penalty) > tolerance + kPenaltyRelativeTolerance * std::max(1.0, penalty))
    return rejected("plan penalty " + number(plan.penalty) + " differs from its steps' penalty " + number(penalty));

  PlanCheck check;
  check.valid = true;
  check.duration = duration;
  check.penalty = penalty;
  return check;
}

}  // namespace taws
