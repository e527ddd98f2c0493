#pragma once
// The one planner interface: a task model and a deadline in,
// solved(plan) | unsolvable | timeout | error out. The embedded planner,
// external PDDL planners and planner plugins all implement it.
#include <string>
#include <utility>

#include "taws/core/StopToken.h"
#include "taws/core/Stopwatch.h"
#include "taws/task/TaskModel.h"

namespace taws {

enum class PlanStatus { solved, unsolvable, timeout, error };
const char* to_string(PlanStatus status);

struct PlannerResult {
  PlanStatus status = PlanStatus::error;
  Plan plan;                   // when solved
  bool optimal = false;        // solved and proven optimal for the model's objective
  std::string message;         // why, for unsolvable / timeout / error
  double seconds = 0.0;        // wall time spent
  std::uint64_t expanded = 0;  // search effort (states, iterations), for reports

  // Sets the outcome and returns a copy: `return result.finish(status, message, clock.seconds());`.
  PlannerResult finish(PlanStatus outcome, std::string why, double wall_seconds) {
    status = outcome;
    message = std::move(why);
    seconds = wall_seconds;
    return *this;
  }
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  // Must return by the deadline (a little after it at most) with the best it has.
  virtual PlannerResult solve(const TaskModel& model, const StopToken& stop) = 0;
};

}  // namespace taws
