#pragma once
// A 2-D occupancy grid in ROS conventions: cell (0, 0) is the lower-left
// corner, rows grow upwards (+y), and `origin` is the pose of that corner's
// outer corner in the world frame.
#include <cstdint>
#include <string>
#include <vector>

namespace taws {

// Largest grid held (two bytes a cell): the map reader and the generator refuse
// bigger maps, and every grid checks it before allocating.
inline constexpr std::uint64_t kMaxGridCells = 1ULL << 28;

enum class CellState : std::uint8_t { free = 0, occupied = 1, unknown = 2 };

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  OccupancyGrid(std::uint32_t width, std::uint32_t height, double resolution, Pose2 origin);

  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  double resolution() const { return resolution_; }
  const Pose2& origin() const { return origin_; }
  std::size_t cell_count() const { return states_.size(); }
  std::size_t index(std::uint32_t x, std::uint32_t y) const { return std::size_t(y) * width_ + x; }

  CellState state(std::uint32_t x, std::uint32_t y) const { return states_[index(x, y)]; }
  // ROS occupancy value: -1 unknown, 0 free ... 100 occupied.
  std::int8_t value(std::uint32_t x, std::uint32_t y) const { return values_[index(x, y)]; }
  void set(std::uint32_t x, std::uint32_t y, CellState state, std::int8_t value);
  void set(std::uint32_t x, std::uint32_t y, CellState state);  // value 0 / 100 / -1

  const std::vector<CellState>& states() const { return states_; }
  const std::vector<std::int8_t>& values() const { return values_; }

  // World frame <-> continuous cell coordinates (cell (i, j) spans [i, i+1) x [j, j+1)).
  // (Inline: the collision checks call these for every query.)
  void world_to_grid(double wx, double wy, double& gx, double& gy) const {
    const double dx = wx - origin_.x;
    const double dy = wy - origin_.y;
    gx = (cos_yaw_ * dx + sin_yaw_ * dy) / resolution_;
    gy = (-sin_yaw_ * dx + cos_yaw_ * dy) / resolution_;
  }
  void grid_to_world(double gx, double gy, double& wx, double& wy) const;
  // True and the cell when the world point lies inside the map.
  bool world_to_cell(double wx, double wy, std::uint32_t& cx, std::uint32_t& cy) const {
    double gx, gy;
    world_to_grid(wx, wy, gx, gy);
    if (!(gx >= 0.0 && gy >= 0.0 && gx < double(width_) && gy < double(height_))) return false;
    cx = static_cast<std::uint32_t>(gx);
    cy = static_cast<std::uint32_t>(gy);
    return true;
  }

  // World-frame axis-aligned bounds of the map (exact when yaw = 0).
  void world_bounds(double lo[2], double hi[2]) const;

  // Cells not free: occupied always, unknown unless `unknown_is_free`.
  std::vector<std::uint8_t> blocked_mask(bool unknown_is_free) const;
  // Cells that are occupied (unknown ignored), for line-of-sight tests.
  std::vector<std::uint8_t> occupied_mask() const;

 private:
  std::uint32_t width_ = 0;
  std::uint32_t height_ = 0;
  double resolution_ = 0.0;
  Pose2 origin_;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  std::vector<CellState> states_;
  std::vector<std::int8_t> values_;
};

}  // namespace taws
