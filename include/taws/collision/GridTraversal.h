#pragma once
// Exact traversal of the cells a segment passes through (Amanatides–Woo),
// in continuous grid coordinates (cell (i, j) spans [i, i+1) x [j, j+1)).
#include <cstdint>
#include <vector>

namespace taws {

struct GridView {
  const std::uint8_t* blocked;  // width * height, row-major, row 0 at y = 0
  std::uint32_t width;
  std::uint32_t height;
};

// True when no cell on the segment is blocked. With `exempt_end_cell`, the cell
// holding (x1, y1) does not count. Cells outside the grid count as blocked.
bool segment_clear(const GridView& grid, double x0, double y0, double x1, double y1, bool exempt_end_cell = false);

// The cells visited, in order (for tests and drawing).
void segment_cells(std::uint32_t width, std::uint32_t height, double x0, double y0, double x1, double y1,
                   std::vector<std::uint32_t>& cells_out);

}  // namespace taws
