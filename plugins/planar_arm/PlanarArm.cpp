#include "PlanarArm.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace taws_builtin {

namespace {

// Squared distance from point (x, y) to the segment [(ax, ay), (bx, by)].
double point_segment_sq(double x, double y, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double len_sq = dx * dx + dy * dy;
  double t = len_sq > 0.0 ? ((x - ax) * dx + (y - ay) * dy) / len_sq : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = ax + t * dx - x, ey = ay + t * dy - y;
  return ex * ex + ey * ey;
}

double cross(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

// Squared distance between segments [a, b] and [c, d]: 0 when they cross,
// otherwise the smallest endpoint-to-segment distance (exact in 2-D; touching
// and collinear overlaps give 0 through an endpoint).
double segment_segment_sq(double ax, double ay, double bx, double by, double cx, double cy, double dx, double dy) {
  const double o1 = cross(ax, ay, bx, by, cx, cy), o2 = cross(ax, ay, bx, by, dx, dy);
  const double o3 = cross(cx, cy, dx, dy, ax, ay), o4 = cross(cx, cy, dx, dy, bx, by);
  if (((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))) {
    return 0.0;
  }
  return std::min({point_segment_sq(ax, ay, cx, cy, dx, dy), point_segment_sq(bx, by, cx, cy, dx, dy),
                   point_segment_sq(cx, cy, ax, ay, bx, by), point_segment_sq(dx, dy, ax, ay, bx, by)});
}

}  // namespace

PlanarArm::PlanarArm(PlanarArmParams params) : p_(std::move(params)) {
  self_clearance_sq_ = 4.0 * p_.link_radius * p_.link_radius;
  for (const Circle& c : p_.obstacles) {
    const double r = c.radius + p_.link_radius;
    obstacle_clearance_sq_.push_back(r * r);
  }
}

void PlanarArm::forward(const double* q, double* px, double* py) const {
  const std::size_t k = links();
  double theta = 0.0;
  px[0] = p_.base_x;
  py[0] = p_.base_y;
  for (std::size_t i = 0; i < k; ++i) {
    theta += q[i];
    px[i + 1] = px[i] + p_.lengths[i] * std::cos(theta);
    py[i + 1] = py[i] + p_.lengths[i] * std::sin(theta);
  }
}

bool PlanarArm::within_limits(const double* q) const {
  for (std::size_t i = 0; i < links(); ++i) {
    if (!(q[i] >= p_.lower[i] && q[i] <= p_.upper[i])) return false;  // NaN is outside
  }
  return true;
}

bool PlanarArm::collides(const double* px, const double* py) const {
  const std::size_t k = links();
  for (std::size_t o = 0; o < p_.obstacles.size(); ++o) {
    const Circle& c = p_.obstacles[o];
    for (std::size_t i = 0; i < k; ++i) {
      if (point_segment_sq(c.x, c.y, px[i], py[i], px[i + 1], py[i + 1]) < obstacle_clearance_sq_[o]) return true;
    }
  }
  if (p_.self_collision) {
    for (std::size_t i = 0; i + 2 < k; ++i) {
      for (std::size_t j = i + 2; j < k; ++j) {
        const double d = segment_segment_sq(px[i], py[i], px[i + 1], py[i + 1], px[j], py[j], px[j + 1], py[j + 1]);
        if (d == 0.0 || d < self_clearance_sq_) return true;
      }
    }
  }
  return false;
}

bool PlanarArm::config_valid(const double* q) const {
  if (!within_limits(q)) return false;
  std::array<double, kMaxLinks + 1> px, py;
  forward(q, px.data(), py.data());
  return !collides(px.data(), py.data());
}

bool PlanarArm::motion_valid(const double* from, const double* to) const {
  if (!config_valid(from) || !config_valid(to)) return false;
  const std::size_t k = links();
  double largest = 0.0;
  for (std::size_t i = 0; i < k; ++i) largest = std::max(largest, std::abs(to[i] - from[i]));
  const double steps_real = std::ceil(largest / p_.resolution);
  if (!(steps_real >= 1.0)) return steps_real == 0.0;  // no motion (NaN cannot get here: limits refuse it)
  const auto steps = static_cast<std::uint64_t>(steps_real);
  // Interior configurations k = 1 .. steps - 1, coarse to fine (k = stride *
  // odd), so that a collision in the middle is found early.
  std::uint64_t stride = 1;
  while (stride * 2 < steps) stride *= 2;
  std::array<double, kMaxLinks> q;
  std::array<double, kMaxLinks + 1> px, py;
  for (; stride >= 1; stride /= 2) {
    for (std::uint64_t s = stride; s < steps; s += 2 * stride) {
      const double t = double(s) / double(steps);
      for (std::size_t i = 0; i < k; ++i) q[i] = from[i] + t * (to[i] - from[i]);
      // Interior points of a motion between configurations within the limits
      // stay within them (the limits are a box).
      forward(q.data(), px.data(), py.data());
      if (collides(px.data(), py.data())) return false;
    }
  }
  return true;
}

}  // namespace taws_builtin
