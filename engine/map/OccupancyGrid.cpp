#include "taws/map/OccupancyGrid.h"

#include <algorithm>
#include <cmath>

#include "taws/core/Error.h"

namespace taws {

namespace {
std::size_t checked_cells(std::uint32_t width, std::uint32_t height) {
  const std::uint64_t cells = std::uint64_t(width) * height;
  if (cells > kMaxGridCells) {
    throw Error("occupancy grid: " + std::to_string(width) + "x" + std::to_string(height) + " exceeds the limit of " +
                std::to_string(kMaxGridCells) + " cells");
  }
  return static_cast<std::size_t>(cells);
}
}  // namespace

OccupancyGrid::OccupancyGrid(std::uint32_t width, std::uint32_t height, double resolution, Pose2 origin)
    : width_(width),
      height_(height),
      resolution_(resolution),
      origin_(origin),
      cos_yaw_(std::cos(origin.yaw)),
      sin_yaw_(std::sin(origin.yaw)),
      states_(checked_cells(width, height), CellState::unknown),
      values_(states_.size(), std::int8_t(-1)) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw Error("occupancy grid: resolution must be a positive number");
  }
}

void OccupancyGrid::set(std::uint32_t x, std::uint32_t y, CellState state, std::int8_t value) {
  states_[index(x, y)] = state;
  values_[index(x, y)] = value;
}

void OccupancyGrid::set(std::uint32_t x, std::uint32_t y, CellState state) {
  const std::int8_t v = state == CellState::free ? 0 : state == CellState::occupied ? 100 : -1;
  set(x, y, state, v);
}

void OccupancyGrid::grid_to_world(double gx, double gy, double& wx, double& wy) const {
  const double mx = gx * resolution_;
  const double my = gy * resolution_;
  wx = origin_.x + cos_yaw_ * mx - sin_yaw_ * my;
  wy = origin_.y + sin_yaw_ * mx + cos_yaw_ * my;
}

void OccupancyGrid::world_bounds(double lo[2], double hi[2]) const {
  lo[0] = lo[1] = 1e300;
  hi[0] = hi[1] = -1e300;
  const double corners[4][2] = {{0, 0}, {double(width_), 0}, {0, double(height_)}, {double(width_), double(height_)}};
  for (const auto& c : corners) {
    double wx, wy;
    grid_to_world(c[0], c[1], wx, wy);
    lo[0] = std::min(lo[0], wx);
    lo[1] = std::min(lo[1], wy);
    hi[0] = std::max(hi[0], wx);
    hi[1] = std::max(hi[1], wy);
  }
}

std::vector<std::uint8_t> OccupancyGrid::blocked_mask(bool unknown_is_free) const {
  std::vector<std::uint8_t> mask(states_.size());
  for (std::size_t i = 0; i < states_.size(); ++i) {
    const CellState s = states_[i];
    mask[i] = s == CellState::occupied || (s == CellState::unknown && !unknown_is_free);
  }
  return mask;
}

std::vector<std::uint8_t> OccupancyGrid::occupied_mask() const {
  std::vector<std::uint8_t> mask(states_.size());
  for (std::size_t i = 0; i < states_.size(); ++i) mask[i] = states_[i] == CellState::occupied;
  return mask;
}

}  // namespace taws
