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
std::vector<std::uint8_t> inflate(const std::vector<std::uint8_t>& mask, std::uint32_t width, std::uint32_t height,
                                  double radius_cells);

// The same, also returning for every cell a lower bound on the distance (in
// cells) from any point of that cell to any cell blocked after inflation:
// max(0, D - radius - sqrt(2)) with D the centre distance to a blocked cell.
std::vector<std::uint8_t> inflate(const std::vector<std::uint8_t>& mask, std::uint32_t width, std::uint32_t height,
                                  double radius_cells, std::vector<float>& clearance_cells);

}  // namespace taws
