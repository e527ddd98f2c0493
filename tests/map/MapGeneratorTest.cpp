#include "taws/map/MapGenerator.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <queue>
#include <set>

#include "support/TestSupport.h"
#include "taws/core/Error.h"
#include "taws/map/MapIO.h"

namespace taws {
namespace {

MapGeneratorParams params_for(MapStyle style, double w, double h, std::uint64_t seed, double resolution = 0.05) {
  MapGeneratorParams p;
  p.style = style;
  p.width_m = w;
  p.height_m = h;
  p.seed = seed;
  p.resolution = resolution;
  return p;
}

// Independent of the generator's own run labelling: a plain BFS.
std::size_t free_components_by_bfs(const OccupancyGrid& g) {
  std::vector<std::uint8_t> seen(g.cell_count(), 0);
  std::size_t components = 0;
  for (std::uint32_t sy = 0; sy < g.height(); ++sy) {
    for (std::uint32_t sx = 0; sx < g.width(); ++sx) {
      if (g.state(sx, sy) != CellState::free || seen[g.index(sx, sy)]) continue;
      ++components;
      std::queue<std::pair<std::uint32_t, std::uint32_t>> q;
      q.push({sx, sy});
      seen[g.index(sx, sy)] = 1;
      while (!q.empty()) {
        const auto [x, y] = q.front();
        q.pop();
        const std::int64_t nb[4][2] = {{x + 1, y}, {std::int64_t(x) - 1, y}, {x, y + 1}, {x, std::int64_t(y) - 1}};
        for (const auto& n : nb) {
          if (n[0] < 0 || n[1] < 0 || n[0] >= g.width() || n[1] >= g.height()) continue;
          const auto nx = static_cast<std::uint32_t>(n[0]), ny = static_cast<std::uint32_t>(n[1]);
          if (g.state(nx, ny) != CellState::free || seen[g.index(nx, ny)]) continue;
          seen[g.index(nx, ny)] = 1;
          q.push({nx, ny});
        }
      }
    }
  }
  return components;
}

CellState state_at(const OccupancyGrid& g, double x, double y) {
  std::uint32_t cx = 0, cy = 0;
  EXPECT_TRUE(g.world_to_cell(x, y, cx, cy)) << "(" << x << ", " << y << ") is outside the map";
  return g.state(cx, cy);
}

bool overlaps(const RectM& a, const RectM& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

double gap_between(const RectM& a, const RectM& b) {
  const double dx = std::max({a.x0 - b.x1, b.x0 - a.x1, 0.0});
  const double dy = std::max({a.y0 - b.y1, b.y0 - a.y1, 0.0});
  return std::hypot(dx, dy);
}

void expect_error_naming(const MapGeneratorParams& p, const std::string& name) {
  try {
    generate_map(p);
    ADD_FAILURE() << "expected an error naming " << name;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(MapGenerator, SameSeedGivesAnIdenticalGrid) {
  for (const MapStyle style : {MapStyle::factory, MapStyle::house}) {
    const auto p = params_for(style, 24, 17, 42);
    const GeneratedMap a = generate_map(p), b = generate_map(p);
    EXPECT_EQ(a.grid.states(), b.grid.states()) << to_string(style);
    EXPECT_EQ(map_features_yaml(a), map_features_yaml(b)) << to_string(style);
  }
}

TEST(MapGenerator, DifferentSeedsGiveDifferentGrids) {
  for (const MapStyle style : {MapStyle::factory, MapStyle::house}) {
    const GeneratedMap a = generate_map(params_for(style, 24, 17, 1));
    const GeneratedMap b = generate_map(params_for(style, 24, 17, 2));
    EXPECT_NE(a.grid.states(), b.grid.states()) << to_string(style);
  }
}

TEST(MapGenerator, HonoursTheRequestedSizeAndResolution) {
  struct Case {
    double w, h, res;
    std::uint32_t cells_w, cells_h;
  };
  for (const Case& c : {Case{20, 15, 0.05, 400, 300}, Case{7.3, 5, 0.1, 73, 50}, Case{5, 5, 0.25, 20, 20},
                        Case{33.33, 12, 0.05, 667, 240}}) {
    for (const MapStyle style : {MapStyle::factory, MapStyle::house}) {
      const GeneratedMap m = generate_map(params_for(style, c.w, c.h, 3, c.res));
      EXPECT_EQ(m.grid.width(), c.cells_w);
      EXPECT_EQ(m.grid.height(), c.cells_h);
      EXPECT_DOUBLE_EQ(m.grid.resolution(), c.res);
      EXPECT_EQ(m.grid.origin().x, 0.0);
      EXPECT_EQ(m.grid.origin().y, 0.0);
      EXPECT_NEAR(m.grid.width() * c.res, c.w, c.res);
      EXPECT_NEAR(m.grid.height() * c.res, c.h, c.res);
    }
  }
}

TEST(MapGenerator, FreeSpaceIsOneFourConnectedComponentForManySeedsAndBothStyles) {
  const double sizes[][2] = {{5, 5}, {12, 9}, {25, 18}, {41, 30}};
  const double resolutions[] = {0.05, 0.1, 0.2};
  std::size_t maps = 0;
  for (const MapStyle style : {MapStyle::factory, MapStyle::house}) {
    for (std::uint64_t seed = 1; seed <= 24; ++seed) {
      const auto& size = sizes[seed % 4];
      auto p = params_for(style, size[0], size[1], seed, resolutions[seed % 3]);
      p.unknown_border = seed % 2 == 0;
      const GeneratedMap m = generate_map(p);
      ASSERT_EQ(free_components_by_bfs(m.grid), 1u)
          << to_string(style) << " seed " << seed << " " << size[0] << "x" << size[1];
      EXPECT_EQ(count_free_components(m.grid), 1u);
      EXPECT_GT(m.free_fraction(), 0.3);
      ++maps;
    }
  }
  EXPECT_EQ(maps, 48u);
}

TEST(MapGenerator, FactoryHasSeveralHallsWithGatesOnALargeEnoughFloor) {
  const GeneratedMap m = generate_map(params_for(MapStyle::factory, 60, 40, 5));
  EXPECT_GE(m.rooms.size(), 2u);
  EXPECT_GE(m.doors.size(), m.rooms.size() - 1);  // a spanning tree of halls at least
  EXPECT_GE(m.walls.size(), 4u + m.rooms.size() - 1);
  EXPECT_FALSE(m.first_aid.empty());
  for (const Room& r : m.rooms) EXPECT_EQ(r.name.rfind("hall ", 0), 0u) << r.name;
}

TEST(MapGenerator, MachinesLieInsideTheMapClearOfWallsAndOfEachOther) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    auto p = params_for(MapStyle::factory, 30, 20, seed);
    p.unknown_border = seed % 2 == 1;
    const GeneratedMap m = generate_map(p);
    ASSERT_FALSE(m.machines.empty());
    std::set<std::string> names;
    for (std::size_t i = 0; i < m.machines.size(); ++i) {
      const Machine& a = m.machines[i];
      const RectM f = a.footprint();
      EXPECT_TRUE(names.insert(a.name).second) << "duplicate name " << a.name;
      EXPECT_GE(f.x0, m.building.x0 + p.wall_thickness);
      EXPECT_GE(f.y0, m.building.y0 + p.wall_thickness);
      EXPECT_LE(f.x1, m.building.x1 - p.wall_thickness);
      EXPECT_LE(f.y1, m.building.y1 - p.wall_thickness);
      EXPECT_TRUE(a.yaw == 0.0 || std::abs(a.yaw - 0.5 * std::numbers::pi) < 1e-12);
      EXPECT_NEAR(f.width() * f.height(), 0.7 * 0.35, 1e-9);
      for (const RectM& w : m.walls) EXPECT_FALSE(overlaps(f, w)) << a.name << " overlaps a wall";
      for (std::size_t j = i + 1; j < m.machines.size(); ++j) {
        EXPECT_GT(gap_between(f, m.machines[j].footprint()), 0.5) << a.name << " and " << m.machines[j].name;
      }
      // Input and output: opposite normals across the long sides, docking points on free floor.
      EXPECT_DOUBLE_EQ(a.input_normal.x, -a.output_normal.x);
      EXPECT_DOUBLE_EQ(a.input_normal.y, -a.output_normal.y);
      const bool long_along_x = f.width() > f.height();
      EXPECT_EQ(a.input_normal.x, long_along_x ? 0.0 : a.input_normal.x);
      EXPECT_EQ(a.input_normal.y, long_along_x ? a.input_normal.y : 0.0);
      for (const Point2& q : {a.input_point, a.output_point}) {
        EXPECT_EQ(state_at(m.grid, q.x, q.y), CellState::free) << a.name;
        EXPECT_FALSE(q.x >= f.x0 && q.x <= f.x1 && q.y >= f.y0 && q.y <= f.y1);
      }
      // The footprint is drawn as an obstacle.
      EXPECT_EQ(state_at(m.grid, a.centre.x, a.centre.y), CellState::occupied);
    }
  }
}

TEST(MapGenerator, MachineCountIsHonouredOrDefaultsToScaleWithArea) {
  auto p = params_for(MapStyle::factory, 30, 20, 7);
  p.machines = 9;
  EXPECT_EQ(generate_map(p).machines.size(), 9u);
  p.machines = 0;
  EXPECT_TRUE(generate_map(p).machines.empty());
  p.machines.reset();
  const std::size_t small = generate_map(p).machines.size();
  const std::size_t large = generate_map(params_for(MapStyle::factory, 90, 60, 7)).machines.size();
  EXPECT_GE(small, 10u);
  EXPECT_GT(large, 5 * small);
}

TEST(MapGenerator, TheMachineCountDoesNotMoveTheWalls) {
  auto p = params_for(MapStyle::factory, 40, 25, 11);
  p.machines = 3;
  const GeneratedMap a = generate_map(p);
  p.machines = 20;
  const GeneratedMap b = generate_map(p);
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t i = 0; i < a.walls.size(); ++i) EXPECT_EQ(a.walls[i].x0, b.walls[i].x0);
  EXPECT_EQ(a.doors.size(), b.doors.size());
}

TEST(MapGenerator, DoorsAreFreeCellsInAWallLine) {
  for (const MapStyle style : {MapStyle::factory, MapStyle::house}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const auto p = params_for(style, 36, 24, seed);
      const GeneratedMap m = generate_map(p);
      ASSERT_FALSE(m.doors.empty()) << to_string(style) << " seed " << seed;
      const double res = p.resolution, t = p.wall_thickness;
      for (const Door& d : m.doors) {
        const double ax = d.along_x() ? 1.0 : 0.0, ay = 1.0 - ax;  // along the wall
        const double nx = ay, ny = ax;                             // across it
        const double beside = 0.5 * d.width + 2.0 * res;
        const double front = 0.5 * t + 2.0 * res;
        EXPECT_EQ(state_at(m.grid, d.centre.x, d.centre.y), CellState::free);
        EXPECT_EQ(state_at(m.grid, d.centre.x + beside * ax, d.centre.y + beside * ay), CellState::occupied);
        EXPECT_EQ(state_at(m.grid, d.centre.x - beside * ax, d.centre.y - beside * ay), CellState::occupied);
        EXPECT_EQ(state_at(m.grid, d.centre.x + front * nx, d.centre.y + front * ny), CellState::free);
        EXPECT_EQ(state_at(m.grid, d.centre.x - front * nx, d.centre.y - front * ny), CellState::free);
        if (style == MapStyle::house) {
          EXPECT_GE(d.width, 0.9);
          EXPECT_LE(d.width, 1.2);
        }
      }
    }
  }
}

TEST(MapGenerator, AGivenDoorWidthIsUsedForEveryDoor) {
  auto p = params_for(MapStyle::house, 20, 15, 4);
  p.door_width = 1.05;
  const GeneratedMap m = generate_map(p);
  ASSERT_FALSE(m.doors.empty());
  for (const Door& d : m.doors) EXPECT_DOUBLE_EQ(d.width, 1.05);
}

TEST(MapGenerator, FirstAidSpotsAreOnFreeFloorNearAWall) {
  const GeneratedMap m = generate_map(params_for(MapStyle::factory, 40, 30, 8));
  ASSERT_FALSE(m.first_aid.empty());
  for (const Point2& q : m.first_aid) {
    EXPECT_EQ(state_at(m.grid, q.x, q.y), CellState::free);
    bool wall_near = false;
    for (const RectM& w : m.walls) wall_near = wall_near || gap_between(w, RectM{q.x, q.y, q.x, q.y}) <= 0.6;
    EXPECT_TRUE(wall_near) << "(" << q.x << ", " << q.y << ")";
  }
}

TEST(MapGenerator, HouseHasRoomsWithDoorsAndFurnitureKeptOffTheDoors) {
  const GeneratedMap m = generate_map(params_for(MapStyle::house, 20, 15, 9));
  EXPECT_GE(m.rooms.size(), 4u);
  EXPECT_GE(m.doors.size(), m.rooms.size() - 1);
  EXPECT_TRUE(m.machines.empty());
  EXPECT_FALSE(m.furniture.empty());
  std::set<std::string> names;
  for (const Room& r : m.rooms) EXPECT_TRUE(names.insert(r.name).second) << r.name;
  EXPECT_EQ(names.count("living room"), 1u);
  for (const RectM& f : m.furniture) {
    const Point2 c = f.centre();
    EXPECT_EQ(state_at(m.grid, c.x, c.y), CellState::occupied);
    for (const Door& d : m.doors) {
      EXPECT_GT(gap_between(f, RectM{d.centre.x, d.centre.y, d.centre.x, d.centre.y}), 0.5 * d.width);
    }
  }
}

TEST(MapGenerator, UnknownBorderMarksCellsOutsideTheOuterWallUnknown) {
  auto p = params_for(MapStyle::house, 20, 15, 2);
  p.unknown_border = true;
  const GeneratedMap m = generate_map(p);
  EXPECT_GT(m.building.x0, 0.0);
  EXPECT_EQ(m.grid.state(0, 0), CellState::unknown);
  EXPECT_EQ(m.grid.state(m.grid.width() - 1, m.grid.height() - 1), CellState::unknown);
  for (std::uint32_t y = 0; y < m.grid.height(); ++y) {
    for (std::uint32_t x = 0; x < m.grid.width(); ++x) {
      const double cx = (x + 0.5) * p.resolution, cy = (y + 0.5) * p.resolution;
      const bool outside = cx < m.building.x0 || cy < m.building.y0 || cx > m.building.x1 || cy > m.building.y1;
      if (outside) {
        ASSERT_EQ(m.grid.state(x, y), CellState::unknown) << x << ", " << y;
      }
    }
  }
  // Without the option the outer wall is the map edge.
  p.unknown_border = false;
  const GeneratedMap edge = generate_map(p);
  EXPECT_EQ(edge.grid.state(0, 0), CellState::occupied);
  EXPECT_EQ(std::count(edge.grid.states().begin(), edge.grid.states().end(), CellState::unknown), 0);
}

TEST(MapGenerator, SaveAndLoadThroughRosMapReproducesTheGrid) {
  test::TempDir dir;
  auto p = params_for(MapStyle::factory, 18, 12, 6);
  p.unknown_border = true;
  const GeneratedMap m = generate_map(p);
  save_ros_map(m.grid, dir / "f.yaml");
  const RosMap back = load_ros_map(dir / "f.yaml");
  EXPECT_EQ(back.grid.width(), m.grid.width());
  EXPECT_EQ(back.grid.height(), m.grid.height());
  EXPECT_DOUBLE_EQ(back.grid.resolution(), m.grid.resolution());
  EXPECT_EQ(back.grid.states(), m.grid.states());
}

TEST(MapGenerator, FeaturesYamlListsWhatWasPlaced) {
  test::TempDir dir;
  const GeneratedMap m = generate_map(params_for(MapStyle::factory, 30, 20, 12));
  save_map_features(m, dir / "f.features.yaml");
  const YAML::Node root = YAML::LoadFile((dir / "f.features.yaml").string());
  EXPECT_EQ(root["style"].as<std::string>(), "factory");
  EXPECT_EQ(root["seed"].as<std::uint64_t>(), 12u);
  EXPECT_EQ(root["walls"].size(), m.walls.size());
  EXPECT_EQ(root["doors"].size(), m.doors.size());
  EXPECT_EQ(root["rooms"].size(), m.rooms.size());
  EXPECT_EQ(root["first_aid"].size(), m.first_aid.size());
  ASSERT_EQ(root["machines"].size(), m.machines.size());
  const YAML::Node first = root["machines"][0];
  EXPECT_EQ(first["name"].as<std::string>(), m.machines[0].name);
  EXPECT_NEAR(first["x"].as<double>(), m.machines[0].centre.x, 1e-6);
  EXPECT_NEAR(first["y"].as<double>(), m.machines[0].centre.y, 1e-6);
  // The input side in the machine frame, as rcll_machine reads it.
  for (std::size_t i = 0; i < m.machines.size(); ++i) {
    const Machine& mc = m.machines[i];
    const double sign = root["machines"][i]["input"].as<std::string>() == "+y" ? 1.0 : -1.0;
    EXPECT_NEAR(mc.input_normal.x, -sign * std::sin(mc.yaw), 1e-9) << mc.name;
    EXPECT_NEAR(mc.input_normal.y, sign * std::cos(mc.yaw), 1e-9) << mc.name;
  }
  EXPECT_EQ(root["doors"][0]["name"].as<std::string>(), "door_1");
  EXPECT_EQ(root["first_aid"][0]["name"].as<std::string>(), "first_aid_1");
  EXPECT_NEAR(root["doors"][0]["width"].as<double>(), m.doors[0].width, 1e-6);
}

TEST(MapGenerator, BadParametersThrowNamingTheParameter) {
  const auto base = params_for(MapStyle::factory, 20, 15, 1);
  auto p = base;
  p.width_m = 0;
  expect_error_naming(p, "width_m");
  p = base;
  p.height_m = 0;
  expect_error_naming(p, "height_m");
  p = base;
  p.width_m = std::nan("");
  expect_error_naming(p, "width_m");
  p = base;
  p.resolution = 0;
  expect_error_naming(p, "resolution");
  p.resolution = -0.05;
  expect_error_naming(p, "resolution");
  p = base;
  p.width_m = p.height_m = 5;
  p.machines = 1000;
  expect_error_naming(p, "machines");
  p = base;
  p.wall_thickness = 0;
  expect_error_naming(p, "wall_thickness");
  p = base;
  p.door_width = 0.01;
  expect_error_naming(p, "door_width");
  p = base;
  p.style = MapStyle::house;
  p.door_width = 3.0;  // wider than the narrowest room allows
  expect_error_naming(p, "door_width");
  p = base;
  p.style = MapStyle::house;
  p.machines = 3;
  expect_error_naming(p, "machines");
  p = base;
  p.width_m = p.height_m = 2000;  // 1.6e9 cells
  expect_error_naming(p, "width_m");
  EXPECT_THROW(parse_map_style("castle"), Error);
}

TEST(MapGenerator, ConnectFreeSpaceCarvesAPassageIntoAWalledOffPocket) {
  // A 30 x 20 room with a closed 8 x 6 box inside it.
  OccupancyGrid g = test::make_grid(30, 20, 0.1,
                                    {{0, 0, 30, 1},
                                     {0, 19, 30, 20},
                                     {0, 0, 1, 20},
                                     {29, 0, 30, 20},
                                     {10, 5, 18, 6},
                                     {10, 11, 18, 12},
                                     {10, 5, 11, 12},
                                     {17, 5, 18, 12}});
  ASSERT_EQ(count_free_components(g), 2u);
  EXPECT_EQ(connect_free_space(g), 1u);
  EXPECT_EQ(count_free_components(g), 1u);
  EXPECT_EQ(free_components_by_bfs(g), 1u);
  // Unknown cells are never carved: a pocket walled by unknown stays apart.
  OccupancyGrid u = test::make_grid(10, 10, 0.1, {});
  for (std::uint32_t i = 0; i < 10; ++i) u.set(5, i, CellState::unknown);
  EXPECT_EQ(connect_free_space(u), 0u);
  EXPECT_EQ(count_free_components(u), 2u);
}

// Its speed is measured by perf/bench_large (BM_GenerateFactory500m).
TEST(MapGenerator, A500By500MetreFactoryIsOneConnectedFreeSpace) {
  auto p = params_for(MapStyle::factory, 500, 500, 1);  // 10 000 x 10 000 cells
  const GeneratedMap m = generate_map(p);
  EXPECT_EQ(m.grid.width(), 10000u);
  EXPECT_EQ(m.grid.height(), 10000u);
  EXPECT_EQ(count_free_components(m.grid), 1u);
  EXPECT_GT(m.machines.size(), 1000u);
}

}  // namespace
}  // namespace taws
