#pragma once
// Independent check of a plan against its model: every action's conditions
// (the robot is where the action says; the activity is doable from that
// waypoint and allowed there), durations as in the model, no overlapping
// actions for the one robot, precedence, nothing done twice, goal reached.
#include <string>

#include "taws/task/TaskModel.h"

namespace taws {

struct PlanCheck {
  bool valid = false;
  std::string reason;  // empty when valid; otherwise the first violation, naming the step
  double duration = 0.0;
  double penalty = 0.0;
};

// Time tolerance for durations and overlaps, in seconds.
inline constexpr double kPlanTimeTolerance = 1e-3;

PlanCheck validate_plan(const TaskModel& model, const Plan& plan, double tolerance = kPlanTimeTolerance);

}  // namespace taws
