#pragma once
// ROS map_server maps: a YAML file naming a PGM image and its metadata.
#include <filesystem>
#include <string>

#include "taws/map/OccupancyGrid.h"

namespace taws {

enum class MapMode { trinary, scale, raw };

struct RosMap {
  OccupancyGrid grid;
  std::filesystem::path yaml_path;
  std::filesystem::path image_path;
  double resolution = 0.0;  // metres per cell
  Pose2 origin;             // of the lower-left cell's outer corner
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool negate = false;
  MapMode mode = MapMode::trinary;
};

// Reads a map exactly as map_server does: `image` relative to the YAML file,
// `resolution`, `origin [x, y, yaw]`, `negate`, `occupied_thresh`,
// `free_thresh`, `mode` (trinary | scale | raw). Image row 0 is the top of the
// map. Throws Error naming the file and field on bad input.
RosMap load_ros_map(const std::filesystem::path& yaml_path);

// The PGM reader on its own (P5 binary or P2 text, 8 or 16 bit); pixels are
// returned top row first, scaled to 0..255.
struct GrayImage {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<double> pixels;  // row-major, row 0 = top
};
GrayImage read_pgm(const std::filesystem::path& path);
// The same from bytes in memory (`name` appears in messages). The cell limit
// and the raster size are checked before anything is allocated.
GrayImage parse_pgm(const std::string& bytes, const std::string& name);

// load_ros_map in two in-memory steps: the YAML metadata (everything but the
// grid; `image_path` resolved against `yaml_path`), then the grid from an image.
RosMap parse_ros_map_yaml(const std::string& text, const std::filesystem::path& yaml_path);
void apply_map_image(RosMap& map, const GrayImage& image);

// Writes `<stem>.yaml` and `<stem>.pgm` the way map_saver does (free 254,
// occupied 0, unknown 205; trinary thresholds 0.65 / 0.196). Both files are
// written atomically.
void save_ros_map(const OccupancyGrid& grid, const std::filesystem::path& yaml_path);

const char* to_string(MapMode mode);

}  // namespace taws
