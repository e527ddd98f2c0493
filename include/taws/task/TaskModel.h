#pragma once
// The task model handed to a planner: waypoints with travel times between
// them, the activities each waypoint enables, the goal, and per-waypoint
// preference information. Waypoint 0 is always the robot's start.
#include <cstdint>
#include <string>
#include <vector>

namespace taws {

using WaypointId = std::uint32_t;
using ActivityId = std::uint32_t;

struct TaskActivity {
  std::string id;         // e.g. "dougnut_3"
  std::string name;       // e.g. "inspect dougnut_3"
  double duration = 0.0;  // seconds
};

// Satisfied when at least `at_least` of `activities` are done. Groups are
// disjoint: an activity counts for at most one group.
struct RequirementGroup {
  std::string name;  // e.g. "order_0"
  std::vector<ActivityId> activities;
  std::uint32_t at_least = 0;
};

// `after` may only start once `before` has finished (when both are done;
// doing `after` requires `before` to be done first).
struct Precedence {
  ActivityId before;
  ActivityId after;
};

enum class Objective {
  duration,               // shortest plan
  penalty_then_duration,  // least preference penalty (SPEC §8, Eq. 2), ties by duration
};

struct TaskModel {
  std::size_t waypoint_count() const { return enabled.size(); }

  // Row-major K x K travel times in seconds (roadmap shortest-path cost / speed);
  // +inf when unreachable. travel[i * K + i] = 0.
  std::vector<float> travel;
  std::vector<TaskActivity> activities;
  // Per waypoint, the activities doable there (ascending ids).
  std::vector<std::vector<ActivityId>> enabled;
  // Per waypoint: 0 when a hard preference forbids stopping there to do anything.
  std::vector<std::uint8_t> may_dwell;
  // Per waypoint: sum over preferences of (1 - f(m)); penalty per second spent doing activities there.
  std::vector<double> penalty_rate;
  std::vector<RequirementGroup> goal;  // every group must be satisfied
  std::vector<Precedence> precedence;
  Objective objective = Objective::duration;

  float travel_time(WaypointId a, WaypointId b) const { return travel[std::size_t(a) * waypoint_count() + b]; }
};

// Throws Error with a message naming the inconsistency (sizes, ids out of range,
// overlapping groups, at_least larger than a group, negative durations, ...).
void validate_model(const TaskModel& model);

struct PlanStep {
  enum class Kind { go, act };
  Kind kind = Kind::go;
  double start = 0.0;     // seconds from the beginning of the plan
  double duration = 0.0;  // seconds
  WaypointId from = 0;    // go: from -> to; act: from == to == the waypoint
  WaypointId to = 0;
  ActivityId activity = 0;  // act only
};

struct Plan {
  std::vector<PlanStep> steps;
  double duration = 0.0;  // end of the last step
  double penalty = 0.0;   // SPEC Eq. 2 over the model's penalty rates
};

// Duration and penalty of a step sequence as the model defines them (the steps'
// own start times are ignored; steps run back to back from time 0).
Plan evaluate_plan(const TaskModel& model, std::vector<PlanStep> steps);

}  // namespace taws
