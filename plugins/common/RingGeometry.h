#pragma once
// The reference ring ("doughnut") and ring-sector ("banana") geometry of the
// ROB-IS dataset, shared by the ring, sector and zone plugins. Header-only,
// no dependency beyond the standard library. Loops run over struct-of-arrays
// coordinates without branches so that the compiler can vectorise them.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace taws_builtin {

// Declared bounds of the ring, sector and zone options. The host reads a
// (0, 0) pair as "unbounded"; these plugins declare real bounds instead.
inline constexpr double kMaxCoordinate = 1e6;  // metres: far beyond any map
inline constexpr double kMaxLength = 1e4;      // metres: radii, widths, deviations
inline constexpr double kMaxDuration = 1e6;    // seconds
inline constexpr double kMaxListLength = 1e6;  // numbers in a list field, records in a list

// Half-width of the reference ring in standard deviations: the ring is
// radius - 2σ < d < radius + 2σ (strict), as in ROB-IS.
inline constexpr double kRingHalfWidthSigmas = 2.0;

// The annulus radius - 2σ < d < radius + 2σ around (cx, cy), tested on
// squared distances.
struct Ring {
  double cx = 0.0, cy = 0.0;
  double radius = 0.0;
  double std_dev = 1.0;
  double inner_sq = -1.0;  // (radius - 2σ)², or -1 when radius - 2σ < 0 (every d >= 0 passes)
  double outer_sq = 0.0;   // (radius + 2σ)²

  static Ring make(double cx, double cy, double radius, double std_dev) {
    Ring r;
    r.cx = cx;
    r.cy = cy;
    r.radius = radius;
    r.std_dev = std_dev;
    const double inner = radius - kRingHalfWidthSigmas * std_dev;
    const double outer = radius + kRingHalfWidthSigmas * std_dev;
    r.inner_sq = inner > 0.0 ? inner * inner : -1.0;
    r.outer_sq = outer * outer;
    return r;
  }
  bool contains_sq(double d_sq) const { return d_sq > inner_sq && d_sq < outer_sq; }
  // exp(-(d - radius)² / (2σ²))
  double gaussian(double d) const {
    const double u = (d - radius) / std_dev;
    return std::exp(-0.5 * u * u);
  }
  // The normal density N(d; radius, σ).
  double density(double d) const { return gaussian(d) / (std_dev * std::sqrt(2.0 * std::numbers::pi)); }
};

// The bearings within ±arclen/2 of `angle`, seen from a centre. The test is
// dot(u, v) >= |v| cos(arclen/2) with u the unit vector of `angle`, which is
// the angular distance test with the wrap-around at ±π built in (no atan2,
// no branch). At the centre itself (v = 0) every bearing passes.
struct Sector {
  double ux = 1.0, uy = 0.0;
  double cos_half = -2.0;  // below -1: the full circle

  static Sector make(double angle, double arclen) {
    Sector s;
    s.ux = std::cos(angle);
    s.uy = std::sin(angle);
    const double half = 0.5 * arclen;
    s.cos_half = half >= std::numbers::pi ? -2.0 : std::cos(half);
    return s;
  }
  bool contains(double dx, double dy, double d) const { return dx * ux + dy * uy >= d * cos_half; }
};

enum class RingProfile { reference, gaussian };

// ω of one ring (optionally limited to a sector) at n configurations, before
// any line-of-sight test: reference = 1 inside, gaussian = exp(-(d-r)²/(2σ²))
// inside; 0 outside.
template <bool kWithSector>
inline void ring_values(const Ring& ring, const Sector& sector, RingProfile profile, const double* x, const double* y,
                        std::uint64_t n, float* out) {
  const double cx = ring.cx, cy = ring.cy, lo = ring.inner_sq, hi = ring.outer_sq;
  if (profile == RingProfile::reference) {
    for (std::uint64_t i = 0; i < n; ++i) {
      const double dx = x[i] - cx, dy = y[i] - cy;
      const double d_sq = dx * dx + dy * dy;
      bool in = (d_sq > lo) & (d_sq < hi);
      if constexpr (kWithSector) in = in & sector.contains(dx, dy, std::sqrt(d_sq));
      out[i] = in ? 1.0f : 0.0f;
    }
  } else {
    const double r = ring.radius, k = -0.5 / (ring.std_dev * ring.std_dev);
    for (std::uint64_t i = 0; i < n; ++i) {
      const double dx = x[i] - cx, dy = y[i] - cy;
      const double d_sq = dx * dx + dy * dy;
      const double d = std::sqrt(d_sq);
      bool in = (d_sq > lo) & (d_sq < hi);
      if constexpr (kWithSector) in = in & sector.contains(dx, dy, d);
      const double u = d - r;
      out[i] = in ? static_cast<float>(std::exp(k * u * u)) : 0.0f;
    }
  }
}

}  // namespace taws_builtin
