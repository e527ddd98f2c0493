// The built-in plugins ring, sector and zone, loaded from their shared
// modules through the host exactly as a scenario would load them, checked
// against hand-computed values on the reference map and on small synthetic
// maps, and every option-validation error they raise.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/collision/GridTraversal.h"
#include "taws/core/Error.h"
#include "taws/core/Random.h"
#include "taws/map/MapIO.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"

namespace taws {
namespace {

using Point = std::array<double, 2>;
constexpr double kTol = 1e-6;

std::filesystem::path plugin_file(const std::string& module) {
  return std::filesystem::path(TAWS_BINARY_DIR) / "plugins" / ("taws_" + module + ".so");
}

// One registry for the whole program: each library is loaded once.
PluginRegistry& registry() {
  static PluginRegistry r(PluginSearchOptions{{}, false, false});
  return r;
}
// `ring` and `sector` are templates of one library, taws_ring.
PluginTemplateRef activity_template(const std::string& name) {
  return registry().find(PluginKind::activity, name, plugin_file(name == "sector" ? "ring" : name));
}
PluginTemplateRef preference_template(const std::string& name) {
  return registry().find(PluginKind::preference, name, plugin_file(name));
}

std::unique_ptr<ActivityPlugin> make_activity(const std::string& templ, const std::string& options_yaml,
                                              const PluginHost& host) {
  return std::make_unique<ActivityPlugin>(activity_template(templ), "test", test::yaml_value(options_yaml), host,
                                          "test.yaml: activities[0]");
}
std::unique_ptr<PreferencePlugin> make_preference(const std::string& options_yaml, const PluginHost& host) {
  return std::make_unique<PreferencePlugin>(preference_template("zone"), "test", test::yaml_value(options_yaml), host,
                                            "test.yaml: preferences[0]");
}

// Values of functions [first, first + count) at `points`: out[j][i].
std::vector<std::vector<float>> evaluate(const ScoringPlugin& p, const std::vector<Point>& points, std::size_t first,
                                         std::size_t count) {
  std::vector<double> configs;
  for (const Point& q : points) configs.insert(configs.end(), q.begin(), q.end());
  const std::size_t n = points.size();
  std::vector<float> out(count * n);
  p.evaluate(configs, 2, first, count, out.data(), n);
  std::vector<std::vector<float>> rows(count);
  for (std::size_t j = 0; j < count; ++j)
    rows[j].assign(out.begin() + std::ptrdiff_t(j * n), out.begin() + std::ptrdiff_t((j + 1) * n));
  return rows;
}
std::vector<float> evaluate_one(const ScoringPlugin& p, std::size_t function, const std::vector<Point>& points) {
  return evaluate(p, points, function, 1)[0];
}
float value_at(const ScoringPlugin& p, std::size_t function, Point q) {
  return evaluate_one(p, function, {q})[0];
}

Point polar(Point centre, double distance, double bearing) {
  return {centre[0] + distance * std::cos(bearing), centre[1] + distance * std::sin(bearing)};
}

// The plugin is named once: by the host's prefix (or the host's own option
// checks), never again by the plugin's message.
void expect_plugin_named_once(const std::string& msg) {
  const std::size_t first = msg.find("plugin '");
  EXPECT_NE(first, std::string::npos) << msg;
  if (first != std::string::npos) {
    EXPECT_EQ(msg.find("plugin '", first + 1), std::string::npos) << "named twice: " << msg;
  }
  const std::size_t instance = msg.find("instance '");
  if (instance != std::string::npos) {
    EXPECT_EQ(msg.find("instance '", instance + 1), std::string::npos) << "named twice: " << msg;
  }
}

// Runs `make` and expects an Error whose message contains every fragment and
// names the plugin once.
template <class Make>
void expect_error(Make&& make, std::initializer_list<const char*> fragments) {
  try {
    make();
    ADD_FAILURE() << "no error; expected one containing '" << *fragments.begin() << "'";
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    expect_plugin_named_once(msg);
  }
}

// A bare n-D configuration space: a box, everything valid, no map.
class BoxSpace final : public CollisionChecker {
 public:
  explicit BoxSpace(std::size_t dim) {
    bounds_.lower.assign(dim, 0.0);
    bounds_.upper.assign(dim, 10.0);
  }
  std::size_t dimension() const override { return bounds_.dimension(); }
  const Bounds& bounds() const override { return bounds_; }
  void check_points(std::span<const double>, std::span<std::uint8_t> valid) const override {
    std::fill(valid.begin(), valid.end(), std::uint8_t(1));
  }
  void check_motions(std::span<const double>, std::span<const double>, std::span<std::uint8_t> valid) const override {
    std::fill(valid.begin(), valid.end(), std::uint8_t(1));
  }
  std::string describe() const override { return "box"; }

 private:
  Bounds bounds_;
};

// A free 10 m x 10 m map (200 x 200 cells of 5 cm), optionally with walls.
struct OpenScene {
  explicit OpenScene(const std::vector<test::CellRect>& walls = {})
      : checker(test::make_grid(200, 200, 0.05, walls)), host(&checker, std::filesystem::temp_directory_path()) {}
  GridCollisionChecker checker;
  PluginHost host;
};

// The reference map simple_house, loaded once.
class BuiltinOnHouseMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (test::robis_dir().empty()) return;
    map_ = std::make_unique<RosMap>(load_ros_map(test::robis_dir() / "maps" / "simple_house.yaml"));
    checker_ = std::make_unique<GridCollisionChecker>(map_->grid);
    host_ = std::make_unique<PluginHost>(checker_.get(), test::robis_dir());
  }
  static void TearDownTestSuite() {
    host_.reset();
    checker_.reset();
    map_.reset();
  }
  void SetUp() override { TAWS_REQUIRE_DATASET(); }

  static const PluginHost& host() { return *host_; }
  static const OccupancyGrid& grid() { return checker_->grid(); }
  static bool occupied(Point q) {
    std::uint32_t cx, cy;
    return grid().world_to_cell(q[0], q[1], cx, cy) && grid().state(cx, cy) == CellState::occupied;
  }
  static std::string object_file() {
    return (test::robis_dir() / "object_config" / "simple_house_05doughnuts_variant05.yaml").string();
  }

