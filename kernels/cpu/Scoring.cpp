// The CPU evaluation of host-evaluated score primitives (ScorePrimitives.h):
// per function, loops over blocks of configurations, each region, profile and
// gate one pass, branch-free where the compiler can vectorise it. The GPU
// kernel (cuda/Scoring.cu) runs the same rules one configuration at a time.
// Also the program builder, and the ring / zone sets of Device.h as programs.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "taws/kernels/Device.h"
#include "taws/kernels/ScorePrimitives.h"

namespace taws::kernels {

namespace {

// Configurations per pass: the scratch space of a block lives on the stack.
constexpr std::size_t kBlock = 256;
// Configurations per task of the whole-set entry points.
constexpr std::size_t kItemGrain = 1024;

// in[i] (1 or 0, doubles so that the loops vectorise with the double tests)
// becomes 0 where the configuration is outside the region.
template <bool kOpen, bool kSector>
void round_block(const ScoreRegion& r, const double* x, const double* y, std::size_t m, double* in) {
  const double cx = r.cx, cy = r.cy;
  for (std::size_t i = 0; i < m; ++i) in[i] = rules::round_test<kOpen, kSector>(r, x[i] - cx, y[i] - cy) ? in[i] : 0.0;
}

// The crossing parity is a +1 / -1 double so that the edge loop vectorises.
void polygon_block(const ScoreProgram& p, const ScoreRegion& r, const double* x, const double* y, std::size_t m,
                   double* in) {
  double parity[kBlock];
  std::fill(parity, parity + m, 1.0);
  for (std::uint32_t k = 0; k < r.edge_count; ++k) {
    const ScoreEdge e = p.edges[r.first_edge + k];
    for (std::size_t i = 0; i < m; ++i) parity[i] = rules::edge_crosses(e, x[i], y[i]) ? -parity[i] : parity[i];
  }
  for (std::size_t i = 0; i < m; ++i) in[i] = parity[i] < 0.0 ? in[i] : 0.0;
}

void region_block(const ScoreProgram& p, const ScoreRegion& r, const double* x, const double* y, std::size_t m,
                  double* in) {
  const bool sector = r.kind == RegionKind::sector;
  if (r.kind == RegionKind::polygon) return polygon_block(p, r, x, y, m, in);
  if (r.open) return sector ? round_block<true, true>(r, x, y, m, in) : round_block<true, false>(r, x, y, m, in);
  return sector ? round_block<false, true>(r, x, y, m, in) : round_block<false, false>(r, x, y, m, in);
}

// s[i] = distance to the region (0 inside): the SMOOTH profile's input.
void distance_block(const ScoreProgram& p, const ScoreRegion& r, const double* x, const double* y, std::size_t m,
                    double* s) {
  if (r.kind != RegionKind::polygon) {
    const double cx = r.cx, cy = r.cy;
    for (std::size_t i = 0; i < m; ++i) s[i] = rules::round_distance(r, x[i] - cx, y[i] - cy);
    return;
  }
  double parity[kBlock];
  std::fill(parity, parity + m, 1.0);
  std::fill(s, s + m, walk::kInfinity);
  for (std::uint32_t k = 0; k < r.edge_count; ++k) {
    const ScoreEdge e = p.edges[r.first_edge + k];
    for (std::size_t i = 0; i < m; ++i) {
      parity[i] = rules::edge_crosses(e, x[i], y[i]) ? -parity[i] : parity[i];
      s[i] = rules::minimum(s[i], rules::edge_distance_sq(e, x[i], y[i]));
    }
  }
  for (std::size_t i = 0; i < m; ++i) s[i] = parity[i] < 0.0 ? 0.0 : std::sqrt(s[i]);
}

// One function at m <= kBlock configurations.
void function_block(const ScoreProgram& p, const ScoreFunction& f, const double* x, const double* y, std::size_t m,
                    float* out, const SightTest* sight) {
  if (f.profile == ProfileKind::smooth) {
    double s[kBlock];
    distance_block(p, p.regions[f.first_region], x, y, m, s);
    for (std::size_t i = 0; i < m; ++i) out[i] = rules::smooth_value(f, s[i]);
  } else {
    double in[kBlock];
    std::fill(in, in + m, 1.0);
    for (std::uint32_t k = 0; k < f.region_count; ++k) region_block(p, p.regions[f.first_region + k], x, y, m, in);
    const float inside = f.inside, outside = f.outside;
    switch (f.profile) {
      case ProfileKind::gaussian:
        // exp only where it is used: it does not vectorise anyway.
        for (std::size_t i = 0; i < m; ++i) out[i] = in[i] != 0.0 ? rules::gaussian_value(f, x[i], y[i]) : outside;
        break;
      case ProfileKind::normal_dip:
        for (std::size_t i = 0; i < m; ++i) out[i] = in[i] != 0.0 ? rules::normal_dip_value(f, x[i], y[i]) : outside;
        break;
      default:
        for (std::size_t i = 0; i < m; ++i) out[i] = in[i] != 0.0 ? inside : outside;
        break;
    }
  }
  for (std::uint32_t k = 0; k < f.gate_count; ++k) {
    const ScoreGate& g = p.gates[f.first_gate + k];
    const float blocked = g.blocked;
    const double tx = g.tx, ty = g.ty;
    const bool exempt = g.exempt_target_cell != 0;
    // The configurations to test, gathered without a branch (most are not).
    std::uint32_t test[kBlock];
    std::size_t tests = 0;
    for (std::size_t i = 0; i < m; ++i) {
      test[tests] = static_cast<std::uint32_t>(i);
      tests += out[i] != blocked;
    }
    for (std::size_t t = 0; t < tests; ++t) {
      const std::uint32_t i = test[t];
      if (!sight->clear(x[i], y[i], tx, ty, exempt)) out[i] = blocked;
    }
  }
}

}  // namespace

// ------------------------------------------------------------ builder -- //

void ScoreProgramBuilder::begin_function() {
  ScoreFunction f;
  f.first_region = static_cast<std::uint32_t>(data_.regions.size());
  f.first_gate = static_cast<std::uint32_t>(data_.gates.size());
  data_.functions.push_back(f);
}

ScoreRegion& ScoreProgramBuilder::add_region(RegionKind kind, double cx, double cy, double inner, double outer,
                                             bool open) {
  ScoreRegion r;
  r.kind = kind;
  r.open = open ? 1 : 0;
  r.cx = cx;
  r.cy = cy;
  r.inner = inner;
  r.outer = outer;
  r.inner_sq = inner > 0.0 ? inner * inner : -1.0;
  r.outer_sq = outer * outer;
  data_.regions.push_back(r);
  ++current().region_count;
  return data_.regions.back();
}

void ScoreProgramBuilder::add_disc(double cx, double cy, double radius, bool open) {
  add_region(RegionKind::disc, cx, cy, 0.0, radius, open);
}

void ScoreProgramBuilder::add_annulus(double cx, double cy, double inner, double outer, bool open) {
  add_region(RegionKind::annulus, cx, cy, inner, outer, open);
}

void ScoreProgramBuilder::add_sector(double cx, double cy, double inner, double outer, double angle, double arclen,
                                     bool open) {
  ScoreRegion& r = add_region(RegionKind::sector, cx, cy, inner, outer, open);
  r.ux = std::cos(angle);
  r.uy = std::sin(angle);
  const double half = 0.5 * arclen;
  r.cos_half = half >= rules::kPi ? -2.0 : std::cos(half);
}

void ScoreProgramBuilder::add_polygon(const double* xy, std::size_t vertices) {
  ScoreRegion& r = add_region(RegionKind::polygon, 0.0, 0.0, 0.0, 0.0, false);
  r.first_edge = static_cast<std::uint32_t>(data_.edges.size());
  const std::size_t n = vertices;
  r.edge_count = static_cast<std::uint32_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    ScoreEdge e;
    e.x0 = xy[2 * i];
    e.y0 = xy[2 * i + 1];
    e.y1 = xy[2 * j + 1];
    e.ex = xy[2 * j] - e.x0;
    e.ey = e.y1 - e.y0;
    const double len_sq = e.ex * e.ex + e.ey * e.ey;
    e.inv_len_sq = len_sq > 0.0 ? 1.0 / len_sq : 0.0;
    e.x_per_y = e.ey != 0.0 ? e.ex / e.ey : 0.0;
    data_.edges.push_back(e);
  }
}

