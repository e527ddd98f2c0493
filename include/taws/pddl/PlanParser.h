#pragma once
// Plans as third-party planners print them, and their mapping back to model steps.
//  - timed (POPF, OPTIC, LPG-td, ENHSP): "0.000: (goto_waypoint kenny wp0 wp3)  [2.310]",
//    LPG-td's "0.0003:   (GOTO_WAYPOINT KENNY WP0 WP3) [D:0.6230; C:0.1000]";
//    POPF / OPTIC print several improving plans in one run: every maximal run
//    of plan lines is one plan, the last complete one is the best;
//  - sequential (Fast Downward's sas_plan): "(goto_waypoint kenny wp0 wp1)" lines,
//    "; cost = 1663 (unit cost)" comments.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "taws/pddl/PddlWriter.h"
#include "taws/task/PlanValidator.h"
#include "taws/task/TaskModel.h"

namespace taws {

struct PlanAction {
  std::optional<double> start;     // timed plans
  std::optional<double> duration;  // when printed
  std::string name;                // lower case (PDDL is case-insensitive)
  std::vector<std::string> args;
  std::size_t line = 0;  // 1-based line in the text
};

struct PlanBlock {
  std::vector<PlanAction> actions;
  // The block runs to the end of the text: when the planner was killed it may be cut short.
  bool at_end = false;
};

struct PlannerOutput {
  std::vector<PlanBlock> plans;  // timed plans in the order printed
  std::string unsolvable;        // the line saying the problem has no plan ("" when none)
};

// Reads a planner's console output: timed plan blocks and the known
// "no plan exists" messages (POPF/OPTIC ";; Problem unsolvable!", Fast
// Downward "Search stopped without finding a solution.", LPG-td, ENHSP).
PlannerOutput parse_planner_output(std::string_view text);

// Reads a plan file (timed or sequential lines, ';' comments, blank lines).
// Throws Error("NAME: line L: ...") on a line that is neither.
std::vector<PlanAction> parse_plan_file(std::string_view text, const std::string& name);

// A plan from any planner's file or console output: the whole text as a plan
// file when it is one, else its last printed timed plan (console output with
// progress lines, LPG-td's "Time" lines, ...). `printed_plans` counts the
// printed plans (0 when read as a plan file). Throws Error when neither works.
struct PlanText {
  std::vector<PlanAction> actions;
  std::size_t printed_plans = 0;
};
PlanText read_plan_text(std::string_view text, const std::string& name);

struct MappedPlan {
  bool ok = false;
  std::string error;  // why the actions do not name model steps
  Plan plan;          // the steps, with the planner's times (use_times) or the model's
};

// Maps actions to model steps through the export's names: goto_waypoint ROBOT
// FROM TO, and ACTION ROBOT WAYPOINT OBJECT [ORDER ...] for activities. With
// `use_times` (temporal plans) the printed start times and durations are kept
// (missing durations come from the model) and the steps are ordered by start;
// otherwise the steps run back to back as the model times them.
MappedPlan map_plan(const std::vector<PlanAction>& actions, const TaskModel& model, const PddlNames& names,
                    bool use_times);

// A plan in POPF's timed form over the export's names (times and durations
// with three decimals): "0.000: (goto_waypoint kenny wp0 wp3)  [2.310]".
std::string write_timed_plan(const Plan& plan, const PddlNames& names);

struct ExternalPlanCheck {
  bool valid = false;
  std::string reason;  // mapping error or the validator's reason
  Plan plan;           // when valid: the planner's steps timed by the model, back to back
};

// map_plan, then validate_plan on the planner's own timing; the accepted plan
// is the same steps re-timed by the model (removing the planners' epsilon
// gaps and 3-decimal rounding) so durations compare across planners.
ExternalPlanCheck check_external_plan(const std::vector<PlanAction>& actions, const TaskModel& model,
                                      const PddlNames& names, bool use_times, double tolerance = kPlanTimeTolerance);

}  // namespace taws