  static std::unique_ptr<RosMap> map_;
  static std::unique_ptr<GridCollisionChecker> checker_;
  static std::unique_ptr<PluginHost> host_;
};
std::unique_ptr<RosMap> BuiltinOnHouseMap::map_;
std::unique_ptr<GridCollisionChecker> BuiltinOnHouseMap::checker_;
std::unique_ptr<PluginHost> BuiltinOnHouseMap::host_;

// In simple_house_05doughnuts_variant05, dougnut_3 sits at (7.05, 5.95), on
// the lower edge of the two-cell-thick wall at y in [5.95, 6.05) that runs
// east from x = 6.9; the room below is free.
constexpr Point kDoughnut3{7.05, 5.95};

// ------------------------------------------------------------------ ring --

TEST_F(BuiltinOnHouseMap, RingReadsTheActivitiesOfARobisObjectFile) {
  const auto ring = make_activity("ring", "instances: {file: " + object_file() + "}", host());
  ASSERT_EQ(ring->activities().size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const std::string id = "dougnut_" + std::to_string(i + 1);
    EXPECT_EQ(ring->activities()[i].id, id);
    EXPECT_EQ(ring->activities()[i].name, "inspect " + id);
    EXPECT_DOUBLE_EQ(ring->activities()[i].duration, 5.0);
  }
  const auto named = make_activity(
      "ring", "{instances: {file: " + object_file() + ", key: doughnuts}, activity_prefix: look at}", host());
  EXPECT_EQ(named->activities()[2].name, "look at dougnut_3");
  const auto bare = make_activity("ring", "{instances: {file: " + object_file() + "}, activity_prefix: ''}", host());
  EXPECT_EQ(bare->activities()[2].name, "dougnut_3");
}

TEST_F(BuiltinOnHouseMap, RingIsOneStrictlyInsideTheAnnulusWithAClearLineAndZeroElsewhere) {
  const auto ring = make_activity("ring", "instances: {file: " + object_file() + "}", host());
  ASSERT_TRUE(occupied(kDoughnut3));
  const std::vector<Point> points = {
      {7.3, 4.7},   // d = 1.275, clear line from the room below
      {7.06, 4.1},  // d = 1.85, just inside the outer edge 1.9
      {7.05, 5.5},  // d = 0.45: inside the hole (< 0.7)
      {7.05, 3.9},  // d = 2.05: outside (> 1.9)
      {7.05, 7.0},  // d = 1.05 from the room above: the line crosses the wall
      {6.2, 5.2},   // d = 1.13 from below-left: the line enters the wall west of the centre
  };
  const std::vector<float> expected = {1, 1, 0, 0, 0, 0};
  const std::vector<float> got = evaluate_one(*ring, 2, points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(got[i], expected[i]) << "at (" << points[i][0] << ", " << points[i][1] << ")";
  }
}

TEST_F(BuiltinOnHouseMap, RingWithoutLineOfSightIgnoresWalls) {
  const auto ring = make_activity("ring", "{instances: {file: " + object_file() + "}, line_of_sight: false}", host());
  EXPECT_EQ(value_at(*ring, 2, {7.05, 7.0}), 1.0f);  // blocked by the wall with line_of_sight
  EXPECT_EQ(value_at(*ring, 2, {6.2, 5.2}), 1.0f);
  EXPECT_EQ(value_at(*ring, 2, {7.05, 5.5}), 0.0f);  // the distance rule still holds
}

TEST_F(BuiltinOnHouseMap, RingCentreCellDoesNotBlockButOtherOccupiedCellsDo) {
  // Centres in the middle of a wall cell: (7.075, 5.975) in the wall's lower
  // row, (7.075, 6.025) in its upper row.
  constexpr Point lower{7.075, 5.975}, upper{7.075, 6.025};
  ASSERT_TRUE(occupied(lower));
  ASSERT_TRUE(occupied(upper));
  const auto ring =
      make_activity("ring", "instances: [{name: low, x: 7.075, y: 5.975}, {name: high, x: 7.075, y: 6.025}]", host());
  // From the room below, the line reaches the lower cell through free cells only.
  EXPECT_EQ(value_at(*ring, 0, {7.3, 4.7}), 1.0f);
  EXPECT_EQ(value_at(*ring, 0, {7.075, 4.975}), 1.0f);
  // ... but to see the upper cell it must cross the lower one.
  EXPECT_EQ(value_at(*ring, 1, {7.3, 4.7}), 0.0f);
  // From the room above it is the other way round.
  EXPECT_EQ(value_at(*ring, 1, {7.3, 7.3}), 1.0f);
  EXPECT_EQ(value_at(*ring, 0, {7.3, 7.3}), 0.0f);
  // A line entering the wall before it reaches the centre cell is blocked.
  EXPECT_EQ(value_at(*ring, 0, {6.2, 5.2}), 0.0f);
}

TEST_F(BuiltinOnHouseMap, RingGaussianProfileFollowsTheDistanceInsideTheRing) {
  const auto ring = make_activity("ring",
                                  "{instances: [{name: low, x: 7.075, y: 5.975, radius: 1.3, "
                                  "std_dev: 0.3}], profile: gaussian}",
                                  host());
  EXPECT_NEAR(value_at(*ring, 0, {7.075, 4.975}), 0.606530660, kTol);  // d = 1.0: exp(-0.5)
  EXPECT_NEAR(value_at(*ring, 0, {7.075, 4.775}), 0.945959469, kTol);  // d = 1.2: exp(-1/18)
  EXPECT_NEAR(value_at(*ring, 0, {7.075, 4.675}), 1.0, kTol);          // d = 1.3
  EXPECT_EQ(value_at(*ring, 0, {7.075, 5.375}), 0.0f);                 // d = 0.6 < 0.7
  EXPECT_EQ(value_at(*ring, 0, {7.075, 7.0}), 0.0f);                   // behind the wall
}

