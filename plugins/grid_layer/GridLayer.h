#pragma once
// A grey image registered to the world (ROS costmap style layer): the
// host-read grid, copied, with a nearest-cell look-up in the layer's own frame
// (origin x, y, yaw and resolution), independent of the robot map.
#include <cstdint>
#include <string>
#include <vector>

#include <taws/plugin.h>

namespace taws_builtin {

class GridLayer {
 public:
  enum class Cell : std::uint8_t { value, unknown, outside };

  // Reads a map_server YAML + PGM pair through the host (read_grid). Throws
  // taws::sdk::HostFailure (the host wrote the message) or taws::sdk::Failure
  // with a message starting with `who` (e.g. "option 'map'").
  static GridLayer read(const taws_host_api* api, const taws_host* host, const std::string& path, taws_error* error,
                        const std::string& who);

  // The cell holding world point (x, y): its occupancy value in [0, 1] (0 =
  // white), or unknown, or outside the image. Thread-safe.
  Cell lookup(double x, double y, float& value) const {
    const double dx = x - origin_x_;
    const double dy = y - origin_y_;
    const double gx = (cos_yaw_ * dx + sin_yaw_ * dy) * inv_resolution_;
    const double gy = (-sin_yaw_ * dx + cos_yaw_ * dy) * inv_resolution_;
    // Negated comparisons send NaN outside too.
    if (!(gx >= 0.0 && gy >= 0.0 && gx < double(width_) && gy < double(height_))) return Cell::outside;
    const float v = values_[std::size_t(std::uint32_t(gy)) * width_ + std::uint32_t(gx)];
    if (!(v >= 0.0f)) return Cell::unknown;  // -1 (or anything negative / NaN) = unknown
    value = v > 1.0f ? 1.0f : v;
    return Cell::value;
  }

  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }

 private:
  std::uint32_t width_ = 0;
  std::uint32_t height_ = 0;
  double origin_x_ = 0.0, origin_y_ = 0.0;
  double cos_yaw_ = 1.0, sin_yaw_ = 0.0;
  double inv_resolution_ = 1.0;
  std::vector<float> values_;  // row y = 0 at the bottom, as the host gives them
};

}  // namespace taws_builtin
