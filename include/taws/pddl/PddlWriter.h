#pragma once
// PDDL export of a task model in ROSPlan conventions (SPEC §6): a domain
// compatible with the reference `domain_turtlebot_demo.pddl` (goto_waypoint
// with duration (distance ?from ?to); one action per activity template, e.g.
// inspect_doughnut) and a problem with waypoint objects wp0.. (wp0 = the
// robot's start), (= (distance wpA wpB) d) for every ordered pair, robot_at,
// availability facts, part_of facts and the goal (>= (order_complete g) k).
//
// Three flavours of the same task:
//  - temporal: durative actions (POPF, OPTIC, LPG-td);
//  - classical: STRIPS + integer action costs (Fast Downward), costs in
//    1/kClassicalCostScale seconds; "at least k of" groups smaller than the
//    group become counter objects;
//  - numeric: instantaneous actions with numeric fluents and total-cost (ENHSP).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "taws/task/TaskModel.h"

namespace taws {

// Integer action costs of the classical flavour: units per second (centiseconds,
// i.e. centimetres at 1 m/s, as in the recorded Fast Downward runs).
inline constexpr double kClassicalCostScale = 100.0;
// The action of activities whose template names none.
inline constexpr const char* kDefaultActivityAction = "do_activity";

// What the model alone does not say: the robot's PDDL name and each activity's action.
struct PddlVocabulary {
  std::string robot = "kenny";
  std::vector<std::string> actions;  // per model activity (the plugin's pddl_action);
                                     // missing/empty: kDefaultActivityAction
  std::string domain_name = "turtlebot_demo";
  std::string problem_name = "task";
};

enum class PddlFlavour { temporal, classical, numeric };
const char* to_string(PddlFlavour flavour);
std::optional<PddlFlavour> parse_pddl_flavour(std::string_view text);

// One activity template (a PDDL action) and the names derived from it.
struct PddlActionNames {
  std::string action;             // inspect_doughnut
  std::string type;               // doughnut: the type of its activity objects
  std::string available;          // doughnut_visible_from (?wp ?x): the activity is doable from the waypoint
  bool constant_duration = true;  // every activity of the template takes `duration` seconds
  double duration = 0.0;
  std::string duration_function;  // otherwise (NAME ?x), set per object in the problem
  std::vector<ActivityId> activities;
};

// Every PDDL name of a model, derived deterministically from model + vocabulary.
struct PddlNames {
  std::string domain_name, problem_name;
  std::string robot;
  // The type shared predicates take: the one activity type, or a supertype of several.
  std::string activity_type;
  bool activity_supertype = false;  // activity_type is declared as the parent of the action types
  std::string pending = "not_inspected", done = "inspected";  // (?x): not yet done / done
  std::vector<std::string> waypoints;                         // "wp0".. by model waypoint
  std::vector<std::string> objects;                           // per activity: its PDDL object (sanitised id, unique)
  std::vector<std::size_t> action_of;                         // per activity: index into actions
  std::vector<PddlActionNames> actions;
  std::vector<std::string> groups;    // per goal group: its order object
  std::vector<int> group_of;          // per activity: goal group index, -1 for none
  std::string ungrouped;              // order object of activities outside every group ("" when none)
  std::vector<std::string> counters;  // classical flavour: count objects n0..nK (K = the largest at_least)

  std::optional<WaypointId> waypoint(std::string_view name) const;
  std::optional<ActivityId> activity(std::string_view object) const;
  std::optional<std::size_t> action(std::string_view name) const;
  const std::string& group_object(ActivityId a) const;
};

// Throws Error when the vocabulary does not fit the model (action count, bad names).
PddlNames make_pddl_names(const TaskModel& model, const PddlVocabulary& vocabulary);

// A name PDDL accepts: lower case, starts with a letter, then letters, digits, '_' or '-'.
std::string pddl_name(std::string_view text, std::string_view fallback);

struct PddlText {
  std::string domain;
  std::string problem;
};

// The domain and problem of `model` in one flavour. Throws Error on an
// inconsistent model (validate_model's message).
PddlText write_pddl(const TaskModel& model, const PddlNames& names, PddlFlavour flavour);

// A number as PDDL problems carry it: fixed notation, shortest text that reads back the same.
std::string pddl_number(double value);
std::string pddl_number(float value);

}  // namespace taws
