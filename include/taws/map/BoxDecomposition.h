#pragma once
// Merges blocked cells into axis-aligned rectangles so that a map becomes a
// few primitives (for the ray-cast scene and for drawing).
#include <cstdint>
#include <vector>

namespace taws {

struct CellBox {
  std::uint32_t x0, y0;  // first cell (inclusive)
  std::uint32_t x1, y1;  // one past the last cell
};

// Greedy cover: each box grows right along a row, then upwards while the whole
// run is blocked. Every blocked cell lies in exactly one box.
std::vector<CellBox> merge_cells_into_boxes(const std::vector<std::uint8_t>& mask, std::uint32_t width,
                                            std::uint32_t height);

}  // namespace taws
