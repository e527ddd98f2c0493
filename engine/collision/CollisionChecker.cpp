#include "taws/collision/CollisionChecker.h"

namespace taws {

bool Bounds::contains(const double* q) const {
  for (std::size_t d = 0; d < lower.size(); ++d) {
    if (!(q[d] >= lower[d] && q[d] <= upper[d])) return false;
  }
  return true;
}

double CollisionChecker::distance(const double* a, const double* b) const {
  return euclidean_distance(a, b, dimension());
}

void CollisionChecker::motion_costs(std::span<const double> from, std::span<const double> to,
                                    std::span<const std::uint8_t> valid, std::span<float> cost) const {
  const std::size_t dim = dimension();
  for (std::size_t i = 0; i < valid.size(); ++i) {
    if (valid[i]) cost[i] = static_cast<float>(distance(from.data() + i * dim, to.data() + i * dim));
  }
}

bool CollisionChecker::point_valid(const double* q) const {
  std::uint8_t ok = 0;
  check_points({q, dimension()}, {&ok, 1});
  return ok != 0;
}

bool CollisionChecker::motion_valid(const double* a, const double* b) const {
  std::uint8_t ok = 0;
  check_motions({a, dimension()}, {b, dimension()}, {&ok, 1});
  return ok != 0;
}

}  // namespace taws
