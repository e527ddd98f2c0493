#pragma once
// The exact grid traversal (Amanatides–Woo) as an inline function that
// compiles for the host and for CUDA devices alike, so that the CPU twin and
// the GPU kernel run the very same arithmetic.
// Bit-identical results need IEEE double arithmetic without fused
// multiply-adds on both sides: the CUDA library is built with --fmad=false,
// and the host compiler does not contract in ISO C++ mode.
//
// The CPU collision checker's traversal (engine/collision/GridTraversal.cpp)
// is this same function, so GPU and CPU answers agree by construction; tests
// also compare them with Embree's answers on random maps.
#include <cstdint>
#include <limits>

#if defined(__CUDACC__)
#define TAWS_HD __host__ __device__ __forceinline__
#else
#define TAWS_HD inline
#endif

namespace taws::kernels {

// A blocked-cell mask: width * height bytes, row-major, row 0 at y = 0, nonzero = blocked.
struct GridMask {
  const std::uint8_t* blocked = nullptr;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

namespace walk {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

TAWS_HD double absolute(double v) {
  return v < 0.0 ? -v : v;
}
TAWS_HD std::int64_t absolute(std::int64_t v) {
  return v < 0 ? -v : v;
}

// Visits the cells of the segment from (x0, y0) to (x1, y1) (continuous grid
// coordinates, cell (i, j) spans [i, i+1) x [j, j+1)) in order, from the one
// holding (x0, y0) to the one holding (x1, y1); `visit(cx, cy)` returns false
// to stop. Returns false when stopped or when the walk leaves the grid.
template <class Visit>
TAWS_HD bool cells(std::uint32_t width, std::uint32_t height, double x0, double y0, double x1, double y1,
                   const Visit& visit) {
  const double W = width, H = height;
  if (!(x0 >= 0.0 && y0 >= 0.0 && x0 < W && y0 < H)) return false;
  if (!(x1 >= 0.0 && y1 >= 0.0 && x1 < W && y1 < H)) return false;
  std::int64_t cx = static_cast<std::int64_t>(x0), cy = static_cast<std::int64_t>(y0);
  const std::int64_t ex = static_cast<std::int64_t>(x1), ey = static_cast<std::int64_t>(y1);
  const double dx = x1 - x0, dy = y1 - y0;
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  const int sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  const double tdx = sx ? absolute(1.0 / dx) : kInfinity;
  const double tdy = sy ? absolute(1.0 / dy) : kInfinity;
  double tmx = sx > 0 ? (double(cx + 1) - x0) / dx : sx < 0 ? (double(cx) - x0) / dx : kInfinity;
  double tmy = sy > 0 ? (double(cy + 1) - y0) / dy : sy < 0 ? (double(cy) - y0) / dy : kInfinity;
  // Bounded by the Manhattan cell distance, which guards against rounding loops.
  const std::int64_t max_steps = absolute(ex - cx) + absolute(ey - cy);
  for (std::int64_t step = 0;; ++step) {
    if (!visit(cx, cy)) return false;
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

// The visitor of segment_clear: a cell passes when it is free (or is the exempt end cell).
template <class Blocked>
struct ClearCells {
  const Blocked& blocked;
  std::uint32_t width;
  bool exempt_end_cell;
  std::int64_t ex, ey;
  TAWS_HD bool operator()(std::int64_t cx, std::int64_t cy) const {
    if (exempt_end_cell && cx == ex && cy == ey) return true;
    return !blocked(std::uint64_t(cy) * width + std::uint64_t(cx));
  }
};

// True when no cell on the segment is blocked; with `exempt_end_cell` the cell
// holding (x1, y1) does not count. Leaving the grid counts as blocked.
// `blocked(index)` reads the mask (global memory, a read-only cache, shared
// memory: the caller decides).
template <class Blocked>
TAWS_HD bool segment_clear(std::uint32_t width, std::uint32_t height, double x0, double y0, double x1, double y1,
                           bool exempt_end_cell, const Blocked& blocked) {
  const ClearCells<Blocked> visit{blocked, width, exempt_end_cell, static_cast<std::int64_t>(x1),
                                  static_cast<std::int64_t>(y1)};
  return cells(width, height, x0, y0, x1, y1, visit);
}

}  // namespace walk

// World frame to continuous grid coordinates, as OccupancyGrid::world_to_grid.
struct GridFrame {
  double origin_x = 0.0, origin_y = 0.0;
  double cos_yaw = 1.0, sin_yaw = 0.0;
  double resolution = 1.0;  // metres per cell

  TAWS_HD void to_grid(double wx, double wy, double& gx, double& gy) const {
    const double dx = wx - origin_x;
    const double dy = wy - origin_y;
    gx = (cos_yaw * dx + sin_yaw * dy) / resolution;
    gy = (-sin_yaw * dx + cos_yaw * dy) / resolution;
  }
};

}  // namespace taws::kernels
