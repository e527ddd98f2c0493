// A PDDL planner program for the external-planner tests: reads a ROSPlan-style
// domain and problem (model_from_pddl), solves the task with the embedded
// planner and prints the plan as POPF does (progress line, ";;;; Solution
// Found", "t: (action args)  [d]" lines), or ";; Problem unsolvable!" with
// exit code 1. It lets the anytime loop drive a real separate planner process
// on every sample it draws.
//
//   taws_test_pddl_planner DOMAIN PROBLEM [SECONDS]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "taws/pddl/PddlDomain.h"
#include "taws/pddl/PddlModel.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/pddl/PlanParser.h"
#include "taws/planners/EmbeddedPlanner.h"

namespace {

constexpr double kDefaultSeconds = 10.0;
constexpr int kExitUnsolvable = 1;
constexpr int kExitError = 2;

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s DOMAIN PROBLEM [SECONDS]\n", argv[0]);
    return kExitError;
  }
  try {
    const double seconds = argc > 3 ? std::strtod(argv[3], nullptr) : kDefaultSeconds;
    const taws::PddlTask task =
        taws::model_from_pddl(taws::load_pddl_domain(argv[1]), taws::load_pddl_problem(argv[2]), argv[2]);
    std::printf("Resorting to best-first search\n");
    const taws::PlannerResult r = taws::EmbeddedPlanner().solve(task.model, taws::StopToken::after(seconds));
    if (r.status == taws::PlanStatus::unsolvable) {
      std::printf(";; Problem unsolvable!\n");
      return kExitUnsolvable;
    }
    if (r.status != taws::PlanStatus::solved) {
      std::fprintf(stderr, "no plan: %s\n", r.message.c_str());
      return kExitError;
    }
    std::printf(";;;; Solution Found\n; Time %.2f\n%s", r.seconds, taws::write_timed_plan(r.plan, task.names).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitError;
  }
}