// The plugin's batched answers equal a direct evaluation of the rule with the
// engine's exact grid traversal, on configurations spread over the map, for
// any sub-range of functions and any output stride.
TEST_F(BuiltinOnHouseMap, RingAgreesWithTheRuleOnRandomConfigurations) {
  const auto ring = make_activity("ring", "instances: {file: " + object_file() + "}", host());
  YAML::Node file = YAML::LoadFile(object_file());
  struct Centre {
    double x, y;
  };
  std::vector<Centre> centres;
  for (const auto& d : file["doughnuts"]) centres.push_back({d["x"].as<double>(), d["y"].as<double>()});
  ASSERT_EQ(centres.size(), 5u);

  const std::vector<std::uint8_t> mask = grid().occupied_mask();
  const GridView view{mask.data(), grid().width(), grid().height()};
  Rng rng(7);
  const std::size_t n = 4000;
  std::vector<double> configs;
  for (std::size_t i = 0; i < n; ++i) {
    // Near the doughnuts, so that many fall inside a ring.
    const Centre& c = centres[rng.below(centres.size())];
    const double r = rng.uniform(0.0, 2.2), a = rng.uniform(-std::numbers::pi, std::numbers::pi);
    configs.push_back(c.x + r * std::cos(a));
    configs.push_back(c.y + r * std::sin(a));
  }
  const std::size_t stride = n + 7;
  std::vector<float> out(5 * stride, -1.0f);
  ring->evaluate(configs, 2, 0, 5, out.data(), stride);
  std::size_t positives = 0, blocked = 0;
  for (std::size_t j = 0; j < 5; ++j) {
    for (std::size_t i = 0; i < n; ++i) {
      const double x = configs[2 * i], y = configs[2 * i + 1];
      const double d = std::hypot(x - centres[j].x, y - centres[j].y);
      bool expected = d > 0.7 && d < 1.9;
      if (expected) {
        double gx0, gy0, gx1, gy1;
        grid().world_to_grid(x, y, gx0, gy0);
        grid().world_to_grid(centres[j].x, centres[j].y, gx1, gy1);
        expected = segment_clear(view, gx0, gy0, gx1, gy1, true);
        blocked += !expected;
      }
      positives += expected;
      ASSERT_EQ(out[j * stride + i], expected ? 1.0f : 0.0f) << "dougnut " << j + 1 << " at (" << x << ", " << y << ")";
    }
  }
  EXPECT_GT(positives, n / 4);
  EXPECT_GT(blocked, n / 50);
  // A sub-range with its own stride gives the same rows.
  std::vector<float> part(2 * (n + 3));
  ring->evaluate(configs, 2, 2, 2, part.data(), n + 3);
  for (std::size_t j = 0; j < 2; ++j)
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(part[j * (n + 3) + i], out[(j + 2) * stride + i]);
}

TEST_F(BuiltinOnHouseMap, RingEvaluationIsThreadSafe) {
  const auto ring = make_activity("ring", "instances: {file: " + object_file() + "}", host());
  constexpr std::size_t kThreads = 4, kBatch = 1500;
  std::vector<std::vector<double>> batches(kThreads);
  Rng rng(11);
  for (auto& b : batches)
    for (std::size_t i = 0; i < kBatch; ++i) {
      b.push_back(rng.uniform(0.0, 13.0));
      b.push_back(rng.uniform(0.0, 10.7));
    }
  std::vector<std::vector<float>> serial(kThreads, std::vector<float>(5 * kBatch));
  for (std::size_t t = 0; t < kThreads; ++t) ring->evaluate(batches[t], 2, 0, 5, serial[t].data(), kBatch);
  std::vector<std::vector<float>> parallel(kThreads, std::vector<float>(5 * kBatch));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep) ring->evaluate(batches[t], 2, 0, 5, parallel[t].data(), kBatch);
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t t = 0; t < kThreads; ++t) EXPECT_EQ(parallel[t], serial[t]);
}

// ---------------------------------------------------------------- sector --

TEST(BuiltinSector, IsCentredOnItsAngle) {
  OpenScene scene;
  const Point c{5.0, 5.0};
  // The defaults angle 0.75, arclen 1.57: bearings in 0.75 ± 0.785.
  const auto sector =
      make_activity("sector", "instances: [{name: b, x: 5, y: 5, radius: 1.0, std_dev: 0.2}]", scene.host);
  EXPECT_EQ(sector->activities()[0].name, "inspect b");
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.0, 0.75)), 1.0f);
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.0, 0.75 + 0.7)), 1.0f);
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.0, 0.75 - 0.7)),
            1.0f);  // an off-centre [angle, angle + arclen] misses this
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.0, 0.75 + 0.85)), 0.0f);
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.0, 0.75 - 0.85)), 0.0f);
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.0, 0.75 + 1.5)),
            0.0f);  // ... and an off-centre one includes this
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.0, 0.75 + std::numbers::pi)), 0.0f);
  // The ring rule: 0.6 < d < 1.4.
  EXPECT_EQ(value_at(*sector, 0, polar(c, 0.55, 0.75)), 0.0f);
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.35, 0.75)), 1.0f);
  EXPECT_EQ(value_at(*sector, 0, polar(c, 1.45, 0.75)), 0.0f);
}

TEST(BuiltinSector, WrapsAroundAtPlusMinusPi) {
  OpenScene scene;
  const Point c{5.0, 5.0};
  const auto sector = make_activity("sector",
                                    "instances: ["
                                    "{name: west, x: 5, y: 5, radius: 1, std_dev: 0.2, angle: 3.0, arclen: 1.0},"
                                    "{name: west2, x: 5, y: 5, radius: 1, std_dev: 0.2, angle: -3.0, arclen: 1.0},"
                                    "{name: pi, x: 5, y: 5, radius: 1, std_dev: 0.2, angle: 3.141592653589793, "
                                    "arclen: 0.5},"
                                    "{name: big, x: 5, y: 5, radius: 1, std_dev: 0.2, angle: 4.0, arclen: 1.0}]",
                                    scene.host);
  const double pi = std::numbers::pi;
  struct Case {
    std::size_t function;
    double bearing;
    float expected;
  };
  const std::vector<Case> cases = {
      // angle 3.0: bearings 2.5 .. 3.5, i.e. 2.5 .. π and -π .. -2.783
      {0, 2.6, 1},
      {0, pi, 1},
      {0, -3.0, 1},
      {0, -2.85, 1},
      {0, -2.7, 0},
      {0, 2.4, 0},
      {0, 0.0, 0},
      // angle -3.0: the mirror image
      {1, -2.6, 1},
      {1, -pi, 1},
      {1, 3.0, 1},
      {1, 2.85, 1},
      {1, 2.7, 0},
      {1, -2.4, 0},
      // angle π: ±(π - 0.2) inside, ±(π - 0.3) outside
      {2, pi - 0.2, 1},
      {2, -(pi - 0.2), 1},
      {2, pi - 0.3, 0},
      {2, -(pi - 0.3), 0},
      // angle 4.0 (= 4 - 2π = -2.283): bearings -2.783 .. -1.783
      {3, 4.0 - 2 * pi, 1},
      {3, 4.4 - 2 * pi, 1},
      {3, 3.6 - 2 * pi, 1},
      {3, -1.6, 0},
      {3, 3.0, 0},
      {3, 2.0, 0},
  };
  for (const Case& k : cases) {
    EXPECT_EQ(value_at(*sector, k.function, polar(c, 1.0, k.bearing)), k.expected)
        << sector->activities()[k.function].id << " at bearing " << k.bearing;
  }
}

