#include "taws/map/Inflation.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace taws {

namespace {

// 1-D squared distance transform of a sampled function: the lower envelope of
// the parabolas rooted at finite samples. Computed in double: q^2 overflows
// float's exact integer range on large maps.
void dt_1d(const double* f, std::size_t n, double* d, std::size_t* v, double* z) {
  const double inf = std::numeric_limits<double>::infinity();
  std::ptrdiff_t k = -1;
  for (std::size_t qi = 0; qi < n; ++qi) {
    if (f[qi] == inf) continue;
    const double q = static_cast<double>(qi);
    double s = 0.0;
    while (k >= 0) {
      const double vk = static_cast<double>(v[k]);
      s = ((f[qi] + q * q) - (f[v[k]] + vk * vk)) / (2.0 * q - 2.0 * vk);
      if (s <= z[k])
        --k;
      else
        break;
    }
    if (k < 0) {
      k = 0;
      v[0] = qi;
      z[0] = -inf;
    } else {
      ++k;
      v[k] = qi;
      z[k] = s;
    }
    z[k + 1] = inf;
  }
  if (k < 0) {
    for (std::size_t q = 0; q < n; ++q) d[q] = inf;
    return;
  }
  k = 0;
  for (std::size_t qi = 0; qi < n; ++qi) {
    const double q = static_cast<double>(qi);
    while (z[k + 1] < q) ++k;
    const double diff = q - static_cast<double>(v[k]);
    d[qi] = diff * diff + f[v[k]];
  }
}

}  // namespace

std::vector<float> squared_distance_transform(const std::vector<std::uint8_t>& mask, std::uint32_t width,
                                              std::uint32_t height) {
  const std::size_t w = width, h = height;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> grid(w * h);
  for (std::size_t i = 0; i < w * h; ++i) grid[i] = mask[i] ? 0.0 : inf;
  // Columns, then rows; each line is independent.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, w, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<double> f(h), d(h), z(h + 1);
    std::vector<std::size_t> v(h);
    for (std::size_t x = r.begin(); x < r.end(); ++x) {
      for (std::size_t y = 0; y < h; ++y) f[y] = grid[y * w + x];
      dt_1d(f.data(), h, d.data(), v.data(), z.data());
      for (std::size_t y = 0; y < h; ++y) grid[y * w + x] = d[y];
    }
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, h, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<double> f(w), d(w), z(w + 1);
    std::vector<std::size_t> v(w);
    for (std::size_t y = r.begin(); y < r.end(); ++y) {
      double* row = grid.data() + y * w;
      for (std::size_t x = 0; x < w; ++x) f[x] = row[x];
      dt_1d(f.data(), w, d.data(), v.data(), z.data());
      for (std::size_t x = 0; x < w; ++x) row[x] = d[x];
    }
  });
  std::vector<float> out(w * h);
  for (std::size_t i = 0; i < w * h; ++i) out[i] = static_cast<float>(grid[i]);
  return out;
}

std::vector<std::uint8_t> inflate(const std::vector<std::uint8_t>& mask, std::uint32_t width, std::uint32_t height,
                                  double radius_cells, std::vector<float>& clearance_cells) {
  const std::vector<float> d2 = squared_distance_transform(mask, width, height);
  const double r = radius_cells > 0.0 ? radius_cells : 0.0;
  // A point lies within sqrt(2)/2 of its cell's centre and a blocked cell
  // extends sqrt(2)/2 around its own; an inflated cell b has D(b) <= r, so by
  // the triangle inequality the gap is at least D - r - sqrt(2).
  constexpr double kCellDiagonal = 1.4142135623730951;
  clearance_cells.resize(mask.size());
  std::vector<std::uint8_t> out(mask.size());
  const double r2 = r * r;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const double d = std::sqrt(double(d2[i]));
    out[i] = mask[i] || (r > 0.0 && double(d2[i]) <= r2 + 1e-9);
    clearance_cells[i] = out[i] ? 0.0f : static_cast<float>(std::max(0.0, d - r - kCellDiagonal));
  }
  return out;
}

std::vector<std::uint8_t> inflate(const std::vector<std::uint8_t>& mask, std::uint32_t width, std::uint32_t height,
                                  double radius_cells) {
  if (!(radius_cells > 0.0)) return mask;
  const std::vector<float> d2 = squared_distance_transform(mask, width, height);
  // Squared distances between cell centres are integers; compare in double.
  const double r2 = radius_cells * radius_cells;
  std::vector<std::uint8_t> out(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) out[i] = mask[i] || double(d2[i]) <= r2 + 1e-9;
  return out;
}

}  // namespace taws