void ScoreProgramBuilder::add_line_of_sight(double tx, double ty, float blocked, bool exempt_target_cell) {
  data_.gates.push_back({tx, ty, blocked, exempt_target_cell ? 1u : 0u});
  ++current().gate_count;
}

void ScoreProgramBuilder::set_values(float inside, float outside) {
  current().profile = ProfileKind::values;
  current().inside = inside;
  current().outside = outside;
}

void ScoreProgramBuilder::set_epsilon(double epsilon) {
  current().profile = ProfileKind::epsilon;
  current().inside = static_cast<float>(1.0 - epsilon);
  current().outside = 1.0f;
  current().epsilon = epsilon;
}

void ScoreProgramBuilder::set_gaussian(double cx, double cy, double mean, double std_dev, float outside) {
  ScoreFunction& f = current();
  f.profile = ProfileKind::gaussian;
  f.px = cx;
  f.py = cy;
  f.mean = mean;
  f.k = -0.5 / (std_dev * std_dev);
  f.outside = outside;
}

void ScoreProgramBuilder::set_normal_dip(double cx, double cy, double mean, double std_dev, float outside) {
  ScoreFunction& f = current();
  f.profile = ProfileKind::normal_dip;
  f.px = cx;
  f.py = cy;
  f.mean = mean;
  f.k = -0.5 / (std_dev * std_dev);
  f.peak = 1.0 / (std_dev * std::sqrt(2.0 * rules::kPi));
  f.outside = outside;
}