TEST(BuiltinSector, FullArcEqualsTheRingAndProfilesAgree) {
  OpenScene scene;
  const std::string rec = "{name: a, x: 4, y: 6, radius: 1.2, std_dev: 0.25";
  const auto sector =
      make_activity("sector", "{instances: [" + rec + ", arclen: 6.283185307179586}], profile: gaussian}", scene.host);
  const auto ring = make_activity("ring", "{instances: [" + rec + "}], profile: gaussian}", scene.host);
  Rng rng(3);
  std::vector<Point> points;
  for (int i = 0; i < 3000; ++i) points.push_back(polar({4, 6}, rng.uniform(0, 2.0), rng.uniform(-4, 4)));
  const auto a = evaluate_one(*sector, 0, points);
  const auto b = evaluate_one(*ring, 0, points);
  std::size_t positive = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(a[i], b[i]);
    positive += a[i] > 0;
  }
  EXPECT_GT(positive, points.size() / 3);
  // Gaussian: exp(-(d - r)^2 / (2 sigma^2)) at d = 1.0.
  EXPECT_NEAR(value_at(*sector, 0, polar({4, 6}, 1.0, 2.0)), std::exp(-0.04 / 0.125), kTol);
}

TEST(BuiltinSector, NeedsALineOfSightToTheCentre) {
  // A wall of cells x in [100, 102), y in [60, 140): world x in [5.0, 5.1).
  OpenScene scene({{100, 60, 102, 140}});
  const auto sector = make_activity(
      "sector", "instances: [{name: s, x: 6, y: 5, radius: 1, std_dev: 0.2, angle: 3.14159, arclen: 1}]", scene.host);
  EXPECT_EQ(value_at(*sector, 0, {5.5, 8.5}), 0.0f);  // outside the ring
  EXPECT_EQ(value_at(*sector, 0, {4.9, 5.0}), 0.0f);  // behind the wall
  EXPECT_EQ(value_at(*sector, 0, {5.3, 5.0}), 1.0f);  // in front of it
  const auto blind = make_activity("sector",
                                   "{instances: [{name: s, x: 6, y: 5, radius: 1, std_dev: 0.2, "
                                   "angle: 3.14159, arclen: 1}], line_of_sight: no}",
                                   scene.host);
  EXPECT_EQ(value_at(*blind, 0, {4.9, 5.0}), 1.0f);
}

// ------------------------------------------------------------------ zone --

TEST_F(BuiltinOnHouseMap, ZoneReadsTheRobisDoorsFile) {
  const auto zone = make_preference(
      "{hard_regions: {file: prefs/prefs_doors.yaml}, "
      "soft_regions: {file: prefs/prefs_doors.yaml}}",
      host());
  const std::vector<std::string> ids = {"door_upright",   "door_downright", "door_middle", "door_down",
                                        "door left",      "door_upleft",    "aid_kit3",    "corridor",
                                        "emergency_exit", "aid_kit",        "aid_kit2",    "fire_alarm"};
  ASSERT_EQ(zone->preferences().size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(zone->preferences()[i].id, ids[i]);
    EXPECT_EQ(zone->preferences()[i].hard, i < 6) << ids[i];
  }
  const auto hard_only = make_preference("hard_regions: {file: prefs/prefs_doors.yaml}", host());
  EXPECT_EQ(hard_only->preferences().size(), 6u);
}

TEST_F(BuiltinOnHouseMap, ZoneHardRobisRegionsAreZeroInsideTheirRing) {
  const auto zone = make_preference("hard_regions: {file: prefs/prefs_doors.yaml}", host());
  // door_middle (6.15, 5.94), radius 0.25, std_dev 0.25: -0.25 < d < 0.75, a disc.
  const Point door{6.15, 5.94};
  EXPECT_EQ(value_at(*zone, 2, door), 0.0f);
  EXPECT_EQ(value_at(*zone, 2, polar(door, 0.7, 1.0)), 0.0f);
  EXPECT_EQ(value_at(*zone, 2, polar(door, 0.8, 1.0)), 1.0f);
  // "door left" (2.95, 5.90), radius 0.2, std_dev 0.25: d < 0.7.
  const Point left{2.95, 5.90};
  EXPECT_EQ(value_at(*zone, 4, polar(left, 0.65, -2.0)), 0.0f);
  EXPECT_EQ(value_at(*zone, 4, polar(left, 0.75, -2.0)), 1.0f);
}

TEST_F(BuiltinOnHouseMap, ZoneSoftRobisRegionsFollowTheReferenceFormula) {
  const auto zone = make_preference("soft_regions: {file: prefs/prefs_doors.yaml}", host());
  ASSERT_EQ(zone->preferences()[3].id, "aid_kit");
  ASSERT_EQ(zone->preferences()[1].id, "corridor");
  ASSERT_EQ(zone->preferences()[5].id, "fire_alarm");
  struct Case {
    std::size_t function;
    Point centre;
    double d;
    double expected;  // 1 - N(d; radius, std_dev) clipped to [0, 1], or 1 outside the ring
  };
  const Point aid_kit{8.27, 2.55}, corridor{8.37, 5.44}, fire_alarm{0.141, 7.94};
  const std::vector<Case> cases = {
      // aid_kit: radius 0.5, std_dev 0.35, ring d < 1.2
      {3, aid_kit, 0.0, 0.589148964},
      {3, aid_kit, 0.3, 0.031863041},
      {3, aid_kit, 0.5, 0.0},
      {3, aid_kit, 0.9, 0.406772691},
      {3, aid_kit, 1.1, 0.737762360},
      {3, aid_kit, 1.15, 0.796808461},
      {3, aid_kit, 1.25, 1.0},
      // corridor: radius 0.2, std_dev 0.2, ring d < 0.6 (the density exceeds 1 near d = 0.2)
      {1, corridor, 0.1, 0.0},
      {1, corridor, 0.45, 0.086754573},
      {1, corridor, 0.55, 0.568613406},
      {1, corridor, 0.65, 1.0},
      // fire_alarm: radius 0.8, std_dev 0.35, ring 0.1 < d < 1.5
      {5, fire_alarm, 0.05, 1.0},
      {5, fire_alarm, 0.3, 0.589148964},
      {5, fire_alarm, 0.55, 0.116813112},
      {5, fire_alarm, 1.4, 0.737762360},
  };
  for (const Case& k : cases) {
    EXPECT_NEAR(value_at(*zone, k.function, polar(k.centre, k.d, 0.3)), k.expected, kTol)
        << zone->preferences()[k.function].id << " at d = " << k.d;
  }
}

