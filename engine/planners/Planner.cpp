#include "taws/planners/Planner.h"

namespace taws {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::solved:
      return "solved";
    case PlanStatus::unsolvable:
      return "unsolvable";
    case PlanStatus::timeout:
      return "timeout";
    case PlanStatus::error:
      return "error";
  }
  return "?";
}

}  // namespace taws
