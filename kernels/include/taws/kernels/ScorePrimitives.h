#pragma once
// Host-evaluated score primitives (the capability of sdk/include/taws/plugin.h,
// taws_score_primitives) in the form the batch kernels read: flat arrays of
// prepared regions, polygon edges, profiles and line-of-sight gates, and the
// per-configuration rules shared by the CPU loops (kernels/cpu/Scoring.cpp)
// and the GPU kernel (kernels/cuda/Scoring.cu). The rules are the arithmetic
// plugin.h specifies, operation for operation; the engine reads and checks a
// plugin's declaration and fills a ScoreProgram with ScoreProgramBuilder.
//
// Bit-identical results need IEEE double arithmetic without fused
// multiply-adds: the CUDA library is built with --fmad=false, the CPU loops
// (kernels/cpu/Scoring.cpp) with -ffp-contract=off.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "taws/kernels/GridWalk.h"

namespace taws::kernels {

enum class RegionKind : std::uint32_t { disc, annulus, sector, polygon };
enum class ProfileKind : std::uint32_t { values, epsilon, gaussian, normal_dip, smooth };

// One region, with what its test needs computed once.
struct ScoreRegion {
  RegionKind kind = RegionKind::disc;
  std::uint32_t open = 0;  // boundary excluded (round regions)
  double cx = 0.0, cy = 0.0;
  double inner = 0.0, outer = 0.0;               // closed test and distance (a disc: 0, radius)
  double inner_sq = -1.0, outer_sq = 0.0;        // open test: inner_sq = -1 when there is no inner bound
  double ux = 1.0, uy = 0.0, cos_half = -2.0;    // sector: unit vector of the bearing, cos(arclen / 2)
  std::uint32_t first_edge = 0, edge_count = 0;  // polygon: edges in ScoreProgram::edges
};

// One polygon edge from (x0, y0) to (x1, y1), prepared for the crossing test
// and the point-to-segment distance.
struct ScoreEdge {
  double x0 = 0.0, y0 = 0.0, y1 = 0.0;
  double ex = 0.0, ey = 0.0;  // x1 - x0, y1 - y0
  double inv_len_sq = 0.0;    // 1 / |e|² (0 for a degenerate edge)
  double x_per_y = 0.0;       // ex / ey (0 when horizontal: such edges never cross)
};

// A line-of-sight gate: where the value differs from `blocked` and the sight
// line to (tx, ty) is blocked, the value becomes `blocked`.
struct ScoreGate {
  double tx = 0.0, ty = 0.0;
  float blocked = 0.0f;
  std::uint32_t exempt_target_cell = 0;
};

// One function: its regions (intersected), its profile, its gates.
struct ScoreFunction {
  std::uint32_t first_region = 0, region_count = 0;
  std::uint32_t first_gate = 0, gate_count = 0;
  ProfileKind profile = ProfileKind::values;
  float inside = 1.0f, outside = 0.0f;  // values; gaussian / normal_dip: outside; epsilon: 1 - epsilon, 1
  double px = 0.0, py = 0.0;            // gaussian / normal_dip: centre
  double mean = 0.0;
  double k = 0.0;        // -0.5 / std_dev²
  double peak = 0.0;     // normal_dip: 1 / (std_dev sqrt(2 pi))
  double epsilon = 0.0;  // smooth
};

// A view of a whole program (the owning form is ScoreProgramData).
struct ScoreProgram {
  const ScoreFunction* functions = nullptr;
  std::size_t function_count = 0;
  const ScoreRegion* regions = nullptr;
  std::size_t region_count = 0;
  const ScoreEdge* edges = nullptr;
  std::size_t edge_count = 0;
  const ScoreGate* gates = nullptr;
  std::size_t gate_count = 0;
  // True when some function has a line-of-sight gate.
  bool has_gates() const { return gate_count != 0; }
};

struct ScoreProgramData {
  std::vector<ScoreFunction> functions;
  std::vector<ScoreRegion> regions;
  std::vector<ScoreEdge> edges;
  std::vector<ScoreGate> gates;
  ScoreProgram view() const {
    return {functions.data(), functions.size(), regions.data(), regions.size(),
            edges.data(),     edges.size(),     gates.data(),   gates.size()};
  }
};

// Fills a ScoreProgramData function by function, computing the prepared
// numbers as plugin.h specifies (its parameters are those of taws_primitive;
// the caller has checked them). Each add_* adds to the function begun last.
class ScoreProgramBuilder {
 public:
  explicit ScoreProgramBuilder(ScoreProgramData& data) : data_(data) {}
  void begin_function();
  void add_disc(double cx, double cy, double radius, bool open);
  void add_annulus(double cx, double cy, double inner, double outer, bool open);
  void add_sector(double cx, double cy, double inner, double outer, double angle, double arclen, bool open);
  // `xy`: x0, y0, x1, y1, ... of `vertices` >= 3 vertices.
  void add_polygon(const double* xy, std::size_t vertices);
  void add_line_of_sight(double tx, double ty, float blocked, bool exempt_target_cell);
  void set_values(float inside, float outside);
  void set_epsilon(double epsilon);
  void set_gaussian(double cx, double cy, double mean, double std_dev, float outside);
  void set_normal_dip(double cx, double cy, double mean, double std_dev, float outside);
  void set_smooth(double epsilon, double std_dev);