TEST(BuiltinZone, DiscsAndRingsAreHardInsideAndSoftWithEpsilon) {
  OpenScene scene;
  const auto zone = make_preference(
      "regions: ["
      "{name: pillar, kind: hard, shape: disc, x: 2, y: 2, radius: 0.5},"
      "{name: track, kind: hard, shape: ring, x: 7, y: 7, inner: 1, outer: 1.5},"
      "{name: rug, kind: soft, x: 2, y: 7, radius: 1, epsilon: 0.3}]",
      scene.host);
  ASSERT_EQ(zone->preferences().size(), 3u);
  EXPECT_TRUE(zone->preferences()[0].hard);
  EXPECT_TRUE(zone->preferences()[1].hard);
  EXPECT_FALSE(zone->preferences()[2].hard);
  EXPECT_EQ(value_at(*zone, 0, {2, 2}), 0.0f);
  EXPECT_EQ(value_at(*zone, 0, polar({2, 2}, 0.49, 2.0)), 0.0f);
  EXPECT_EQ(value_at(*zone, 0, polar({2, 2}, 0.51, 2.0)), 1.0f);
  EXPECT_EQ(value_at(*zone, 1, {7, 7}), 1.0f);
  EXPECT_EQ(value_at(*zone, 1, polar({7, 7}, 0.95, -1.0)), 1.0f);
  EXPECT_EQ(value_at(*zone, 1, polar({7, 7}, 1.05, -1.0)), 0.0f);
  EXPECT_EQ(value_at(*zone, 1, polar({7, 7}, 1.45, -1.0)), 0.0f);
  EXPECT_EQ(value_at(*zone, 1, polar({7, 7}, 1.55, -1.0)), 1.0f);
  EXPECT_NEAR(value_at(*zone, 2, {2.5, 7}), 0.7, kTol);
  EXPECT_EQ(value_at(*zone, 2, {3.5, 7}), 1.0f);
}

// A "U" open to the top: the notch x in (1, 2), y > 1 is outside.
constexpr const char* kUShape = "[0, 0, 3, 0, 3, 3, 2, 3, 2, 1, 1, 1, 1, 3, 0, 3]";
constexpr const char* kUShapeClockwise = "[[0, 3], [1, 3], [1, 1], [2, 1], [2, 3], [3, 3], [3, 0], [0, 0]]";

TEST(BuiltinZone, PolygonsIncludingConcaveOnesInEitherOrientation) {
  OpenScene scene;
  const auto zone =
      make_preference(std::string("regions: [") + "{name: u, kind: hard, shape: polygon, points: " + kUShape + "}," +
                          "{name: u_cw, kind: hard, shape: polygon, points: " + kUShapeClockwise + "}," +
                          "{name: tri, kind: soft, shape: polygon, points: [5, 5, 8, 5, 5, 8], "
                          "epsilon: 0.25}]",
                      scene.host);
  const std::vector<Point> points = {{0.5, 2.0}, {2.5, 2.5},  {1.5, 0.5}, {1.5, 2.0}, {1.5, 2.9},
                                     {3.5, 1.0}, {-0.5, 1.0}, {1.5, 3.5}, {2.9, 0.1}};
  const std::vector<float> expected = {0, 0, 0, 1, 1, 1, 1, 1, 0};
  const auto rows = evaluate(*zone, points, 0, 2);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(rows[0][i], expected[i]) << "u at (" << points[i][0] << ", " << points[i][1] << ")";
    EXPECT_EQ(rows[1][i], expected[i]) << "u_cw at (" << points[i][0] << ", " << points[i][1] << ")";
  }
  EXPECT_NEAR(value_at(*zone, 2, {5.5, 5.5}), 0.75, kTol);
  EXPECT_EQ(value_at(*zone, 2, {7, 7}), 1.0f);  // beyond the hypotenuse
  EXPECT_EQ(value_at(*zone, 2, {4.9, 6}), 1.0f);
}

TEST(BuiltinZone, SmoothProfileDipsWithTheDistanceToTheShape) {
  OpenScene scene;
  const auto zone = make_preference(std::string("regions: [") +
                                        "{name: disc, kind: soft, profile: smooth, x: 2, y: 2, radius: 0.5, "
                                        "epsilon: 0.4, std_dev: 0.5}," +
                                        "{name: ring, kind: soft, profile: smooth, shape: ring, x: 7, y: 7, "
                                        "inner: 1, outer: 2, epsilon: 0.4, std_dev: 0.5}," +
                                        "{name: u, kind: soft, profile: smooth, shape: polygon, points: " + kUShape +
                                        ", epsilon: 0.4, std_dev: 0.5}]",
                                    scene.host);
  const auto f = [](double s) { return 1.0 - 0.4 * std::exp(-s * s / (2 * 0.25)); };
  EXPECT_NEAR(value_at(*zone, 0, {2, 2}), 0.6, kTol);
  EXPECT_NEAR(value_at(*zone, 0, {2.3, 2}), 0.6, kTol);
  EXPECT_NEAR(value_at(*zone, 0, {3.0, 2}), f(0.5), kTol);
  EXPECT_NEAR(value_at(*zone, 0, {2, 0.5}), f(1.0), kTol);
  EXPECT_NEAR(value_at(*zone, 1, {7, 7}), f(1.0),
              kTol);                                          // the hole's centre, 1 from the inner edge
  EXPECT_NEAR(value_at(*zone, 1, {7, 8.5}), 0.6, kTol);       // inside the ring
  EXPECT_NEAR(value_at(*zone, 1, {7, 9.7}), f(0.7), 1e-5);    // 0.7 beyond the outer edge
  EXPECT_NEAR(value_at(*zone, 2, {0.5, 2}), 0.6, kTol);       // inside the U
  EXPECT_NEAR(value_at(*zone, 2, {1.5, 2}), f(0.5), kTol);    // in the notch, 0.5 from both arms
  EXPECT_NEAR(value_at(*zone, 2, {1.5, 1.2}), f(0.2), kTol);  // 0.2 above the notch's floor
  EXPECT_NEAR(value_at(*zone, 2, {4.0, 4.0}), f(std::sqrt(2.0)),
              kTol);  // nearest the corner (3, 3)
}

