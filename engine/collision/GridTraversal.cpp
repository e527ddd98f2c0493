#include "collision/GridTraversal.h"

#include <cmath>
#include <limits>

namespace taws {

namespace {

// Visits cells from the one holding (x0, y0) to the one holding (x1, y1);
// `visit` returns false to stop. Returns false when stopped or when the walk
// leaves the grid.
template <class Visit>
bool walk(std::uint32_t width, std::uint32_t height, double x0, double y0, double x1, double y1, Visit&& visit) {
  const double W = width, H = height;
  if (!(x0 >= 0.0 && y0 >= 0.0 && x0 < W && y0 < H)) return false;
  if (!(x1 >= 0.0 && y1 >= 0.0 && x1 < W && y1 < H)) return false;
  auto cx = static_cast<std::int64_t>(x0), cy = static_cast<std::int64_t>(y0);
  const auto ex = static_cast<std::int64_t>(x1), ey = static_cast<std::int64_t>(y1);
  const double dx = x1 - x0, dy = y1 - y0;
  const double inf = std::numeric_limits<double>::infinity();
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  const int sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  const double tdx = sx ? std::abs(1.0 / dx) : inf;
  const double tdy = sy ? std::abs(1.0 / dy) : inf;
  double tmx = sx > 0 ? (double(cx + 1) - x0) / dx : sx < 0 ? (double(cx) - x0) / dx : inf;
  double tmy = sy > 0 ? (double(cy + 1) - y0) / dy : sy < 0 ? (double(cy) - y0) / dy : inf;
  // Bounded by the Manhattan cell distance, which guards against rounding loops.
  const std::int64_t max_steps = std::abs(ex - cx) + std::abs(ey - cy);
  for (std::int64_t step = 0;; ++step) {
    if (!visit(static_cast<std::uint32_t>(cx), static_cast<std::uint32_t>(cy))) return false;
    if ((cx == ex && cy == ey) || step >= max_steps) break;
    if (tmx < tmy) {
      cx += sx;
      tmx += tdx;
    } else {
      cy += sy;
      tmy += tdy;
    }
    if (cx < 0 || cy < 0 || cx >= std::int64_t(width) || cy >= std::int64_t(height)) return false;
  }
  return true;
}

}  // namespace

bool segment_clear(const GridView& g, double x0, double y0, double x1, double y1, bool exempt_end_cell) {
  const auto ex = x1 >= 0 ? static_cast<std::int64_t>(x1) : -1;
  const auto ey = y1 >= 0 ? static_cast<std::int64_t>(y1) : -1;
  return walk(g.width, g.height, x0, y0, x1, y1, [&](std::uint32_t x, std::uint32_t y) {
    if (exempt_end_cell && std::int64_t(x) == ex && std::int64_t(y) == ey) return true;
    return g.blocked[std::size_t(y) * g.width + x] == 0;
  });
}

void segment_cells(std::uint32_t width, std::uint32_t height, double x0, double y0, double x1, double y1,
                   std::vector<std::uint32_t>& cells_out) {
  cells_out.clear();
  walk(width, height, x0, y0, x1, y1, [&](std::uint32_t x, std::uint32_t y) {
    cells_out.push_back(y * width + x);
    return true;
  });
}

}  // namespace taws
