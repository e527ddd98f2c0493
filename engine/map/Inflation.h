#pragma once
// Exact Euclidean distance transform and obstacle inflation by a robot radius.
#include <cstdint>
#include <vector>

namespace taws {

// Squared distance, in cells, from every cell centre to the nearest cell centre
// with mask != 0 (Felzenszwalb–Huttenlocher, exact). Cells with no obstacle
// anywhere get +infinity.
std::vector<float> squared_distance_transform(const std::vector<std::uint8_t>& mask, std::uint32_t width,
                                              std::uint32_t height);

// A cell is blocked after inflation when its centre lies within `radius_cells`
// (inclusive) of the centre of a blocked cell.
std::vector<std::uint8_t> inflate(const std::vector<std::uint8_t>& mask, std::uint32_t width,
                                  std::uint32_t height, double radius_cells);

}  // namespace taws