void ScoreProgramBuilder::set_smooth(double epsilon, double std_dev) {
  ScoreFunction& f = current();
  f.profile = ProfileKind::smooth;
  f.epsilon = epsilon;
  f.k = -0.5 / (std_dev * std_dev);
}

// ----------------------------------------------------------- evaluation -- //

bool GridSight::clear(double x0, double y0, double x1, double y1, bool exempt_target_cell) const {
  double gx0, gy0, gx1, gy1;
  grid_.frame.to_grid(x0, y0, gx0, gy0);
  grid_.frame.to_grid(x1, y1, gx1, gy1);
  const std::uint8_t* cells = grid_.occupied.blocked;
  return walk::segment_clear(grid_.occupied.width, grid_.occupied.height, gx0, gy0, gx1, gy1, exempt_target_cell,
                             [cells](std::uint64_t c) { return cells[c] != 0; });
}

void score_primitives(const ScoreProgram& program, std::size_t first, std::size_t count, const double* x,
                      const double* y, std::size_t n, float* out, std::size_t stride, const SightTest* sight) {
  for (std::size_t j = 0; j < count; ++j) {
    const ScoreFunction& f = program.functions[first + j];
    float* row = out + j * stride;
    for (std::size_t base = 0; base < n; base += kBlock) {
      function_block(program, f, x + base, y + base, std::min(kBlock, n - base), row + base, sight);
    }
  }
}

// ------------------------------------------ the ring and zone families -- //

namespace {

ScoreProgramData ring_program(const RingSet& rings, bool line_of_sight) {
  ScoreProgramData data;
  ScoreProgramBuilder b(data);
  for (std::size_t j = 0; j < rings.count; ++j) {
    const double r = rings.radius[j], s = rings.std_dev[j];
    b.begin_function();
    b.add_annulus(rings.cx[j], rings.cy[j], r - rules::kRingHalfWidthSigmas * s, r + rules::kRingHalfWidthSigmas * s,
                  true);
    if (line_of_sight) b.add_line_of_sight(rings.cx[j], rings.cy[j], 0.0f, true);
  }
  return data;
}

ScoreProgramData zone_program(const ZoneSet& zones) {
  ScoreProgramData data;
  ScoreProgramBuilder b(data);
  for (std::size_t j = 0; j < zones.count; ++j) {
    const double r = zones.radius[j], s = zones.std_dev[j];
    b.begin_function();
    b.add_annulus(zones.cx[j], zones.cy[j], r - rules::kRingHalfWidthSigmas * s, r + rules::kRingHalfWidthSigmas * s,
                  true);
    if (zones.hard[j]) {
      b.set_values(0.0f, 1.0f);
    } else {
      b.set_normal_dip(zones.cx[j], zones.cy[j], r, s, 1.0f);
    }
  }
  return data;
}

// All functions of `program` at every configuration, in parallel blocks.
void score_all(const ScoreProgram& program, const double* x, const double* y, std::size_t n, float* out,
               std::size_t stride, const SightTest* sight) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kItemGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    score_primitives(program, 0, program.function_count, x + r.begin(), y + r.begin(), r.size(), out + r.begin(),
                     stride, sight);
  });
}

}  // namespace

void score_rings(const double* x, const double* y, std::size_t n, const RingSet& rings, const SightGrid* sight,
                 float* out, std::size_t stride) {
  const bool line_of_sight = rings.line_of_sight && sight;
  const ScoreProgramData data = ring_program(rings, line_of_sight);
  if (!line_of_sight) return score_all(data.view(), x, y, n, out, stride, nullptr);
  const GridSight grid(*sight);
  score_all(data.view(), x, y, n, out, stride, &grid);
}

void score_zones(const double* x, const double* y, std::size_t n, const ZoneSet& zones, float* out,
                 std::size_t stride) {
  const ScoreProgramData data = zone_program(zones);
  score_all(data.view(), x, y, n, out, stride, nullptr);
}

bool score_rings_cuda(const double* x, const double* y, std::size_t n, const RingSet& rings, const SightGrid* sight,
                      float* out, std::size_t stride, std::string* error, CudaTiming* timing) {
  if (rings.line_of_sight && !sight) {
    if (error) *error = "score_rings_cuda: line of sight needs the sight grid";
    return false;
  }
  const ScoreProgramData data = ring_program(rings, rings.line_of_sight);
  return score_primitives_cuda(data.view(), x, y, n, out, stride, rings.line_of_sight ? sight : nullptr, error, timing);
}

bool score_zones_cuda(const double* x, const double* y, std::size_t n, const ZoneSet& zones, float* out,
                      std::size_t stride, std::string* error, CudaTiming* timing) {
  const ScoreProgramData data = zone_program(zones);
  return score_primitives_cuda(data.view(), x, y, n, out, stride, nullptr, error, timing);
}

}  // namespace taws::kernels