TEST(BuiltinZone, ReferenceProfileOfAGeneralDiscEqualsTheRobisRecord) {
  OpenScene scene;
  const auto zone = make_preference(
      "{soft_regions: [{name: robis_soft, x: 5, y: 5, radius: 0.5, std_dev: 0.35}],"
      " hard_regions: [{name: robis_hard, x: 5, y: 5, radius: 0.5, std_dev: 0.35}],"
      " regions: [{name: soft, kind: soft, profile: reference, x: 5, y: 5, radius: 0.5, std_dev: "
      "0.35},"
      "           {name: hard, kind: hard, profile: reference, x: 5, y: 5, radius: 0.5, std_dev: "
      "0.35}]}",
      scene.host);
  ASSERT_EQ(zone->preferences().size(), 4u);
  EXPECT_EQ(zone->preferences()[0].id, "robis_hard");  // hard_regions come first
  Rng rng(5);
  std::vector<Point> points;
  for (int i = 0; i < 2000; ++i) points.push_back(polar({5, 5}, rng.uniform(0, 1.5), rng.uniform(-4, 4)));
  const auto rows = evaluate(*zone, points, 0, 4);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(rows[0][i], rows[3][i]);
    ASSERT_EQ(rows[1][i], rows[2][i]);
  }
  EXPECT_NEAR(value_at(*zone, 2, polar({5, 5}, 0.9, 1.0)), 0.406772691, kTol);
}

TEST(BuiltinZone, SoftValuesStayWithinOneMinusEpsilonAndOne) {
  OpenScene scene;
  const auto zone =
      make_preference(std::string("regions: [") + "{name: e, kind: soft, x: 5, y: 5, radius: 2, epsilon: 0.35}," +
                          "{name: s, kind: soft, profile: smooth, shape: polygon, points: " + kUShape +
                          ", epsilon: 0.35, std_dev: 1.5}," +
                          "{name: z, kind: soft, shape: ring, x: 5, y: 5, inner: 1, outer: 3, "
                          "epsilon: 0}," +
                          "{name: h, kind: hard, shape: polygon, points: " + kUShape + "}]",
                      scene.host);
  Rng rng(9);
  std::vector<Point> points;
  for (int i = 0; i < 4000; ++i) points.push_back({rng.uniform(-1, 10), rng.uniform(-1, 10)});
  const auto rows = evaluate(*zone, points, 0, 4);
  std::size_t dipped[2] = {0, 0};
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < 2; ++j) {
      ASSERT_GE(rows[j][i], 0.65f - 1e-6f);
      ASSERT_LE(rows[j][i], 1.0f);
      dipped[j] += rows[j][i] < 1.0f;
    }
    ASSERT_EQ(rows[2][i], 1.0f);  // epsilon 0: neutral everywhere
    ASSERT_TRUE(rows[3][i] == 0.0f || rows[3][i] == 1.0f);
  }
  EXPECT_GT(dipped[0], 100u);
  EXPECT_GT(dipped[1], 1000u);
}

TEST(BuiltinZone, UsesTheFirstTwoCoordinatesOfHigherDimensionalSpaces) {
  BoxSpace space(3);
  PluginHost host(&space, std::filesystem::temp_directory_path());
  const auto zone = make_preference("regions: [{name: d, kind: hard, x: 2, y: 2, radius: 1}]", host);
  const std::vector<double> configs = {2.0, 2.5, 9.0, 5.0, 5.0, 2.0};
  float out[2];
  zone->evaluate(configs, 3, 0, 1, out, 2);
  EXPECT_EQ(out[0], 0.0f);
  EXPECT_EQ(out[1], 1.0f);
}

// ------------------------------------------------------------ validation --

TEST(BuiltinPluginOptions, RingRefusesBadOptionsNamingPluginOptionAndRecord) {
  OpenScene scene;
  const auto ring = [&](const std::string& yaml) { return [&, yaml] { make_activity("ring", yaml, scene.host); }; };
  // Refused by the host from the declarations.
  expect_error(ring("{}"), {"plugin 'ring'", "option 'instances'", "missing"});
  expect_error(ring("instances: [{name: a, y: 1}]"), {"plugin 'ring'", "record 0 (a)", "field 'x'", "missing"});
  expect_error(ring("instances: [{name: a, x: 1, y: 1, radius: -1}]"),
               {"plugin 'ring'", "record 0 (a)", "field 'radius'", "outside"});
  expect_error(ring("instances: [{name: a, x: 1, y: 1, colour: red}]"),
               {"plugin 'ring'", "record 0 (a)", "unknown field 'colour'"});
  expect_error(ring("{instances: [], profile: flat}"), {"plugin 'ring'", "option 'profile'", "reference|gaussian"});
  expect_error(ring("{instances: [], line_of_sight: maybe}"), {"plugin 'ring'", "option 'line_of_sight'"});
  // Refused by the plugin's own checks in create().
  expect_error(ring("instances: [{name: a, x: 1, y: 1}, {name: b, x: 1, y: 1, std_dev: 0}]"),
               {"plugin 'ring'", "instance 'test'", "option 'instances'", "record 1 (b)", "field 'std_dev'", "> 0"});
  expect_error(ring("instances: [{name: '', x: 1, y: 1}]"),
               {"plugin 'ring'", "option 'instances'", "record 0", "field 'name'", "empty"});
  expect_error(ring("instances: [{name: a, x: 1, y: 1}, {name: a, x: 2, y: 2}]"),
               {"plugin 'ring'", "option 'instances'", "record 1 (a)", "already used by record 0"});
}

