#include "taws/map/MapIO.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Yaml.h"

namespace taws {

namespace {

// The 16k x 16k limit keeps one map under 256 M cells (two bytes each).
constexpr std::uint64_t kMaxMapCells = kMaxGridCells;

struct PgmCursor {
  const std::string& data;
  std::size_t pos = 0;
  const std::string& file;

  void skip_space_and_comments() {
    while (pos < data.size()) {
      const char c = data[pos];
      if (c == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos;
      } else {
        break;
      }
    }
  }
  std::uint64_t number(const char* field) {
    skip_space_and_comments();
    if (pos >= data.size() || !std::isdigit(static_cast<unsigned char>(data[pos]))) {
      fail(file, field, "truncated or malformed PGM header, expected a number");
    }
    std::uint64_t v = 0;
    while (pos < data.size() && std::isdigit(static_cast<unsigned char>(data[pos]))) {
      v = v * 10 + static_cast<unsigned>(data[pos] - '0');
      if (v > 0xffffffffULL) fail(file, field, "number too large in PGM header");
      ++pos;
    }
    return v;
  }
};

double yaml_number(const YAML::Node& node, const std::string& file, const std::string& field) {
  if (!node || !node.IsScalar()) fail(file, field, "missing or not a number");
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) fail(file, field, "expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(file, field, "expected a number, got '" + node.Scalar() + "'");
  }
}

}  // namespace

const char* to_string(MapMode mode) {
  switch (mode) {
    case MapMode::trinary:
      return "trinary";
    case MapMode::scale:
      return "scale";
    case MapMode::raw:
      return "raw";
  }
  return "?";
}

GrayImage read_pgm(const std::filesystem::path& path) {
  return parse_pgm(read_file(path, input_limit::map_image), path.string());
}

GrayImage parse_pgm(const std::string& data, const std::string& file) {
  if (data.size() < 2 || data[0] != 'P' || (data[1] != '5' && data[1] != '2')) {
    fail(file, "", "not a PGM image (expected magic P5 or P2)");
  }
  const bool binary = data[1] == '5';
  PgmCursor cur{data, 2, file};
  const std::uint64_t width = cur.number("width");
  const std::uint64_t height = cur.number("height");
  const std::uint64_t maxval = cur.number("maxval");
  if (width == 0 || height == 0) fail(file, "size", "image has zero width or height");
  if (width * height > kMaxMapCells) {
    fail(file, "size",
         std::to_string(width) + "x" + std::to_string(height) + " exceeds the limit of " +
             std::to_string(kMaxMapCells) + " cells");
  }
  if (maxval == 0 || maxval > 65535) fail(file, "maxval", "expected 1..65535");
  // The raster must be there before its pixels are allocated: a short file
  // must not claim gigabytes. Text pixels take at least two bytes each (a
  // digit and a separator; the last one may end the file).
  const std::size_t count = static_cast<std::size_t>(width * height);
  const std::size_t bytes_per = maxval > 255 ? 2 : 1;
  if (binary) {
    // Exactly one whitespace byte separates the header from the raster.
    if (cur.pos >= data.size() || !std::isspace(static_cast<unsigned char>(data[cur.pos]))) {
      fail(file, "", "truncated PGM: no pixel data");
    }
    ++cur.pos;
    const std::size_t need = count * bytes_per;
    if (data.size() - cur.pos < need) {
      fail(file, "",
           "truncated PGM: expected " + std::to_string(need) + " bytes of pixels, found " +
               std::to_string(data.size() - cur.pos));
    }
  } else if (count > (data.size() - cur.pos + 1) / 2) {
    fail(file, "",
         "truncated PGM: " + std::to_string(width) + "x" + std::to_string(height) + " pixels cannot fit in the " +
             std::to_string(data.size() - cur.pos) + " bytes left");
  }
  GrayImage img;
  img.width = static_cast<std::uint32_t>(width);
  img.height = static_cast<std::uint32_t>(height);
  img.pixels.resize(count);
  const double scale = 255.0 / static_cast<double>(maxval);
  if (binary) {
    const auto* p = reinterpret_cast<const unsigned char*>(data.data() + cur.pos);
    for (std::size_t i = 0; i < count; ++i) {
      unsigned v = bytes_per == 2 ? (unsigned(p[2 * i]) << 8) | p[2 * i + 1] : p[i];
      if (v > maxval) fail(file, "", "pixel value above maxval");
      img.pixels[i] = maxval == 255 ? double(v) : std::round(double(v) * scale);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint64_t v = cur.number("pixel");
      if (v > maxval) fail(file, "pixel", "value above maxval");
      img.pixels[i] = maxval == 255 ? double(v) : std::round(double(v) * scale);
    }
  }
  return img;
}

RosMap load_ros_map(const std::filesystem::path& yaml_path) {
  RosMap map = parse_ros_map_yaml(read_file(yaml_path, input_limit::yaml), yaml_path);
  apply_map_image(map, read_pgm(map.image_path));
  return map;
}

