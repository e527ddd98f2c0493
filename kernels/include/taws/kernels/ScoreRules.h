#pragma once
// The per-configuration rules of the built-in `ring` (reference profile) and
// `zone` (ROB-IS hard / soft records) families, shared by the CPU twins and
// the GPU kernels. They repeat plugins/common/RingGeometry.h and
// plugins/zone/ZonePlugin.cpp operation for operation (tests compare them).
#include <cmath>
#include <cstdint>

#include "taws/kernels/GridWalk.h"

namespace taws::kernels::rules {

// Half-width of the reference ring in standard deviations, as in RingGeometry.h.
inline constexpr double kRingHalfWidthSigmas = 2.0;
inline constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// The ring radius - 2σ < d < radius + 2σ on squared distances, as Ring::make.
struct RingBounds {
  double inner_sq, outer_sq;
};
TAWS_HD RingBounds ring_bounds(double radius, double std_dev) {
  const double inner = radius - kRingHalfWidthSigmas * std_dev;
  const double outer = radius + kRingHalfWidthSigmas * std_dev;
  return {inner > 0.0 ? inner * inner : -1.0, outer * outer};
}

TAWS_HD double distance_sq(double x, double y, double cx, double cy) {
  const double dx = x - cx, dy = y - cy;
  return dx * dx + dy * dy;
}

TAWS_HD bool inside(double d_sq, const RingBounds& b) { return (d_sq > b.inner_sq) & (d_sq < b.outer_sq); }

// ROB-IS soft preference in the ring: clip(1 - N(d; radius, σ), 0, 1).
// NOTE: exp differs between glibc and CUDA in rare last bits; after the
// rounding to float the values agree except, very rarely, by one float ulp.
TAWS_HD float soft_zone_value(double d_sq, double radius, double std_dev) {
  const double k = -0.5 / (std_dev * std_dev);
  const double peak = 1.0 / (std_dev * ::sqrt(kTwoPi));
  const double u = ::sqrt(d_sq) - radius;
  const double f = 1.0 - peak * ::exp(k * u * u);
  return static_cast<float>(f < 0.0 ? 0.0 : (1.0 < f ? 1.0 : f));
}

}  // namespace taws::kernels::rules
