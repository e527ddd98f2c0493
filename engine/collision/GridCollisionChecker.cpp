#include "taws/collision/GridCollisionChecker.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "taws/core/Checksum.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"
#include "taws/map/Inflation.h"

namespace taws {

namespace {
// Batches smaller than this run on the calling thread.
constexpr std::size_t kParallelGrain = 1024;
// Batches at least this large go to the GPU when there is one: below, the
// transfer and launch latency outweigh the work.
constexpr std::size_t kDeviceMinBatch = 4096;
// What a GPU call handles best: enough segments to fill the device, 32 MiB of coordinates.
constexpr std::size_t kDevicePreferredBatch = std::size_t(1) << 20;
}  // namespace

std::size_t GridCollisionChecker::preferred_motion_batch() const {
  return device_grid_ ? kDevicePreferredBatch : 0;
}

GridCollisionChecker::GridCollisionChecker(const OccupancyGrid& grid, GridCollisionOptions options)
    : grid_(grid), options_(options) {
  if (!(options.robot_radius >= 0.0) || !std::isfinite(options.robot_radius)) {
    throw Error("robot_radius: expected a non-negative number of metres");
  }
  bounds_.lower.resize(2);
  bounds_.upper.resize(2);
  grid_.world_bounds(bounds_.lower.data(), bounds_.upper.data());
  inflated_ = inflate(grid_.blocked_mask(options.unknown_is_free), grid_.width(), grid_.height(),
                      options.robot_radius / grid_.resolution(), clearance_);
  for (float& c : clearance_) c *= static_cast<float>(grid_.resolution());
  boxes_ = merge_cells_into_boxes(inflated_, grid_.width(), grid_.height());
  build_scene();
  if (options_.device == kernels::DeviceKind::cuda) {
    std::string error;
    device_grid_ =
        std::make_unique<kernels::CudaGrid>(kernels::GridMask{inflated_.data(), grid_.width(), grid_.height()}, &error);
    if (!device_grid_->valid()) {
      log_warning("segment checks stay on the CPU: " + error);
      device_grid_.reset();
    }
  }
}

void GridCollisionChecker::build_scene() {
  // A valid motion starts and ends in free cells inside the map, so it can only
  // meet an obstacle by crossing a cell edge between a blocked and a free cell.
  // The scene holds exactly those edges, merged into maximal straight runs, as
  // vertical quads through the z = 0 plane.
  const std::uint32_t W = grid_.width(), H = grid_.height();
  const auto blocked = [&](std::uint32_t x, std::uint32_t y) { return inflated_[std::size_t(y) * W + x] != 0; };
  std::vector<float> vertices;
  std::vector<unsigned> quads;
  const auto add_wall = [&](float ax, float ay, float bx, float by) {
    const auto base = static_cast<unsigned>(vertices.size() / 3);
    const float v[12] = {ax, ay, -1.0f, bx, by, -1.0f, bx, by, 1.0f, ax, ay, 1.0f};
    vertices.insert(vertices.end(), v, v + 12);
    for (unsigned k = 0; k < 4; ++k) quads.push_back(base + k);
  };
  for (std::uint32_t y = 1; y < H; ++y) {  // horizontal edges on the line y
    std::uint32_t x = 0;
    while (x < W) {
      if (blocked(x, y - 1) == blocked(x, y)) {
        ++x;
        continue;
      }
      const std::uint32_t x0 = x;
      while (x < W && blocked(x, y - 1) != blocked(x, y)) ++x;
      add_wall(float(x0), float(y), float(x), float(y));
    }
  }
  for (std::uint32_t x = 1; x < W; ++x) {  // vertical edges on the line x
    std::uint32_t y = 0;
    while (y < H) {
      if (blocked(x - 1, y) == blocked(x, y)) {
        ++y;
        continue;
      }
      const std::uint32_t y0 = y;
      while (y < H && blocked(x - 1, y) != blocked(x, y)) ++y;
      add_wall(float(x), float(y0), float(x), float(y));
    }
  }
  wall_count_ = quads.size() / 4;
  scene_ = std::make_unique<EmbreeScene>();
  if (wall_count_ > 0) {
    RTCGeometry geom = rtcNewGeometry(scene_->device(), RTC_GEOMETRY_TYPE_QUAD);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), vertices.size() / 3));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), wall_count_));
    if (!vb || !ib) throw Error("embree: cannot allocate the wall buffers");
    std::copy(vertices.begin(), vertices.end(), vb);
    std::copy(quads.begin(), quads.end(), ib);
    scene_->attach(geom);
  }
  scene_->commit();
}

bool GridCollisionChecker::point_free(double x, double y) const {
  std::uint32_t cx, cy;
  if (!grid_.world_to_cell(x, y, cx, cy)) return false;
  return inflated_[grid_.index(cx, cy)] == 0;
}

double GridCollisionChecker::clearance(double x, double y) const {
  std::uint32_t cx, cy;
  if (!grid_.world_to_cell(x, y, cx, cy)) return 0.0;
  return clearance_[grid_.index(cx, cy)];
}