RosMap parse_ros_map_yaml(const std::string& text, const std::filesystem::path& yaml_path) {
  const std::string file = yaml_path.string();
  YAML::Node root;
  try {
    root = load_yaml_text(text);
  } catch (const YAML::Exception& e) {
    fail(file, "", std::string("invalid YAML: ") + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root.IsMap()) fail(file, "", "expected a YAML mapping with image, resolution, origin, ...");

  RosMap map;
  map.yaml_path = yaml_path;
  const YAML::Node image = yaml_child(root, "image");
  if (!image || !image.IsScalar() || image.Scalar().empty()) fail(file, "image", "missing, expected a file name");
  std::filesystem::path image_path = image.Scalar();
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  map.image_path = image_path;

  const double resolution = yaml_number(yaml_child(root, "resolution"), file, "resolution");
  if (!(resolution > 0.0)) fail(file, "resolution", "expected a positive number of metres per cell");

  const YAML::Node origin = yaml_child(root, "origin");
  if (!origin || !origin.IsSequence() || origin.size() != 3) fail(file, "origin", "expected [x, y, yaw]");
  Pose2 pose{yaml_number(origin[0], file, "origin[0]"), yaml_number(origin[1], file, "origin[1]"),
             yaml_number(origin[2], file, "origin[2]")};

  map.occupied_thresh = yaml_number(yaml_child(root, "occupied_thresh"), file, "occupied_thresh");
  map.free_thresh = yaml_number(yaml_child(root, "free_thresh"), file, "free_thresh");
  if (map.occupied_thresh < 0.0 || map.occupied_thresh > 1.0) fail(file, "occupied_thresh", "expected 0..1");
  if (map.free_thresh < 0.0 || map.free_thresh > 1.0) fail(file, "free_thresh", "expected 0..1");
  if (map.free_thresh > map.occupied_thresh) fail(file, "free_thresh", "must not exceed occupied_thresh");

  if (const YAML::Node negate = yaml_child(root, "negate")) {
    const std::string s = negate.IsScalar() ? negate.Scalar() : "";
    if (s == "0" || s == "false" || s == "False")
      map.negate = false;
    else if (s == "1" || s == "true" || s == "True")
      map.negate = true;
    else
      fail(file, "negate", "expected 0 or 1, got '" + s + "'");
  }
  if (const YAML::Node mode = yaml_child(root, "mode")) {
    const std::string s = mode.IsScalar() ? mode.Scalar() : "";
    if (s == "trinary")
      map.mode = MapMode::trinary;
    else if (s == "scale")
      map.mode = MapMode::scale;
    else if (s == "raw")
      map.mode = MapMode::raw;
    else
      fail(file, "mode", "expected trinary, scale or raw, got '" + s + "'");
  }

  map.resolution = resolution;
  map.origin = pose;
  return map;
}

void apply_map_image(RosMap& map, const GrayImage& img) {
  map.grid = OccupancyGrid(img.width, img.height, map.resolution, map.origin);
  for (std::uint32_t row = 0; row < img.height; ++row) {
    const std::uint32_t y = img.height - row - 1;  // image row 0 is the top of the map
    for (std::uint32_t x = 0; x < img.width; ++x) {
      double color = img.pixels[std::size_t(row) * img.width + x];
      if (map.negate) color = 255.0 - color;
      if (map.mode == MapMode::raw) {
        // map_server stores the raw byte; 255 reads back as -1 (unknown).
        const int v = static_cast<int>(color);
        const auto value = static_cast<std::int8_t>(v > 127 ? v - 256 : v);
        CellState state = CellState::unknown;
        if (value >= 0 && value > map.occupied_thresh * 100.0)
          state = CellState::occupied;
        else if (value >= 0 && value < map.free_thresh * 100.0)
          state = CellState::free;
        map.grid.set(x, y, state, value);
        continue;
      }
      const double occ = (255.0 - color) / 255.0;
      if (occ > map.occupied_thresh) {
        map.grid.set(x, y, CellState::occupied, 100);
      } else if (occ < map.free_thresh) {
        map.grid.set(x, y, CellState::free, 0);
      } else if (map.mode == MapMode::trinary) {
        map.grid.set(x, y, CellState::unknown, -1);
      } else {
        const double ratio = (occ - map.free_thresh) / (map.occupied_thresh - map.free_thresh);
        map.grid.set(x, y, CellState::unknown, static_cast<std::int8_t>(1 + 98 * ratio));
      }
    }
  }
}

void save_ros_map(const OccupancyGrid& grid, const std::filesystem::path& yaml_path) {
  std::filesystem::path pgm_path = yaml_path;
  pgm_path.replace_extension(".pgm");
  std::string header =
      "P5\n# taws occupancy grid\n" + std::to_string(grid.width()) + " " + std::to_string(grid.height()) + "\n255\n";
  std::string raster(std::size_t(grid.width()) * grid.height(), '\0');
  for (std::uint32_t row = 0; row < grid.height(); ++row) {
    const std::uint32_t y = grid.height() - row - 1;
    for (std::uint32_t x = 0; x < grid.width(); ++x) {
      const CellState s = grid.state(x, y);
      const unsigned char v = s == CellState::free ? 254 : s == CellState::occupied ? 0 : 205;
      raster[std::size_t(row) * grid.width() + x] = static_cast<char>(v);
    }
  }
  std::ostringstream yaml;
  yaml << "image: " << pgm_path.filename().string() << "\n"
       << "mode: trinary\n"
       << "resolution: " << format_double(grid.resolution()) << "\n"
       << "origin: [" << format_double(grid.origin().x) << ", " << format_double(grid.origin().y) << ", "
       << format_double(grid.origin().yaw) << "]\n"
       << "negate: 0\n"
       << "occupied_thresh: 0.65\n"
       << "free_thresh: 0.196\n";
  AtomicFile image(pgm_path);
  image.write(header);
  image.write(raster);
  AtomicFile meta(yaml_path);
  meta.write(yaml.str());
  image.commit();
  meta.commit();
}

}  // namespace taws
