#include "taws/roadmap/StartCheck.h"

#include <cmath>

#include "taws/core/Error.h"
#include "taws/core/Format.h"

namespace taws {

void require_valid_start(const CollisionChecker& checker, std::span<const double> start) {
  if (start.size() != checker.dimension()) {
    throw Error("start: expected " + std::to_string(checker.dimension()) + " coordinates, got " +
                std::to_string(start.size()));
  }
  std::string text = "(";
  for (std::size_t d = 0; d < start.size(); ++d) {
    if (!std::isfinite(start[d])) throw Error("start: coordinates must be finite numbers");
    text += (d ? ", " : "") + format_double(start[d]);
  }
  text += ")";
  if (!checker.bounds().contains(start.data())) throw Error("start: " + text + " is outside the map");
  if (!checker.point_valid(start.data())) throw Error("start: " + text + " is in an obstacle");
}

}  // namespace taws