bool GridCollisionChecker::segment_free(double x0, double y0, double x1, double y1) const {
  double gx0, gy0, gx1, gy1;
  grid_.world_to_grid(x0, y0, gx0, gy0);
  grid_.world_to_grid(x1, y1, gx1, gy1);
  const double W = grid_.width(), H = grid_.height();
  if (!(gx0 >= 0.0 && gy0 >= 0.0 && gx0 < W && gy0 < H && gx1 >= 0.0 && gy1 >= 0.0 && gx1 < W && gy1 < H)) {
    return false;
  }
  const std::size_t a = grid_.index(std::uint32_t(gx0), std::uint32_t(gy0));
  const std::size_t b = grid_.index(std::uint32_t(gx1), std::uint32_t(gy1));
  if (inflated_[a] || inflated_[b]) return false;
  // Two free balls around the endpoints whose radii add up to more than the
  // length cover the whole segment: no ray needed. Most roadmap edges in open
  // space are decided here.
  const double dx = x1 - x0, dy = y1 - y0;
  const double reach = double(clearance_[a]) + double(clearance_[b]);
  if (reach * reach > dx * dx + dy * dy) return true;
  const float rx = float(gx1 - gx0), ry = float(gy1 - gy0);
  if (rx == 0.0f && ry == 0.0f) return true;
  return embree_segment_clear(scene_->scene(), float(gx0), float(gy0), 0.0f, rx, ry, 0.0f);
}

void GridCollisionChecker::check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const {
  const std::size_t n = valid.size();
  if (configs.size() != 2 * n) throw Error("check_points: expected 2 coordinates per configuration");
  for (std::size_t i = 0; i < n; ++i) valid[i] = point_free(configs[2 * i], configs[2 * i + 1]);
}

void GridCollisionChecker::check_motions(std::span<const double> from, std::span<const double> to,
                                         std::span<std::uint8_t> valid) const {
  const std::size_t n = valid.size();
  if (from.size() != 2 * n || to.size() != 2 * n)
    throw Error("check_motions: expected 2 coordinates per configuration");
  if (device_grid_ && n >= kDeviceMinBatch) {
    // The GPU walks the exact traversal, whose answers equal segment_free's. Its
    // endpoint test is made here too: a walk cut short by rounding skips the end cell.
    constexpr double kOutside = -1.0;
    std::vector<double> segments(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
      double* s = segments.data() + 4 * i;
      grid_.world_to_grid(from[2 * i], from[2 * i + 1], s[0], s[1]);
      grid_.world_to_grid(to[2 * i], to[2 * i + 1], s[2], s[3]);
      if (!point_free(to[2 * i], to[2 * i + 1])) s[0] = kOutside;
    }
    std::string error;
    if (kernels::segments_clear_cuda(*device_grid_, segments.data(), n, valid.data(), false, &error)) return;
    log_warning("segment checks on the GPU failed (" + error + "); checking on the CPU");
  }
  const auto run = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      valid[i] = segment_free(from[2 * i], from[2 * i + 1], to[2 * i], to[2 * i + 1]);
    }
  };
  if (n < kParallelGrain) {
    run(0, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kParallelGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { run(r.begin(), r.end()); });
}

void GridCollisionChecker::motion_costs(std::span<const double> from, std::span<const double> to,
                                        std::span<const std::uint8_t> valid, std::span<float> cost) const {
  for (std::size_t i = 0; i < valid.size(); ++i) {
    if (valid[i]) cost[i] = static_cast<float>(euclidean_distance(from.data() + 2 * i, to.data() + 2 * i, 2));
  }
}

bool GridCollisionChecker::nearest_free_point(double x, double y, double& fx, double& fy) const {
  double gx, gy;
  grid_.world_to_grid(x, y, gx, gy);
  double best = 1e300;
  bool found = false;
  for (std::uint32_t cy = 0; cy < grid_.height(); ++cy) {
    for (std::uint32_t cx = 0; cx < grid_.width(); ++cx) {
      if (inflated_[grid_.index(cx, cy)]) continue;
      const double dx = cx + 0.5 - gx, dy = cy + 0.5 - gy;
      const double d2 = dx * dx + dy * dy;
      if (d2 < best) {
        best = d2;
        grid_.grid_to_world(cx + 0.5, cy + 0.5, fx, fy);
        found = true;
      }
    }
  }
  return found;
}

std::string GridCollisionChecker::source_key() const {
  const std::uint32_t crc = crc32(grid_.states().data(), grid_.states().size());
  return "grid " + std::to_string(grid_.width()) + "x" + std::to_string(grid_.height()) + " res " +
         format_double(grid_.resolution()) + " origin " + format_double(grid_.origin().x) + "," +
         format_double(grid_.origin().y) + "," + format_double(grid_.origin().yaw) + " cells-crc " +
         std::to_string(crc) + " robot-radius " + format_double(options_.robot_radius) + " unknown-free " +
         (options_.unknown_is_free ? "1" : "0");
}

std::string GridCollisionChecker::describe() const {
  return "occupancy grid " + std::to_string(grid_.width()) + "x" + std::to_string(grid_.height()) + " at " +
         format_double(grid_.resolution()) + " m, robot radius " + format_double(options_.robot_radius) + " m, " +
         std::to_string(wall_count_) + " wall primitives";
}

}  // namespace taws
