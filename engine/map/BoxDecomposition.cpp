#include "taws/map/BoxDecomposition.h"

namespace taws {

std::vector<CellBox> merge_cells_into_boxes(const std::vector<std::uint8_t>& mask, std::uint32_t width,
                                            std::uint32_t height) {
  std::vector<CellBox> boxes;
  std::vector<std::uint8_t> used(mask.size(), 0);
  const auto at = [width](std::uint32_t x, std::uint32_t y) { return std::size_t(y) * width + x; };
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      if (!mask[at(x, y)] || used[at(x, y)]) continue;
      std::uint32_t x1 = x + 1;
      while (x1 < width && mask[at(x1, y)] && !used[at(x1, y)]) ++x1;
      std::uint32_t y1 = y + 1;
      for (; y1 < height; ++y1) {
        bool full = true;
        for (std::uint32_t xi = x; xi < x1 && full; ++xi) full = mask[at(xi, y1)] && !used[at(xi, y1)];
        if (!full) break;
      }
      for (std::uint32_t yi = y; yi < y1; ++yi)
        for (std::uint32_t xi = x; xi < x1; ++xi) used[at(xi, yi)] = 1;
      boxes.push_back({x, y, x1, y1});
    }
  }
  return boxes;
}

}  // namespace taws
