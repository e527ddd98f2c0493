#pragma once
#include <span>

#include "taws/collision/CollisionChecker.h"

namespace taws {

// Throws Error("start: ...") unless `start` has the checker's dimension, lies in
// its bounds and is collision free.
void require_valid_start(const CollisionChecker& checker, std::span<const double> start);

}  // namespace taws