 private:
  ScoreFunction& current() { return data_.functions.back(); }
  ScoreRegion& add_region(RegionKind kind, double cx, double cy, double inner, double outer, bool open);
  ScoreProgramData& data_;
};

namespace rules {

// Half-width of the ROB-IS reference ring in standard deviations: the ring is
// radius - 2σ < d < radius + 2σ, an open annulus.
inline constexpr double kRingHalfWidthSigmas = 2.0;
inline constexpr double kPi = 3.14159265358979323846;

TAWS_HD double maximum(double a, double b) {
  return a < b ? b : a;
}
TAWS_HD double minimum(double a, double b) {
  return b < a ? b : a;
}
TAWS_HD double clamp(double v, double lo, double hi) {
  return v < lo ? lo : (hi < v ? hi : v);
}

// Round regions (disc, annulus, sector) at one configuration, dx, dy from
// the centre: open (boundary excluded, on squared distances) or closed, with
// or without the sector's bearing test.
template <bool kOpen, bool kSector>
TAWS_HD bool round_test(const ScoreRegion& r, double dx, double dy) {
  const double d_sq = dx * dx + dy * dy;
  bool in;
  double d = 0.0;
  if constexpr (kOpen) {
    in = (d_sq > r.inner_sq) & (d_sq < r.outer_sq);
    if constexpr (kSector) d = ::sqrt(d_sq);
  } else {
    d = ::sqrt(d_sq);
    in = !(maximum(maximum(r.inner - d, d - r.outer), 0.0) > 0.0);
  }
  if constexpr (kSector) in = in & (dx * r.ux + dy * r.uy >= d * r.cos_half);
  return in;
}

TAWS_HD bool round_inside(const ScoreRegion& r, double dx, double dy) {
  const bool sector = r.kind == RegionKind::sector;
  if (r.open) return sector ? round_test<true, true>(r, dx, dy) : round_test<true, false>(r, dx, dy);
  return sector ? round_test<false, true>(r, dx, dy) : round_test<false, false>(r, dx, dy);
}

// Distance to a disc or annulus (0 inside).
TAWS_HD double round_distance(const ScoreRegion& r, double dx, double dy) {
  const double d = ::sqrt(dx * dx + dy * dy);
  return maximum(maximum(r.inner - d, d - r.outer), 0.0);
}

// The crossing test of one polygon edge (crossing-number rule).
TAWS_HD bool edge_crosses(const ScoreEdge& e, double px, double py) {
  return ((e.y0 > py) != (e.y1 > py)) & (px < e.x0 + (py - e.y0) * e.x_per_y);
}

// Squared distance from a point to one polygon edge.
TAWS_HD double edge_distance_sq(const ScoreEdge& e, double px, double py) {
  const double wx = px - e.x0, wy = py - e.y0;
  const double t = clamp((wx * e.ex + wy * e.ey) * e.inv_len_sq, 0.0, 1.0);
  const double qx = wx - t * e.ex, qy = wy - t * e.ey;
  return qx * qx + qy * qy;
}

// Inside any region, one configuration (the GPU's form; the CPU loops run the
// same tests over blocks).
TAWS_HD bool region_inside(const ScoreRegion& r, const ScoreEdge* edges, double px, double py) {
  if (r.kind != RegionKind::polygon) return round_inside(r, px - r.cx, py - r.cy);
  bool odd = false;
  for (std::uint32_t k = 0; k < r.edge_count; ++k) odd = odd != edge_crosses(edges[r.first_edge + k], px, py);
  return odd;
}

TAWS_HD double region_distance(const ScoreRegion& r, const ScoreEdge* edges, double px, double py) {
  if (r.kind != RegionKind::polygon) return round_distance(r, px - r.cx, py - r.cy);
  bool odd = false;
  double best = walk::kInfinity;
  for (std::uint32_t k = 0; k < r.edge_count; ++k) {
    const ScoreEdge& e = edges[r.first_edge + k];
    odd = odd != edge_crosses(e, px, py);
    best = minimum(best, edge_distance_sq(e, px, py));
  }
  return odd ? 0.0 : ::sqrt(best);
}

// The profiles that depend on the distance to their own centre.
TAWS_HD float gaussian_value(const ScoreFunction& f, double px, double py) {
  const double dx = px - f.px, dy = py - f.py;
  const double u = ::sqrt(dx * dx + dy * dy) - f.mean;
  return static_cast<float>(::exp(f.k * u * u));
}
TAWS_HD float normal_dip_value(const ScoreFunction& f, double px, double py) {
  const double dx = px - f.px, dy = py - f.py;
  const double u = ::sqrt(dx * dx + dy * dy) - f.mean;
  return static_cast<float>(clamp(1.0 - f.peak * ::exp(f.k * u * u), 0.0, 1.0));
}
TAWS_HD float smooth_value(const ScoreFunction& f, double s) {
  return static_cast<float>(1.0 - f.epsilon * ::exp(f.k * s * s));
}

// The value of function f before its gates at one configuration.
TAWS_HD float function_value(const ScoreProgram& p, const ScoreFunction& f, double px, double py) {
  if (f.profile == ProfileKind::smooth) {
    return smooth_value(f, region_distance(p.regions[f.first_region], p.edges, px, py));
  }
  bool in = true;
  for (std::uint32_t k = 0; k < f.region_count && in; ++k)
    in = region_inside(p.regions[f.first_region + k], p.edges, px, py);
  if (!in) return f.outside;
  switch (f.profile) {
    case ProfileKind::gaussian:
      return gaussian_value(f, px, py);
    case ProfileKind::normal_dip:
      return normal_dip_value(f, px, py);
    default:
      return f.inside;
  }
}

}  // namespace rules

}  // namespace taws::kernels
