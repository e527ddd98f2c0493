#pragma once
// Synthetic ROS maps for tests, benchmarks and scenarios: a factory floor
// (halls, RoboCup Logistics League style machines, first-aid spots) or a house
// (rooms by recursive partition, doors, furniture). Deterministic for a seed.
//
// World frame: the map origin is (0, 0, 0), so world coordinates are metres
// from the lower-left corner of the map and cell (i, j) spans
// [i, i+1) x [j, j+1) times the resolution.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "taws/map/OccupancyGrid.h"

namespace taws {

enum class MapStyle { factory, house };

const char* to_string(MapStyle style);
// "factory" or "house"; throws Error naming `field` otherwise.
MapStyle parse_map_style(std::string_view text, std::string_view field = "style");

struct MapGeneratorParams {
  MapStyle style = MapStyle::factory;
  double width_m = 20.0;
  double height_m = 15.0;
  double resolution = 0.05;  // metres per cell
  std::uint64_t seed = 1;
  // Factory only; unset = one machine per 20 m^2 of floor (as many as fit).
  std::optional<std::size_t> machines;
  double wall_thickness = 0.2;
  // Unset = style default: 2 m hall gates (factory), 0.9-1.2 m doors (house).
  std::optional<double> door_width;
  // Cells outside the outer wall are unknown, as in a SLAM map; otherwise the
  // outer wall runs along the map edge.
  bool unknown_border = false;
};

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

// Axis-aligned rectangle in world metres.
struct RectM {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  Point2 centre() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
};

// A gap in a wall. `yaw` is the direction the wall runs (0: along x, pi/2: along y).
struct Door {
  Point2 centre;
  double width = 0.0;
  double yaw = 0.0;
  bool along_x() const { return yaw == 0.0; }
};

struct Room {
  std::string name;
  RectM rect;  // floor inside the wall faces
};

// A production machine: a `size.x` x `size.y` box (long side first) turned by
// `yaw` (0 or pi/2). Input and output are the two long sides, given by their
// outward normals, with a docking point in front of each.
struct Machine {
  std::string name;
  std::string type;  // BS, CS, RS, DS or SS
  Point2 centre;
  Point2 size{0.7, 0.35};
  double yaw = 0.0;
  Point2 input_normal, output_normal;
  Point2 input_point, output_point;
  RectM footprint() const;
};

struct GeneratedMap {
  OccupancyGrid grid;
  MapGeneratorParams params;  // as given, with the machine count resolved
  RectM building;             // outer faces of the outer wall
  std::vector<RectM> walls;
  std::vector<Door> doors;
  std::vector<Room> rooms;
  std::vector<Machine> machines;
  std::vector<Point2> first_aid;  // factory: free floor near a wall
  std::vector<RectM> furniture;   // house
  // Fixes the final connectivity check had to make (obstacles removed,
  // passages carved); 0 when the construction alone was enough.
  std::size_t repairs = 0;
  double free_fraction() const;
};

// Throws Error naming the parameter on bad input (zero size, non-positive
// resolution, too many machines for the area, ...). Every free cell of the
// result is 4-connected to every other.
GeneratedMap generate_map(const MapGeneratorParams& params);

// The features as YAML (walls, doors, rooms, machines, first-aid spots,
// furniture), and the same written atomically to `yaml`.
std::string map_features_yaml(const GeneratedMap& map);
void save_map_features(const GeneratedMap& map, const std::filesystem::path& yaml);

// Number of 4-connected components of free cells.
std::size_t count_free_components(const OccupancyGrid& grid);
// Joins every free component to another by carving the shortest passage
// through occupied cells (never through unknown ones) until one is left, or no
// passage exists. Returns the number of passages carved.
std::size_t connect_free_space(OccupancyGrid& grid);

}  // namespace taws
