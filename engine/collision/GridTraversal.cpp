#include "taws/collision/GridTraversal.h"

#include "taws/kernels/GridWalk.h"

namespace taws {

bool segment_clear(const GridView& g, double x0, double y0, double x1, double y1, bool exempt_end_cell) {
  const auto blocked = [&](std::uint64_t index) { return g.blocked[index] != 0; };
  return kernels::walk::segment_clear(g.width, g.height, x0, y0, x1, y1, exempt_end_cell, blocked);
}

void segment_cells(std::uint32_t width, std::uint32_t height, double x0, double y0, double x1, double y1,
                   std::vector<std::uint32_t>& cells_out) {
  cells_out.clear();
  kernels::walk::cells(width, height, x0, y0, x1, y1, [&](std::int64_t x, std::int64_t y) {
    cells_out.push_back(std::uint32_t(y) * width + std::uint32_t(x));
    return true;
  });
}

}  // namespace taws