TEST(BuiltinPluginOptions, SectorRefusesBadOptionsNamingPluginOptionAndRecord) {
  OpenScene scene;
  const auto sector = [&](const std::string& yaml) { return [&, yaml] { make_activity("sector", yaml, scene.host); }; };
  expect_error(sector("instances: [{name: a, x: 1, y: 1, arclen: 0}]"),
               {"plugin 'sector'", "option 'instances'", "record 0 (a)", "field 'arclen'", "(0, 2 pi]"});
  expect_error(sector("instances: [{name: a, x: 1, y: 1, arclen: 7}]"),
               {"plugin 'sector'", "record 0 (a)", "field 'arclen'", "outside"});
  expect_error(sector("instances: [{name: a, x: 1, y: 1, angle: 45}]"),
               {"plugin 'sector'", "record 0 (a)", "field 'angle'", "outside"});
  expect_error(sector("instances: [{name: a, x: 1, y: 1, std_dev: 0}]"),
               {"plugin 'sector'", "record 0 (a)", "field 'std_dev'", "> 0"});
}

TEST(BuiltinPluginOptions, ZoneRefusesBadRegionsNamingPluginOptionAndRegion) {
  OpenScene scene;
  const auto zone = [&](const std::string& regions) {
    return [&, regions] { make_preference("regions: [" + regions + "]", scene.host); };
  };
  const auto expect_region_error = [&](const std::string& region, std::initializer_list<const char*> more) {
    SCOPED_TRACE(region);
    std::vector<const char*> all = {"plugin 'zone'", "option 'regions'", "record 0 (r)"};
    all.insert(all.end(), more.begin(), more.end());
    try {
      make_preference("regions: [" + region + "]", scene.host);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      const std::string msg = e.what();
      for (const char* f : all) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
      expect_plugin_named_once(msg);
    }
  };
  expect_region_error("{name: r, kind: medium, radius: 1}", {"field 'kind'", "hard or soft", "'medium'"});
  expect_region_error("{name: r, kind: hard, shape: star, radius: 1}", {"field 'shape'", "'star'"});
  expect_region_error("{name: r, kind: soft, profile: steep, radius: 1}", {"field 'profile'", "'steep'"});
  expect_region_error("{name: r, kind: hard, shape: polygon, points: [0, 0, 1, 0]}",
                      {"field 'points'", "at least 3 vertices", "got 2"});
  expect_region_error("{name: r, kind: hard, shape: polygon, points: [0, 0, 1, 0, 1]}", {"field 'points'", "pairs"});
  expect_region_error("{name: r, kind: hard, shape: polygon, points: [0, 0, 1, 1, 2, 2]}",
                      {"field 'points'", "zero area"});
  expect_region_error("{name: r, kind: hard, shape: ring, inner: 2, outer: 2}", {"inner < outer"});
  expect_region_error("{name: r, kind: hard, shape: ring, inner: 3, outer: 2}", {"inner < outer"});
  expect_region_error("{name: r, kind: hard, shape: disc}", {"field 'radius'", "radius > 0"});
  expect_region_error("{name: r, kind: hard, profile: smooth, radius: 1, std_dev: 1}",
                      {"field 'profile'", "'smooth'", "soft"});
  expect_region_error("{name: r, kind: soft, profile: reference, shape: ring, inner: 1, outer: 2, std_dev: 1}",
                      {"field 'profile'", "discs only"});
  expect_region_error("{name: r, kind: soft, profile: smooth, radius: 1}", {"field 'std_dev'", "> 0", "'smooth'"});
  expect_region_error("{name: r, kind: soft, profile: reference, radius: 1}", {"field 'std_dev'", "'reference'"});
  expect_region_error("{name: r, kind: hard, radius: 1, points: [0, 0, 1, 0, 1, 1]}",
                      {"field 'points'", "only polygons"});
  expect_region_error("{name: r, kind: soft, radius: 1, epsilon: 1.5}", {"field 'epsilon'", "outside"});
  expect_region_error("{name: r, radius: 1}", {"field 'kind'", "missing"});
  expect_error(zone("{name: '', kind: hard, radius: 1}"), {"plugin 'zone'", "record 0", "field 'name'", "empty"});
  // ROB-IS records and names across options.
  expect_error([&] { make_preference("hard_regions: [{name: a, x: 1, y: 1, radius: 0.2, std_dev: 0}]", scene.host); },
               {"plugin 'zone'", "option 'hard_regions'", "record 0 (a)", "field 'std_dev'", "> 0"});
  expect_error([&] { make_preference("soft_regions: [{name: a, x: 1, y: 1, radius: 0.2}]", scene.host); },
               {"plugin 'zone'", "option 'soft_regions'", "record 0 (a)", "field 'std_dev'", "missing"});
  expect_error(
      [&] {
        make_preference(
            "{hard_regions: [{name: a, x: 1, y: 1, radius: 0.2, std_dev: 0.2}],"
            " regions: [{name: a, kind: soft, radius: 1}]}",
            scene.host);
      },
      {"plugin 'zone'", "option 'regions'", "record 0 (a)", "already used by hard_regions record 0"});
}

TEST(BuiltinPluginOptions, RingAndZoneCheckTheConfigurationSpace) {
  BoxSpace space3(3), space2(2), space1(1);
  PluginHost host3(&space3, "."), host2(&space2, "."), host1(&space1, ".");
  const std::string one = "instances: [{name: a, x: 1, y: 1}]";
  expect_error([&] { make_activity("ring", one, host3); }, {"plugin 'ring'", "2-D", "dimension 3"});
  expect_error([&] { make_activity("sector", one, host3); }, {"plugin 'sector'", "2-D", "dimension 3"});
  // A 2-D space without a map has no line-of-sight layer.
  expect_error([&] { make_activity("ring", one, host2); }, {"plugin 'ring'", "option 'line_of_sight'", "false"});
  const auto blind = make_activity("ring", "{" + one + ", line_of_sight: false}", host2);
  EXPECT_EQ(value_at(*blind, 0, {2.0, 1.0}), 1.0f);
  expect_error([&] { make_preference("regions: [{name: d, kind: hard, radius: 1}]", host1); },
               {"plugin 'zone'", "dimension >= 2", "dimension 1"});
}

