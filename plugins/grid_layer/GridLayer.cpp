#include "GridLayer.h"

#include <taws/plugin.hpp>

#include <cmath>

namespace taws_builtin {

namespace sdk = taws::sdk;

GridLayer GridLayer::read(const taws_host_api* api, const taws_host* host, const std::string& path, taws_error* error,
                          const std::string& who) {
  auto grid = sdk::sized<taws_grid>();
  const taws_status s = api->read_grid(host, path.c_str(), &grid, error);
  sdk::check_host(s);  // the host has written the message
  if (!TAWS_HAS_FIELD(&grid, taws_grid, values)) sdk::fail(who + ": the host returned a truncated grid for " + path);
  if (grid.width == 0 || grid.height == 0 || !grid.values) sdk::fail(who + ": " + path + " is an empty image");
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution)) {
    sdk::fail(who + ": " + path + " has a resolution that is not a positive number");
  }
  if (!std::isfinite(grid.origin_x) || !std::isfinite(grid.origin_y) || !std::isfinite(grid.origin_yaw)) {
    sdk::fail(who + ": " + path + " has a non-finite origin");
  }
  GridLayer layer;
  layer.width_ = grid.width;
  layer.height_ = grid.height;
  layer.origin_x_ = grid.origin_x;
  layer.origin_y_ = grid.origin_y;
  layer.cos_yaw_ = std::cos(grid.origin_yaw);
  layer.sin_yaw_ = std::sin(grid.origin_yaw);
  layer.inv_resolution_ = 1.0 / grid.resolution;
  // A copy: the layer then does not depend on how long the host keeps its grid.
  layer.values_.assign(grid.values, grid.values + std::size_t(grid.width) * grid.height);
  return layer;
}

}  // namespace taws_builtin
