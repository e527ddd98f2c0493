#pragma once
// Random inputs shared by the CPU-twin and the CUDA tests: roadmap-like
// graphs, occupancy masks, segments (many of them through lattice points and
// corners, where traversals must break ties identically), rings and zones.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "taws/core/Random.h"
#include "taws/kernels/Device.h"
#include "taws/kernels/ShortestPaths.h"

namespace taws::test {

inline constexpr float kInf = std::numeric_limits<float>::infinity();

// A symmetric graph of `nodes` points in the unit square, each joined to about
// `degree` others nearby, Euclidean weights; a few isolated nodes keep +inf in the rows.
struct CsrGraph {
  std::vector<std::uint64_t> offsets;
  std::vector<std::uint32_t> targets;
  std::vector<float> weights;
  kernels::CsrView view() const { return {offsets.size() - 1, offsets.data(), targets.data(), weights.data()}; }
};

inline CsrGraph random_graph(Rng& rng, std::size_t nodes, std::size_t degree) {
  std::vector<double> x(nodes), y(nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    x[i] = rng.uniform();
    y[i] = rng.uniform();
  }
  std::vector<std::vector<std::pair<std::uint32_t, float>>> adj(nodes);
  constexpr std::size_t kIsolatedEvery = 97;
  for (std::size_t i = 0; i < nodes; ++i) {
    if (i % kIsolatedEvery == kIsolatedEvery - 1) continue;
    for (std::size_t e = 0; e < degree / 2; ++e) {
      // Mostly near neighbours by index (points are random, so lengths vary), some long jumps.
      const std::size_t span = rng.uniform() < 0.9 ? 1 + rng.below(16) : 1 + rng.below(nodes);
      const std::size_t j = (i + span) % nodes;
      if (j == i || j % kIsolatedEvery == kIsolatedEvery - 1) continue;
      const float w = float(std::hypot(x[i] - x[j], y[i] - y[j]));
      adj[i].push_back({std::uint32_t(j), w});
      adj[j].push_back({std::uint32_t(i), w});
    }
  }
  CsrGraph g;
  g.offsets.push_back(0);
  for (const auto& list : adj) {
    for (const auto& [v, w] : list) {
      g.targets.push_back(v);
      g.weights.push_back(w);
    }
    g.offsets.push_back(g.targets.size());
  }
  return g;
}

// The dense cost matrix of a graph (row-major, leading dimension ld): 0 on the diagonal, +inf without an edge.
inline std::vector<float> dense_costs(const CsrGraph& g, std::size_t ld) {
  const std::size_t n = g.offsets.size() - 1;
  std::vector<float> d(n * ld, kInf);
  for (std::size_t i = 0; i < n; ++i) {
    d[i * ld + i] = 0.0f;
    for (std::uint64_t k = g.offsets[i]; k < g.offsets[i + 1]; ++k) {
      float& e = d[i * ld + g.targets[k]];
      e = std::min(e, g.weights[k]);
    }
  }
  return d;
}

// A mask with `blocks` random rectangles of up to 8 x 8 cells.
inline std::vector<std::uint8_t> random_mask(Rng& rng, std::uint32_t w, std::uint32_t h, int blocks) {
  std::vector<std::uint8_t> m(std::size_t(w) * h, 0);
  for (int b = 0; b < blocks; ++b) {
    const auto x0 = std::uint32_t(rng.below(w)), y0 = std::uint32_t(rng.below(h));
    const auto x1 = std::min<std::uint32_t>(w, x0 + 1 + std::uint32_t(rng.below(8)));
    const auto y1 = std::min<std::uint32_t>(h, y0 + 1 + std::uint32_t(rng.below(8)));
    for (std::uint32_t y = y0; y < y1; ++y)
      for (std::uint32_t x = x0; x < x1; ++x) m[std::size_t(y) * w + x] = 1;
  }
  return m;
}

// Segments (x0, y0, x1, y1) in grid coordinates: a third with endpoints on
// lattice points or cell edges (exact ties), some leaving the grid.
inline std::vector<double> random_segments(Rng& rng, std::uint32_t w, std::uint32_t h, std::size_t count,
                                           double max_len) {
  std::vector<double> s;
  s.reserve(4 * count);
  for (std::size_t i = 0; i < count; ++i) {
    double x0 = rng.uniform(0, w), y0 = rng.uniform(0, h);
    const double a = rng.uniform(0, 2 * std::numbers::pi), l = rng.uniform(0, max_len);
    double x1 = x0 + l * std::cos(a), y1 = y0 + l * std::sin(a);
    switch (i % 6) {
      case 0:
        x0 = std::floor(x0), y0 = std::floor(y0), x1 = std::round(x1), y1 = std::round(y1);
        break;
      case 1:
        x0 = std::floor(x0) + 0.5, y0 = std::floor(y0) + 0.5, x1 = std::floor(x1) + 0.5;
        break;
      case 2:
        y1 = y0;
        break;
      default:
        break;
    }
    s.insert(s.end(), {x0, y0, x1, y1});
  }
  return s;
}

// True when the segment passes within `tol` cells of a lattice point (a cell
// corner). There the engine's Embree path (float rays) and the exact
// traversal may disagree, as any two exact methods may: the segment touches
// two cells at a point only.
inline bool near_lattice_corner(double x0, double y0, double x1, double y1, double tol) {
  const double dx = x1 - x0, dy = y1 - y0;
  const auto check = [&](double a0, double da, double b0, double db) {
    if (std::abs(da) < 1e-12) return false;
    const double lo = std::min(a0, a0 + da), hi = std::max(a0, a0 + da);
    for (double a = std::ceil(lo); a <= hi; a += 1.0) {
      const double b = b0 + (a - a0) / da * db;
      if (std::abs(b - std::round(b)) < tol) return true;
    }
    return false;
  };
  return check(x0, dx, y0, dy) || check(y0, dy, x0, dx);
}

// Configurations in [0, side)^2 world metres, and rings / zones among them.
struct Points {
  std::vector<double> x, y;
};
inline Points random_points(Rng& rng, std::size_t n, double side) {
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    p.x.push_back(rng.uniform(0, side));
    p.y.push_back(rng.uniform(0, side));
  }
  return p;
}

struct RingArrays {
  std::vector<double> cx, cy, radius, std_dev;
  std::vector<std::uint8_t> hard;
  kernels::RingSet rings(bool line_of_sight) const {
    return {cx.data(), cy.data(), radius.data(), std_dev.data(), cx.size(), line_of_sight};
  }
  kernels::ZoneSet zones() const {
    return {cx.data(), cy.data(), radius.data(), std_dev.data(), hard.data(), cx.size()};
  }
};
// Radii and spreads like the dataset's (1.3 / 0.3) and its small door regions; a radius below 2σ
// makes the ring a disc.
inline RingArrays random_rings(Rng& rng, std::size_t count, double side) {
  RingArrays r;
  for (std::size_t j = 0; j < count; ++j) {
    r.cx.push_back(rng.uniform(0, side));
    r.cy.push_back(rng.uniform(0, side));
    r.radius.push_back(j % 3 == 0 ? rng.uniform(0.0, 0.5) : rng.uniform(0.5, 2.0));
    r.std_dev.push_back(rng.uniform(0.05, 0.4));
    r.hard.push_back(j % 2);
  }
  return r;
}

}  // namespace taws::test
