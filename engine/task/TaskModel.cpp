#include "taws/task/TaskModel.h"

#include <cmath>
#include <string>
#include <vector>

#include "taws/core/Error.h"

namespace taws {

namespace {

constexpr const char* kWhere = "task model";

std::string activity_label(const TaskModel& model, ActivityId a) {
  const TaskActivity& activity = model.activities[a];
  return "activity " + std::to_string(a) + (activity.id.empty() ? std::string() : " '" + activity.id + "'");
}

std::string group_label(const RequirementGroup& group, std::size_t g) {
  return "goal[" + std::to_string(g) + "]" + (group.name.empty() ? std::string() : " '" + group.name + "'");
}

}  // namespace

void validate_model(const TaskModel& model) {
  const std::size_t k = model.waypoint_count();
  const std::size_t n = model.activities.size();
  if (k == 0) fail(kWhere, "enabled", "no waypoints (waypoint 0, the robot start, is required)");
  if (model.travel.size() != k * k)
    fail(kWhere, "travel",
         "expected " + std::to_string(k) + " x " + std::to_string(k) + " entries, got " +
             std::to_string(model.travel.size()));
  if (model.may_dwell.size() != k)
    fail(kWhere, "may_dwell",
         "expected " + std::to_string(k) + " entries, got " + std::to_string(model.may_dwell.size()));
  if (model.penalty_rate.size() != k)
    fail(kWhere, "penalty_rate",
         "expected " + std::to_string(k) + " entries, got " + std::to_string(model.penalty_rate.size()));

  for (std::size_t a = 0; a < n; ++a) {
    const double d = model.activities[a].duration;
    if (!std::isfinite(d) || d < 0.0)
      fail(kWhere, "activities",
           activity_label(model, ActivityId(a)) + ": duration must be finite and >= 0, got " + std::to_string(d));
  }
  for (std::size_t w = 0; w < k; ++w) {
    const double rate = model.penalty_rate[w];
    if (!std::isfinite(rate) || rate < 0.0)
      fail(kWhere, "penalty_rate[" + std::to_string(w) + "]", "must be finite and >= 0, got " + std::to_string(rate));
    const auto& list = model.enabled[w];
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i] >= n)
        fail(kWhere, "enabled[" + std::to_string(w) + "]",
             "activity id " + std::to_string(list[i]) + " out of range (" + std::to_string(n) + " activities)");
      if (i > 0 && list[i] <= list[i - 1])
        fail(kWhere, "enabled[" + std::to_string(w) + "]", "activity ids must be ascending and unique");
    }
  }
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      const float t = model.travel[i * k + j];
      const bool bad = std::isnan(t) || t < 0.0f;
      if (!bad && (i != j || t == 0.0f)) continue;  // the common case: no strings built
      const std::string field = "travel[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      if (bad) fail(kWhere, field, "must be >= 0 or +inf, got " + std::to_string(t));
      fail(kWhere, field, "the diagonal must be 0, got " + std::to_string(t));
    }
  }

  std::vector<int> group_of(n, -1);
  for (std::size_t g = 0; g < model.goal.size(); ++g) {
    const RequirementGroup& group = model.goal[g];
    for (ActivityId a : group.activities) {
      if (a >= n)
        fail(kWhere, group_label(group, g),
             "activity id " + std::to_string(a) + " out of range (" + std::to_string(n) + " activities)");
      if (group_of[a] == int(g)) fail(kWhere, group_label(group, g), activity_label(model, a) + " listed twice");
      if (group_of[a] >= 0)
        fail(kWhere, group_label(group, g),
             activity_label(model, a) + " is also in " + group_label(model.goal[group_of[a]], group_of[a]) +
                 " (groups must be disjoint)");
      group_of[a] = int(g);
    }
    if (group.at_least > group.activities.size())
      fail(kWhere, group_label(group, g),
           "at_least " + std::to_string(group.at_least) + " exceeds the group's " +
               std::to_string(group.activities.size()) + " activities");
  }
  for (std::size_t p = 0; p < model.precedence.size(); ++p) {
    const Precedence& pair = model.precedence[p];
    if (pair.before >= n || pair.after >= n)
      fail(kWhere, "precedence[" + std::to_string(p) + "]",
           "activity id out of range (" + std::to_string(pair.before) + " -> " + std::to_string(pair.after) + ", " +
               std::to_string(n) + " activities)");
  }
}

Plan evaluate_plan(const TaskModel& model, std::vector<PlanStep> steps) {
  const std::size_t k = model.waypoint_count();
  Plan plan;
  double t = 0.0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    PlanStep& step = steps[i];
    if (step.from >= k || step.to >= k)
      throw Error("evaluate_plan: step " + std::to_string(i) + ": waypoint out of range (" + std::to_string(k) +
                  " waypoints)");
    if (step.kind == PlanStep::Kind::go) {
      step.duration = double(model.travel_time(step.from, step.to));
    } else {
      if (step.activity >= model.activities.size())
        throw Error("evaluate_plan: step " + std::to_string(i) + ": activity id " + std::to_string(step.activity) +
                    " out of range");
      step.duration = model.activities[step.activity].duration;
      // SPEC Eq. 2: time spent at the waypoint doing things, times its preference cost.
      plan.penalty += step.duration * model.penalty_rate[step.to];
    }
    step.start = t;
    t += step.duration;
  }
  plan.duration = t;
  plan.steps = std::move(steps);
  return plan;
}

}  // namespace taws
