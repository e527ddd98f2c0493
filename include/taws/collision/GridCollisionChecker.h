#pragma once
// 2-D collision back end for an occupancy grid: point validity by a lookup in
// the inflated grid, motion validity by an Embree ray cast against the
// boundary of the inflated obstacles.
#include <memory>

#include "taws/collision/CollisionChecker.h"
#include "taws/collision/EmbreeScene.h"
#include "taws/kernels/Device.h"
#include "taws/map/BoxDecomposition.h"
#include "taws/map/OccupancyGrid.h"

namespace taws {

struct GridCollisionOptions {
  double robot_radius = 0.0;     // metres; inflates obstacles (exact distance transform)
  bool unknown_is_free = false;  // unknown cells are obstacles unless this is set
  // cuda: large check_motions batches run the exact grid traversal on the GPU
  // (the same answers; the CPU path is the fallback).
  kernels::DeviceKind device = kernels::DeviceKind::cpu;
};

class GridCollisionChecker final : public CollisionChecker {
 public:
  GridCollisionChecker(const OccupancyGrid& grid, GridCollisionOptions options = {});

  std::size_t dimension() const override { return 2; }
  const Bounds& bounds() const override { return bounds_; }
  void check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const override;
  void check_motions(std::span<const double> from, std::span<const double> to,
                     std::span<std::uint8_t> valid) const override;
  // Euclidean, without a virtual call per motion.
  void motion_costs(std::span<const double> from, std::span<const double> to, std::span<const std::uint8_t> valid,
                    std::span<float> cost) const override;
  std::string describe() const override;
  // Large batches when the segment checks run on the GPU.
  std::size_t preferred_motion_batch() const override;

  const OccupancyGrid& grid() const { return grid_; }
  const GridCollisionOptions& options() const { return options_; }
  // Blocked cells after inflation (what the robot's centre must avoid).
  const std::vector<std::uint8_t>& inflated_mask() const { return inflated_; }
  // The inflated obstacles as rectangles, and the number of wall primitives in the scene.
  const std::vector<CellBox>& boxes() const { return boxes_; }
  std::size_t wall_count() const { return wall_count_; }
  RTCScene scene() const { return scene_->scene(); }

  // The centre of the free cell nearest to (x, y); false when no cell is free.
  bool nearest_free_point(double x, double y, double& fx, double& fy) const;
  // A short text identifying the map content and options (for roadmap caches).
  std::string source_key() const;

  // A lower bound on the distance from (x, y) to the nearest blocked cell (0 when blocked or outside).
  double clearance(double x, double y) const;

  // Single queries, world frame, without the batch machinery.
  bool point_free(double x, double y) const;
  bool segment_free(double x0, double y0, double x1, double y1) const;

 private:
  void build_scene();

  OccupancyGrid grid_;
  GridCollisionOptions options_;
  Bounds bounds_;
  std::vector<std::uint8_t> inflated_;
  // Per cell, metres of guaranteed free space around any point of the cell.
  std::vector<float> clearance_;
  std::vector<CellBox> boxes_;
  std::size_t wall_count_ = 0;
  std::unique_ptr<EmbreeScene> scene_;
  std::unique_ptr<kernels::CudaGrid> device_grid_;  // the inflated mask on the GPU (device cuda only)
};

}  // namespace taws