TEST(BuiltinPluginOptions, EveryOptionIsDeclaredWithTypeDefaultAndHelp) {
  for (const PluginTemplateRef& ref :
       {activity_template("ring"), activity_template("sector"), preference_template("zone")}) {
    SCOPED_TRACE(ref.name());
    EXPECT_FALSE(ref.description().empty());
    EXPECT_EQ(ref.flags() & TAWS_FLAG_SERIAL, 0u);  // evaluation is thread-safe
    ASSERT_GT(ref.option_count(), 0u);
    for (std::uint32_t i = 0; i < ref.option_count(); ++i) {
      const taws_option_decl& d = ref.options()[i];
      EXPECT_EQ(d.struct_size, sizeof(taws_option_decl));
      ASSERT_NE(d.help, nullptr) << d.name;
      EXPECT_GT(std::string(d.help).size(), 10u) << d.name;
      EXPECT_FALSE(describe_option(d).empty());
      for (std::uint32_t f = 0; f < d.field_count; ++f) {
        EXPECT_NE(d.fields[f].help, nullptr) << d.name << "." << d.fields[f].name;
        if (d.fields[f].type == TAWS_OPTION_REAL) {
          EXPECT_LT(d.fields[f].min_value, d.fields[f].max_value) << d.name << "." << d.fields[f].name;
        }
      }
    }
  }
}

// ------------------------------------------------------------- boundary --

TEST(BuiltinPluginBoundary, EntryPointsRefuseAnotherAbiVersionWithAMessage) {
  for (const char* module : {"ring", "zone"}) {  // ring and sector are one library
    SCOPED_TRACE(module);
    void* handle = ::dlopen(plugin_file(module).c_str(), RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(handle, nullptr) << ::dlerror();
    const auto entry = reinterpret_cast<taws_plugin_entry_fn>(::dlsym(handle, TAWS_PLUGIN_ENTRY_SYMBOL));
    ASSERT_NE(entry, nullptr);
    PluginError error;
    taws_plugin_query query{sizeof(taws_plugin_query), TAWS_ABI_VERSION + 1, PluginHost::api(), error.handle()};
    const taws_plugin_library* library = nullptr;
    EXPECT_EQ(entry(&query, &library), TAWS_STATUS_ABI_MISMATCH);
    EXPECT_EQ(library, nullptr);
    EXPECT_NE(error.message().find("ABI version 1"), std::string::npos) << error.message();
    query.host_abi_version = TAWS_ABI_VERSION;
    ASSERT_EQ(entry(&query, &library), TAWS_STATUS_OK);
    EXPECT_EQ(library->abi_version, TAWS_ABI_VERSION);
    EXPECT_EQ(std::string(library->name), std::string("taws-builtin-") + module);
    ::dlclose(handle);
  }
}

// Malformed calls made straight through the C table come back as a status and
// a message, never as an exception or a crash.
TEST(BuiltinPluginBoundary, MalformedCallsReturnAStatusAndAMessage) {
  OpenScene scene;
  const PluginTemplateRef ref = activity_template("ring");
  const auto* t = static_cast<const taws_activity_template*>(ref.table);
  const PluginOptions options = PluginOptions::parse(
      ref.options(), ref.option_count(), test::yaml_value("instances: [{name: a, x: 1, y: 1}]"), "ring", "test", ".");
  PluginError error;
  const taws_create_args args{sizeof(taws_create_args), PluginHost::api(), scene.host.handle(),
                              options.handle(),         "direct",          error.handle()};
  void* instance = nullptr;
  ASSERT_EQ(t->create(&args, &instance), TAWS_STATUS_OK) << error.message();
  ASSERT_NE(instance, nullptr);
  EXPECT_EQ(t->create(nullptr, &instance), TAWS_STATUS_INVALID_ARGUMENT);

  const double xs[2] = {1.0, 2.0}, ys[2] = {2.0, 1.0};
  const double* axes[2] = {xs, ys};
  const taws_batch batch{sizeof(taws_batch), 2, 2, axes};
  const taws_batch flat{sizeof(taws_batch), 1, 2, axes};
  float out[4] = {};
  taws_evaluate_args ea{sizeof(taws_evaluate_args), instance, &batch, 0, 1, out, 2, error.handle()};
  EXPECT_EQ(t->evaluate(&ea), TAWS_STATUS_OK);
  EXPECT_EQ(out[0], 1.0f);  // d = 1, a clear line
  EXPECT_EQ(out[1], 1.0f);

  ea.first = 1;  // the instance has one activity
  EXPECT_EQ(t->evaluate(&ea), TAWS_STATUS_INVALID_ARGUMENT);
  EXPECT_NE(error.message().find("functions 1 .. 2 of 1"), std::string::npos) << error.message();
  // The plugin's own message does not name the plugin: the host prefixes it
  // (called through the host, below).
  EXPECT_EQ(error.message().find("plugin 'ring'"), std::string::npos) << error.message();
  {
    const auto hosted = make_activity("ring", "instances: [{name: a, x: 1, y: 1}]", scene.host);
    const std::vector<double> configs = {1.0, 2.0};
    float one[1] = {};
    expect_error([&] { hosted->evaluate(configs, 2, 1, 1, one, 1); },
                 {"plugin 'ring'", "instance 'test'", "functions 1 .. 2 of 1"});
  }
  ea.first = 0;
  ea.batch = &flat;
  EXPECT_EQ(t->evaluate(&ea), TAWS_STATUS_INVALID_ARGUMENT);
  EXPECT_NE(error.message().find("dimension 1"), std::string::npos) << error.message();
  ea.batch = nullptr;
  EXPECT_EQ(t->evaluate(&ea), TAWS_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(t->evaluate(nullptr), TAWS_STATUS_INVALID_ARGUMENT);

  taws_activity_info info{};
  info.struct_size = sizeof info;
  EXPECT_EQ(t->activity_info(instance, 3, &info, error.handle()), TAWS_STATUS_INVALID_ARGUMENT);
  EXPECT_NE(error.message().find("out of range"), std::string::npos) << error.message();
  ASSERT_EQ(t->activity_info(instance, 0, &info, error.handle()), TAWS_STATUS_OK);
  EXPECT_STREQ(info.name, "inspect a");
  EXPECT_EQ(info.duration, 5.0);
  ASSERT_NE(info.anchor, nullptr);  // the item's centre
  EXPECT_EQ(info.anchor[0], 1.0);
  EXPECT_EQ(info.anchor[1], 1.0);
  // An older, shorter info struct gets only the fields it has.
  taws_activity_info old{};
  old.struct_size = offsetof(taws_activity_info, name);
  ASSERT_EQ(t->activity_info(instance, 0, &old, error.handle()), TAWS_STATUS_OK);
  EXPECT_STREQ(old.id, "a");
  EXPECT_EQ(old.name, nullptr);
  EXPECT_EQ(old.duration, 0.0);
  t->destroy(instance);
}

}  // namespace
}  // namespace taws
