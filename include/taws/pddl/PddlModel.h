#pragma once
// A ROSPlan-convention PDDL task (domain + problem) read back into a task
// model: what PddlWriter writes (every flavour), the reference
// domain_turtlebot_demo.pddl with its problems, and its classical form. Lets
// plans of any planner be checked against PDDL that taws did not write, and
// proves the export round-trips.
//
// Read: the start from (robot_at R W) (moved to waypoint 0), travel from
// (distance A B) (divided by the cost scale in classical domains, those with
// neither durative actions nor :fluents; a
// missing pair is unreachable), one activity per (action, object) that the
// action can take (pending in the initial state, and part_of some order when
// the action asks for one), availability from the action's (P ?wp ?x)
// condition, durations from :duration or the total-cost increase, goal groups
// from (>= (order_complete G) k), (DONE x) atoms or (order_count G nK), and
// precedence from (before A B) facts. Penalty rates are 0; every waypoint may
// be stopped at.
#include <string>

#include "taws/pddl/PddlDomain.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/pddl/PddlWriter.h"
#include "taws/task/TaskModel.h"

namespace taws {

struct PddlTask {
  TaskModel model;
  PddlNames names;
};

// Throws Error naming `where` and what does not fit the conventions.
PddlTask model_from_pddl(const PddlDomain& domain, const PddlProblem& problem, const std::string& where,
                         double cost_scale = kClassicalCostScale);

}  // namespace taws
