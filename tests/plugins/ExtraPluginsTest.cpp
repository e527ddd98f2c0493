// The grid_layer, rcll_machine and planar_arm built-in plugins, loaded from
// their shared modules through the host exactly as a scenario would load them.
// The planar arm is re-checked by the test's own forward kinematics and
// geometry, written independently of the plugin's.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Error.h"
#include "taws/core/Random.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace taws {
namespace {

using test::error_of;

constexpr double kPi = std::numbers::pi;

std::filesystem::path plugin_dir() {
  return std::filesystem::path(TAWS_BINARY_DIR) / "plugins";
}

PluginRegistry& registry() {
  static PluginRegistry r(PluginSearchOptions{{plugin_dir()}, false, false});
  return r;
}

PluginTemplateRef find(PluginKind kind, const std::string& name, const std::string& library) {
  return registry().find(kind, name, plugin_dir() / (library + ".so"));
}

// How often `what` occurs in `text`: the host's prefix names the instance, the
// plugin's own message does not name it again.
std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Evaluates function `fn` of a scoring plugin at 2-D points.
std::vector<float> evaluate(const ScoringPlugin& p, const std::vector<std::array<double, 2>>& points, std::size_t fn) {
  std::vector<double> configs;
  for (const auto& q : points) configs.insert(configs.end(), q.begin(), q.end());
  std::vector<float> out(points.size());
  p.evaluate(configs, 2, fn, 1, out.data(), points.size());
  return out;
}

float evaluate_at(const ScoringPlugin& p, double x, double y, std::size_t fn = 0) {
  return evaluate(p, {{x, y}}, fn)[0];
}

// Several threads evaluating one instance at once get what one thread gets.
void expect_thread_safe(const ScoringPlugin& p, double x0, double x1, double y0, double y1) {
  constexpr std::size_t kThreads = 4, kBatch = 1500;
  const std::size_t fns = p.function_count();
  std::vector<std::vector<double>> batches(kThreads);
  Rng rng(17);
  for (auto& b : batches)
    for (std::size_t i = 0; i < kBatch; ++i) {
      b.push_back(rng.uniform(x0, x1));
      b.push_back(rng.uniform(y0, y1));
    }
  std::vector<std::vector<float>> serial(kThreads, std::vector<float>(fns * kBatch));
  for (std::size_t t = 0; t < kThreads; ++t) p.evaluate(batches[t], 2, 0, fns, serial[t].data(), kBatch);
  std::vector<std::vector<float>> parallel(kThreads, std::vector<float>(fns * kBatch));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 20; ++rep) p.evaluate(batches[t], 2, 0, fns, parallel[t].data(), kBatch);
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t t = 0; t < kThreads; ++t) EXPECT_EQ(parallel[t], serial[t]);
}

// ====================================================================
// grid_layer
// ====================================================================

// A 4 x 3 layer (raw mode: pixel p reads as occupancy p / 100), 0.5 m cells,
// origin (1, 2) turned by a quarter turn. Cell (i, j), j = 0 the bottom row:
//   j = 2:  0  10  20  30
//   j = 1: 40  50  60  70
//   j = 0: 80  90 100   ?   (? = 255: unknown)
constexpr double kLayerRes = 0.5, kLayerX = 1.0, kLayerY = 2.0, kLayerYaw = kPi / 2;

// World point at (u, v) cells in the layer's frame (u along its x axis).
std::array<double, 2> layer_point(double u, double v, double yaw = kLayerYaw, double ox = kLayerX, double oy = kLayerY,
                                  double res = kLayerRes) {
  const double lx = u * res, ly = v * res;
  return {ox + std::cos(yaw) * lx - std::sin(yaw) * ly, oy + std::sin(yaw) * lx + std::cos(yaw) * ly};
}

class GridLayerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_pgm(dir_ / "layer.pgm", 4, 3, {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 255});
    test::write_text(dir_ / "layer.yaml",
                     "image: layer.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 1.5707963267948966]\nmode: raw\n"
                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    // A trinary layer (map_saver colours): free, occupied, unknown (205), free.
    test::write_pgm(dir_ / "tri.pgm", 2, 2, {254, 0, 205, 254});
    test::write_text(dir_ / "tri.yaml",
                     "image: tri.pgm\nresolution: 1.0\norigin: [-1.0, -1.0, 0.0]\nmode: trinary\nnegate: 0\n"
                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    // The robot's map: 5 m x 5 m at 0.05 m, its own origin; unrelated to the layer's cells.
    scene_ = std::make_unique<GridCollisionChecker>(test::make_grid(100, 100, 0.05, {}, Pose2{-2.5, -0.5, 0.0}));
    host_ = std::make_unique<PluginHost>(scene_.get(), dir_.path());
  }

  std::unique_ptr<PreferencePlugin> preference(const std::string& yaml, const std::string& instance = "layer") {
    return std::make_unique<PreferencePlugin>(find(PluginKind::preference, "grid_preference", "taws_grid_layer"),
                                              instance, test::yaml_value(yaml), *host_, "test");
  }
  std::unique_ptr<ActivityPlugin> activity(const std::string& yaml, const std::string& instance = "layer") {
    return std::make_unique<ActivityPlugin>(find(PluginKind::activity, "grid_activity", "taws_grid_layer"), instance,
                                            test::yaml_value(yaml), *host_, "test");
  }

  test::TempDir dir_;
  std::unique_ptr<GridCollisionChecker> scene_;
  std::unique_ptr<PluginHost> host_;
};

TEST_F(GridLayerTest, ActivityReadsTheCellHoldingThePointInTheLayersOwnFrame) {
  const auto a = activity("{map: layer.yaml, name: dock, activity_name: charge at dock, duration: 12}");
  ASSERT_EQ(a->activities().size(), 1u);
  EXPECT_EQ(a->activities()[0].id, "dock");
  EXPECT_EQ(a->activities()[0].name, "charge at dock");
  EXPECT_DOUBLE_EQ(a->activities()[0].duration, 12.0);

  // Hand-computed: cell (1, 0) has its centre at layer (0.75, 0.25) m, which
  // the quarter turn puts at world (1 - 0.25, 2 + 0.75).
  EXPECT_NEAR(evaluate_at(*a, 0.75, 2.75), 0.9f, 1e-6);
  // Cell (2, 2): layer (1.25, 1.25) -> world (-0.25, 3.25).
  EXPECT_NEAR(evaluate_at(*a, -0.25, 3.25), 0.2f, 1e-6);
  // Every cell, sampled near its corners (nearest cell, not interpolation).
  const float expected[3][4] = {{0.8f, 0.9f, 1.0f, -1.0f}, {0.4f, 0.5f, 0.6f, 0.7f}, {0.0f, 0.1f, 0.2f, 0.3f}};
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      for (const auto& [du, dv] : {std::pair{0.02, 0.02}, {0.98, 0.02}, {0.02, 0.98}, {0.98, 0.98}, {0.5, 0.5}}) {
        const auto p = layer_point(i + du, j + dv);
        const float want = expected[j][i] < 0 ? 0.0f : expected[j][i];  // unknown -> option unknown (0)
        EXPECT_NEAR(evaluate_at(*a, p[0], p[1]), want, 1e-6) << "cell " << i << "," << j;
      }
    }
  }
}

TEST_F(GridLayerTest, ActivityIsZeroOutsideTheImageAndInvertsOnRequest) {
  const auto a = activity("{map: layer.yaml, invert: true, unknown: 0.3}");
  EXPECT_EQ(a->activities()[0].id, "layer");  // defaults to the instance name
  EXPECT_EQ(a->activities()[0].name, "layer");
  const auto p10 = layer_point(1.5, 0.5);  // value 0.9
  EXPECT_NEAR(evaluate_at(*a, p10[0], p10[1]), 0.1f, 1e-6);
  const auto p22 = layer_point(2.5, 2.5);  // value 0.2
  EXPECT_NEAR(evaluate_at(*a, p22[0], p22[1]), 0.8f, 1e-6);
  const auto unknown = layer_point(3.5, 0.5);
  EXPECT_NEAR(evaluate_at(*a, unknown[0], unknown[1]), 0.3f, 1e-6);
  // Just outside every edge of the image (still inside the robot's map).
  for (const auto& [u, v] : {std::pair{-0.05, 1.5}, {4.05, 1.5}, {2.0, -0.05}, {2.0, 3.05}}) {
    const auto p = layer_point(u, v);
    EXPECT_EQ(evaluate_at(*a, p[0], p[1]), 0.0f) << u << "," << v;
  }
}

TEST_F(GridLayerTest, CostModeDipsByTheValueDownToTheFloor) {
  const auto p = preference("{map: layer.yaml}");
  ASSERT_EQ(p->preferences().size(), 1u);
  EXPECT_FALSE(p->preferences()[0].hard);
  EXPECT_EQ(p->preferences()[0].id, "layer");
  const auto c10 = layer_point(1.5, 0.5), c22 = layer_point(2.5, 2.5), c00 = layer_point(0.5, 2.5);
  EXPECT_NEAR(evaluate_at(*p, c10[0], c10[1]), 0.1f, 1e-6);  // 1 - 0.9
  EXPECT_NEAR(evaluate_at(*p, c22[0], c22[1]), 0.8f, 1e-6);  // 1 - 0.2
  EXPECT_NEAR(evaluate_at(*p, c00[0], c00[1]), 1.0f, 1e-6);  // white: neutral

  const auto floored = preference("{map: layer.yaml, floor: 0.5, name: noise}");
  EXPECT_EQ(floored->preferences()[0].id, "noise");
  EXPECT_NEAR(evaluate_at(*floored, c10[0], c10[1]), 0.55f, 1e-6);  // 1 - 0.9 * 0.5
  const auto c20 = layer_point(2.5, 0.5);                           // value 1
  EXPECT_NEAR(evaluate_at(*floored, c20[0], c20[1]), 0.5f, 1e-6);
}

TEST_F(GridLayerTest, ThresholdModeForbidsCellsAtOrAboveTheThreshold) {
  const auto p = preference("{map: layer.yaml, kind: hard, mode: threshold, threshold: 0.5}");
  EXPECT_TRUE(p->preferences()[0].hard);
  const float expected[3][4] = {{0, 0, 0, 1}, {1, 0, 0, 0}, {1, 1, 1, 1}};  // unknown (3, 0) -> 1
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      const auto c = layer_point(i + 0.5, j + 0.5);
      EXPECT_EQ(evaluate_at(*p, c[0], c[1]), expected[j][i]) << "cell " << i << "," << j;
    }
  }
  const auto strict = preference("{map: layer.yaml, kind: hard, mode: threshold, threshold: 0.5, unknown: 0}");
  const auto unknown = layer_point(3.5, 0.5);
  EXPECT_EQ(evaluate_at(*strict, unknown[0], unknown[1]), 0.0f);
}

TEST_F(GridLayerTest, UnknownAndOutsideCellsTakeTheirOptions) {
  const auto p = preference("{map: layer.yaml, unknown: 0.25, outside: 0.75}");
  const auto unknown = layer_point(3.5, 0.5), outside = layer_point(-1.0, 1.0);
  EXPECT_NEAR(evaluate_at(*p, unknown[0], unknown[1]), 0.25f, 1e-6);
  EXPECT_NEAR(evaluate_at(*p, outside[0], outside[1]), 0.75f, 1e-6);
  const auto neutral = preference("{map: layer.yaml}");
  EXPECT_EQ(evaluate_at(*neutral, unknown[0], unknown[1]), 1.0f);
  EXPECT_EQ(evaluate_at(*neutral, outside[0], outside[1]), 1.0f);

  // A trinary image: 205 is unknown, 254 free, 0 occupied. Origin (-1, -1), 1 m cells.
  const auto tri = preference("{map: tri.yaml, unknown: 0.5}");
  EXPECT_EQ(evaluate_at(*tri, -0.5, -0.5), 0.5f);  // bottom-left: 205
  EXPECT_EQ(evaluate_at(*tri, 0.5, -0.5), 1.0f);   // bottom-right: free
  EXPECT_EQ(evaluate_at(*tri, 0.5, 0.5), 0.0f);    // top-right: occupied
  EXPECT_EQ(evaluate_at(*tri, -0.5, 0.5), 1.0f);   // top-left: free
}

TEST_F(GridLayerTest, LookUpUsesTheLayersYawAndResolutionNotTheRobotMaps) {
  // The same image with another origin, a non-right yaw and 0.3 m cells.
  const double yaw = 0.6, ox = 0.2, oy = 0.1, res = 0.3;
  test::write_text(dir_ / "turned.yaml",
                   "image: layer.pgm\nresolution: 0.3\norigin: [0.2, 0.1, 0.6]\nmode: raw\nnegate: 0\n"
                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const auto a = activity("{map: turned.yaml}");
  const float expected[3][4] = {{0.8f, 0.9f, 1.0f, 0.0f}, {0.4f, 0.5f, 0.6f, 0.7f}, {0.0f, 0.1f, 0.2f, 0.3f}};
  Rng rng(7);
  std::vector<std::array<double, 2>> points;
  std::vector<float> want;
  for (int n = 0; n < 2000; ++n) {
    const double u = rng.uniform(-0.5, 4.5), v = rng.uniform(-0.5, 3.5);
    // Keep clear of cell borders by 1e-6 cells: the expected cell is unambiguous.
    if (std::abs(u - std::round(u)) < 1e-6 || std::abs(v - std::round(v)) < 1e-6) continue;
    points.push_back(layer_point(u, v, yaw, ox, oy, res));
    const bool inside = u >= 0 && v >= 0 && u < 4 && v < 3;
    want.push_back(inside ? expected[int(v)][int(u)] : 0.0f);
  }
  const std::vector<float> got = evaluate(*a, points, 0);  // one batch
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(got[i], want[i], 1e-6) << points[i][0] << "," << points[i][1];
  }
}

TEST_F(GridLayerTest, EvaluationIsThreadSafe) {
  const auto a = activity("{map: layer.yaml}");
  const auto p = preference("{map: layer.yaml, floor: 0.3}");
  for (const ScoringPlugin* s :
       {static_cast<const ScoringPlugin*>(a.get()), static_cast<const ScoringPlugin*>(p.get())}) {
    expect_thread_safe(*s, -1.0, 1.5, 1.5, 4.5);
  }
}

TEST_F(GridLayerTest, RefusesContradictoryOrMissingOptionsNamingTheField) {
  EXPECT_NE(error_of([&] { preference("{kind: soft}"); }).find("'map'"), std::string::npos);
  EXPECT_NE(error_of([&] { preference("{map: nowhere.yaml}"); }).find("not found"), std::string::npos);
  const std::string mode = error_of([&] { preference("{map: layer.yaml, kind: hard}"); });
  EXPECT_NE(mode.find("'mode'"), std::string::npos) << mode;
  EXPECT_NE(mode.find("'layer'"), std::string::npos) << mode;  // the instance
  EXPECT_EQ(occurrences(mode, "'layer'"), 1u) << mode;
  const std::string unknown =
      error_of([&] { preference("{map: layer.yaml, kind: hard, mode: threshold, unknown: 0.5}"); });
  EXPECT_NE(unknown.find("'unknown'"), std::string::npos) << unknown;
  const std::string floor = error_of([&] { preference("{map: layer.yaml, kind: hard, mode: threshold, floor: 0.2}"); });
  EXPECT_NE(floor.find("'floor'"), std::string::npos) << floor;
  EXPECT_NE(error_of([&] { preference("{map: layer.yaml, mode: gradient}"); }).find("cost|threshold"),
            std::string::npos);
  EXPECT_NE(error_of([&] { preference("{map: layer.yaml, floor: 1.5}"); }).find("'floor'"), std::string::npos);
  EXPECT_NE(error_of([&] { activity("{map: layer.yaml, duration: -1}"); }).find("'duration'"), std::string::npos);
  // A file that is not a map.
  test::write_text(dir_ / "broken.yaml", "image: missing.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n");
  EXPECT_FALSE(error_of([&] { activity("{map: broken.yaml}"); }).empty());
}

// ====================================================================
// rcll_machine
// ====================================================================

class RcllMachineTest : public ::testing::Test {
 protected:
  // 20 m x 10 m, 0.05 m cells. A wall segment at y in [5.40, 5.45), x in
  // [14.95, 15.05) hides machine M3's output side from further away.
  void SetUp() override { make_scene({{299, 108, 301, 109}}); }

  void make_scene(const std::vector<test::CellRect>& occupied) {
    host_.reset();
    scene_ = std::make_unique<GridCollisionChecker>(test::make_grid(400, 200, 0.05, occupied));
    host_ = std::make_unique<PluginHost>(scene_.get(), dir_.path());
  }

  std::unique_ptr<ActivityPlugin> machines(const std::string& yaml, const PluginHost* host = nullptr) {
    return std::make_unique<ActivityPlugin>(find(PluginKind::activity, "rcll_machine", "taws_rcll_machine"), "field",
                                            test::yaml_value(yaml), host ? *host : *host_, "test");
  }

  // omega of activity `fn` at (x, y).
  static float at(const ActivityPlugin& a, std::size_t fn, double x, double y) { return evaluate_at(a, x, y, fn); }

  test::TempDir dir_;
  std::unique_ptr<GridCollisionChecker> scene_;
  std::unique_ptr<PluginHost> host_;
};

constexpr const char* kThreeMachines =
    "{machines: [{name: M1, x: 5, y: 5}, {name: M2, x: 10, y: 5, yaw: 1.5707963267948966},"
    " {name: M3, x: 15, y: 5, input: -y, type: CS}]}";

TEST_F(RcllMachineTest, EachMachineGivesPutAtInputAndPickAtOutput) {
  const auto a = machines(std::string(kThreeMachines).insert(1, "put_duration: 5, pick_duration: 7, "));
  ASSERT_EQ(a->activities().size(), 6u);
  const char* ids[] = {"M1.input", "M1.output", "M2.input", "M2.output", "M3.input", "M3.output"};
  const char* names[] = {"put M1 input",   "pick M1 output", "put M2 input",
                         "pick M2 output", "put M3 input",   "pick M3 output"};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(a->activities()[i].id, ids[i]);
    EXPECT_EQ(a->activities()[i].name, names[i]);
    EXPECT_DOUBLE_EQ(a->activities()[i].duration, i % 2 ? 7.0 : 5.0);
  }
  const auto defaults = machines("{machines: [{name: M1, x: 5, y: 5}]}");
  EXPECT_DOUBLE_EQ(defaults->activities()[0].duration, 8.0);
  EXPECT_DOUBLE_EQ(defaults->activities()[1].duration, 8.0);
}

TEST_F(RcllMachineTest, AreaInFrontOfTheSidesAtYawZero) {
  const auto a = machines(kThreeMachines);
  // M1 at (5, 5), yaw 0: input (+y) face at y = 5.175, output face at y = 4.825.
  const double face = 5.175;
  EXPECT_EQ(at(*a, 0, 5.0, face + 0.30), 1.0f);
  EXPECT_EQ(at(*a, 1, 5.0, face + 0.30), 0.0f);  // in front of the input, not the output
  EXPECT_EQ(at(*a, 0, 5.0, face + 0.16), 1.0f);  // just beyond standoff_min (0.15)
  EXPECT_EQ(at(*a, 0, 5.0, face + 0.14), 0.0f);  // too close
  EXPECT_EQ(at(*a, 0, 5.0, face + 0.49), 1.0f);  // just within reach (0.5)
  EXPECT_EQ(at(*a, 0, 5.0, face + 0.51), 0.0f);  // out of reach
  EXPECT_EQ(at(*a, 0, 5.19, face + 0.3), 1.0f);  // lateral tolerance 0.2
  EXPECT_EQ(at(*a, 0, 4.81, face + 0.3), 1.0f);
  EXPECT_EQ(at(*a, 0, 5.21, face + 0.3), 0.0f);
  EXPECT_EQ(at(*a, 0, 4.79, face + 0.3), 0.0f);
  // Output side, below.
  EXPECT_EQ(at(*a, 1, 5.0, 4.825 - 0.3), 1.0f);
  EXPECT_EQ(at(*a, 0, 5.0, 4.825 - 0.3), 0.0f);
  EXPECT_EQ(at(*a, 1, 5.0, 4.825 - 0.51), 0.0f);
  EXPECT_EQ(at(*a, 1, 5.0, 4.825 - 0.14), 0.0f);
  // Beside the machine's short ends: neither.
  EXPECT_EQ(at(*a, 0, 5.6, 5.0), 0.0f);
  EXPECT_EQ(at(*a, 1, 5.6, 5.0), 0.0f);
}

TEST_F(RcllMachineTest, AreaTurnsWithTheMachineAtYawHalfPi) {
  const auto a = machines(kThreeMachines);
  // M2 at (10, 5), yaw pi/2: its +y axis points to world -x, so the input
  // face is at x = 9.825 and the output face at x = 10.175.
  EXPECT_EQ(at(*a, 2, 9.825 - 0.3, 5.0), 1.0f);
  EXPECT_EQ(at(*a, 3, 9.825 - 0.3, 5.0), 0.0f);
  EXPECT_EQ(at(*a, 3, 10.175 + 0.3, 5.0), 1.0f);
  EXPECT_EQ(at(*a, 2, 10.175 + 0.3, 5.0), 0.0f);
  EXPECT_EQ(at(*a, 2, 9.825 - 0.16, 5.0), 1.0f);
  EXPECT_EQ(at(*a, 2, 9.825 - 0.14, 5.0), 0.0f);
  EXPECT_EQ(at(*a, 2, 9.825 - 0.49, 5.0), 1.0f);
  EXPECT_EQ(at(*a, 2, 9.825 - 0.51, 5.0), 0.0f);
  EXPECT_EQ(at(*a, 2, 9.825 - 0.3, 5.19), 1.0f);  // lateral is along world y now
  EXPECT_EQ(at(*a, 2, 9.825 - 0.3, 4.81), 1.0f);
  EXPECT_EQ(at(*a, 2, 9.825 - 0.3, 5.21), 0.0f);
  EXPECT_EQ(at(*a, 2, 9.825 - 0.3, 4.79), 0.0f);
  // The yaw-0 area does not apply: above the machine is neither side.
  EXPECT_EQ(at(*a, 2, 10.0, 5.175 + 0.3), 0.0f);
  EXPECT_EQ(at(*a, 3, 10.0, 5.175 + 0.3), 0.0f);
}

TEST_F(RcllMachineTest, InputMinusYSwapsTheSides) {
  const auto a = machines(kThreeMachines + std::string());
  // M3 at (15, 5), yaw 0, input -y: input below, output above.
  EXPECT_EQ(at(*a, 4, 15.0, 4.825 - 0.3), 1.0f);
  EXPECT_EQ(at(*a, 5, 15.0, 4.825 - 0.3), 0.0f);
  EXPECT_EQ(at(*a, 5, 15.0, 5.175 + 0.2), 1.0f);  // below the wall at y = 5.40
  EXPECT_EQ(at(*a, 4, 15.0, 5.175 + 0.2), 0.0f);
}

TEST_F(RcllMachineTest, BlockedSightRemovesTheArea) {
  const auto a = machines(kThreeMachines);
  // M3's output face at y = 5.175; the wall occupies y in [5.40, 5.45) for x in [14.95, 15.05).
  EXPECT_EQ(at(*a, 5, 15.0, 5.175 + 0.20), 1.0f);   // in front of the wall
  EXPECT_EQ(at(*a, 5, 15.0, 5.175 + 0.45), 0.0f);   // behind it: blocked
  EXPECT_EQ(at(*a, 5, 15.15, 5.175 + 0.45), 1.0f);  // beside it, the sight line passes
  const auto blind = machines(std::string(kThreeMachines).insert(1, "line_of_sight: false, "));
  EXPECT_EQ(at(*blind, 5, 15.0, 5.175 + 0.45), 1.0f);
}

TEST_F(RcllMachineTest, TheMachinesOwnCellsDoNotHideItsSideCentre) {
  // M1 rasterised into the map: cells covering [4.65, 5.35] x [4.825, 5.175].
  make_scene({{93, 96, 107, 104}});
  const auto a = machines("{machines: [{name: M1, x: 5, y: 5}]}");
  EXPECT_EQ(at(*a, 0, 5.0, 5.175 + 0.3), 1.0f);
  EXPECT_EQ(at(*a, 0, 5.15, 5.175 + 0.2), 1.0f);
  EXPECT_EQ(at(*a, 1, 5.0, 4.825 - 0.3), 1.0f);
}

TEST_F(RcllMachineTest, BatchOfManyFunctionsEqualsOneFunctionAtATime) {
  const auto a = machines(kThreeMachines);
  Rng rng(3);
  std::vector<double> configs;
  const std::size_t n = 3000;
  for (std::size_t i = 0; i < n; ++i) {
    configs.push_back(rng.uniform(4.0, 16.0));
    configs.push_back(rng.uniform(4.0, 6.0));
  }
  std::vector<float> all(6 * n);
  a->evaluate(configs, 2, 0, 6, all.data(), n);
  std::size_t positives = 0;
  for (std::size_t fn = 0; fn < 6; ++fn) {
    std::vector<float> one(n);
    a->evaluate(configs, 2, fn, 1, one.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(one[i], all[fn * n + i]) << "activity " << fn << " at " << i;
      positives += one[i] > 0;
    }
  }
  EXPECT_GT(positives, 20u);  // the batch hit the areas
}

TEST_F(RcllMachineTest, EvaluationIsThreadSafe) {
  const auto a = machines(kThreeMachines);
  expect_thread_safe(*a, 4.0, 16.0, 4.0, 6.0);
}

TEST_F(RcllMachineTest, ReadsFlatMachineRecordsFromAFile) {
  test::write_text(dir_ / "field.yaml",
                   "machines:\n  - {name: C-BS, x: 5, y: 5, yaw: 0, width: 0.7, depth: 0.35, input: +y}\n"
                   "  - {name: C-DS, x: 10, y: 5, yaw: 1.5707963267948966, input: -y}\n");
  const auto a = machines("{machines: {file: field.yaml}}");  // default key: machines
  ASSERT_EQ(a->activities().size(), 4u);
  EXPECT_EQ(a->activities()[2].id, "C-DS.input");
  // C-DS input -y: the machine's -y axis is world +x at yaw pi/2.
  EXPECT_EQ(at(*a, 2, 10.175 + 0.3, 5.0), 1.0f);
  EXPECT_EQ(at(*a, 3, 9.825 - 0.3, 5.0), 1.0f);
}

TEST_F(RcllMachineTest, RefusesBadMachinesAndOptionsNamingTheField) {
  const std::string side = error_of([&] { machines("{machines: [{name: M1, x: 5, y: 5, input: +x}]}"); });
  EXPECT_NE(side.find("'input'"), std::string::npos) << side;
  EXPECT_NE(side.find("M1"), std::string::npos) << side;
  EXPECT_NE(side.find("'field'"), std::string::npos) << side;  // the instance
  EXPECT_EQ(occurrences(side, "'field'"), 1u) << side;
  const std::string twice = error_of([&] { machines("{machines: [{name: M1, x: 5, y: 5}, {name: M1, x: 8, y: 5}]}"); });
  EXPECT_NE(twice.find("two machines named 'M1'"), std::string::npos) << twice;
  const std::string spaces = error_of([&] { machines("{machines: [{name: 'M 1', x: 5, y: 5}]}"); });
  EXPECT_NE(spaces.find("white space"), std::string::npos) << spaces;
  const std::string reach =
      error_of([&] { machines("{reach: 0.2, standoff_min: 0.3, machines: [{name: M1, x: 5, y: 5}]}"); });
  EXPECT_NE(reach.find("'standoff_min'"), std::string::npos) << reach;
  EXPECT_NE(error_of([&] { machines("{machines: [{name: M1, y: 5}]}"); }).find("'x'"), std::string::npos);
  EXPECT_NE(error_of([&] { machines("{machines: [{name: M1, x: 5, y: 5, depth: 0}]}"); }).find("'depth'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { machines("{}"); }).find("'machines'"), std::string::npos);
}

// A bare 2-D space without a map: there is no line-of-sight layer.
class FreeSquare final : public CollisionChecker {
 public:
  std::size_t dimension() const override { return 2; }
  const Bounds& bounds() const override { return bounds_; }
  void check_points(std::span<const double>, std::span<std::uint8_t> valid) const override {
    std::fill(valid.begin(), valid.end(), std::uint8_t(1));
  }
  void check_motions(std::span<const double>, std::span<const double>, std::span<std::uint8_t> valid) const override {
    std::fill(valid.begin(), valid.end(), std::uint8_t(1));
  }
  std::string describe() const override { return "free square"; }

 private:
  Bounds bounds_{{0.0, 0.0}, {20.0, 10.0}};
};

TEST_F(RcllMachineTest, LineOfSightNeedsAMapSceneAndSaysSo) {
  const FreeSquare space;
  const PluginHost bare(static_cast<const CollisionChecker*>(&space), dir_.path());
  const std::string e = error_of([&] { machines("{machines: [{name: M1, x: 5, y: 5}]}", &bare); });
  EXPECT_NE(e.find("line_of_sight"), std::string::npos) << e;
  const auto a = machines("{line_of_sight: false, machines: [{name: M1, x: 5, y: 5}]}", &bare);
  EXPECT_EQ(at(*a, 0, 5.0, 5.175 + 0.3), 1.0f);
}

// ====================================================================
// planar_arm — with the test's own kinematics and geometry
// ====================================================================

struct Obstacle {
  double x, y, r;
};

struct ArmModel {
  std::vector<double> lengths;
  double base_x = 0.0, base_y = 0.0;
  std::vector<Obstacle> obstacles;
  bool self_collision = true;
  double link_radius = 0.02;
  double lo = -kPi, hi = kPi;

  std::size_t k() const { return lengths.size(); }

  // Joint positions, computed link by link from absolute angles.
  std::vector<std::array<double, 2>> joints(const double* q) const {
    std::vector<std::array<double, 2>> p{{base_x, base_y}};
    std::vector<double> absolute(k());
    for (std::size_t i = 0; i < k(); ++i) absolute[i] = (i ? absolute[i - 1] : 0.0) + q[i];
    for (std::size_t i = 0; i < k(); ++i) {
      p.push_back({p.back()[0] + lengths[i] * std::cos(absolute[i]), p.back()[1] + lengths[i] * std::sin(absolute[i])});
    }
    return p;
  }

  // Distance from c to segment ab: the closest point by projection.
  static double point_segment(const std::array<double, 2>& c, const std::array<double, 2>& a,
                              const std::array<double, 2>& b) {
    const double vx = b[0] - a[0], vy = b[1] - a[1];
    const double t = std::clamp(((c[0] - a[0]) * vx + (c[1] - a[1]) * vy) / (vx * vx + vy * vy), 0.0, 1.0);
    return std::hypot(a[0] + t * vx - c[0], a[1] + t * vy - c[1]);
  }
  // Distance between segments ab and cd: 0 when they cross (solved
  // parametrically), otherwise the least endpoint distance.
  static double segment_segment(const std::array<double, 2>& a, const std::array<double, 2>& b,
                                const std::array<double, 2>& c, const std::array<double, 2>& d) {
    const double rx = b[0] - a[0], ry = b[1] - a[1], sx = d[0] - c[0], sy = d[1] - c[1];
    const double den = rx * sy - ry * sx;
    if (den != 0.0) {
      const double t = ((c[0] - a[0]) * sy - (c[1] - a[1]) * sx) / den;
      const double u = ((c[0] - a[0]) * ry - (c[1] - a[1]) * rx) / den;
      if (t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0) return 0.0;
    }
    return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b), point_segment(d, a, b)});
  }

  // The least clearance (distance minus allowed distance) over every pair
  // checked; > 0 means valid. Outside the limits: -inf.
  double margin(const double* q) const {
    for (std::size_t i = 0; i < k(); ++i)
      if (!(q[i] >= lo && q[i] <= hi)) return -INFINITY;
    const auto p = joints(q);
    double m = INFINITY;
    for (const Obstacle& o : obstacles)
      for (std::size_t i = 0; i < k(); ++i)
        m = std::min(m, point_segment({o.x, o.y}, p[i], p[i + 1]) - o.r - link_radius);
    if (self_collision)
      for (std::size_t i = 0; i < k(); ++i)
        for (std::size_t j = i + 2; j < k(); ++j) {
          const double d = segment_segment(p[i], p[i + 1], p[j], p[j + 1]);
          m = std::min(m, d == 0.0 ? -1.0 : d - 2.0 * link_radius);
        }
    return m;
  }
  bool valid(const double* q) const { return margin(q) > 0.0; }

  // The least margin over `steps` + 1 evenly spaced configurations from a to b.
  double motion_margin(const double* a, const double* b, std::uint64_t steps) const {
    std::vector<double> q(k());
    double m = INFINITY;
    for (std::uint64_t s = 0; s <= steps; ++s) {
      const double t = steps ? double(s) / double(steps) : 0.0;
      for (std::size_t i = 0; i < k(); ++i) q[i] = a[i] + t * (b[i] - a[i]);
      m = std::min(m, margin(q.data()));
    }
    return m;
  }
  // The number of intervals of the plugin's documented discretisation.
  static std::uint64_t plugin_steps(const double* a, const double* b, std::size_t k, double resolution) {
    double largest = 0.0;
    for (std::size_t i = 0; i < k; ++i) largest = std::max(largest, std::abs(b[i] - a[i]));
    return static_cast<std::uint64_t>(std::ceil(largest / resolution));
  }

  std::string yaml(double resolution = 0.02) const {
    std::string s = "{links: " + std::to_string(k()) + ", link_lengths: [";
    for (std::size_t i = 0; i < k(); ++i) s += (i ? ", " : "") + format(lengths[i]);
    s += "], base_x: " + format(base_x) + ", base_y: " + format(base_y) + ", link_radius: " + format(link_radius) +
         ", self_collision: " + (self_collision ? "true" : "false") + ", resolution: " + format(resolution) +
         ", joint_min: " + format(lo) + ", joint_max: " + format(hi) + ", obstacles: [";
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      s += (i ? ", " : "") + std::string("{x: ") + format(obstacles[i].x) + ", y: " + format(obstacles[i].y) +
           ", radius: " + format(obstacles[i].r) + "}";
    }
    return s + "]}";
  }
  static std::string format(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
};

std::unique_ptr<PluginCollisionChecker> arm_checker(const std::string& yaml, const std::filesystem::path& base = {}) {
  return std::make_unique<PluginCollisionChecker>(find(PluginKind::collision, "planar_arm", "taws_planar_arm"), "arm",
                                                  test::yaml_value(yaml), base, "test");
}

// Seven links of 2/7 m among four discs; the stretched-out arm (q = 0) is free.
ArmModel seven_link_arm() {
  ArmModel m;
  m.lengths.assign(7, 2.0 / 7.0);
  m.obstacles = {{0.8, 1.0, 0.3}, {-1.0, -0.6, 0.4}, {1.2, -1.1, 0.25}, {-0.3, 1.5, 0.2}};
  return m;
}

std::vector<double> random_config(Rng& rng, const ArmModel& m) {
  std::vector<double> q(m.k());
  for (double& v : q) v = rng.uniform(m.lo, m.hi);
  return q;
}

TEST(PlanarArm, SpaceIsTheJointBoxOfKDimensions) {
  const auto cc = arm_checker("{}");
  EXPECT_EQ(cc->dimension(), 7u);
  for (std::size_t d = 0; d < 7; ++d) {
    EXPECT_DOUBLE_EQ(cc->bounds().lower[d], -kPi);
    EXPECT_DOUBLE_EQ(cc->bounds().upper[d], kPi);
  }
  const auto limited = arm_checker("{links: 3, joint_limits: [[-1, 1], [-2, 0.5], [0, 3]]}");
  ASSERT_EQ(limited->dimension(), 3u);
  EXPECT_EQ(limited->bounds().lower, (std::vector<double>{-1, -2, 0}));
  EXPECT_EQ(limited->bounds().upper, (std::vector<double>{1, 0.5, 3}));
  const double inside[3] = {0.0, 0.0, 1.0}, outside[3] = {0.0, 0.0, -0.1};
  EXPECT_TRUE(limited->point_valid(inside));
  EXPECT_FALSE(limited->point_valid(outside));
  // Joint-space Euclidean motion cost.
  const double a[3] = {0, 0, 0.5}, b[3] = {0.3, -0.4, 0.5};
  EXPECT_NEAR(limited->distance(a, b), 0.5, 1e-12);
}

TEST(PlanarArm, ForwardKinematicsPutsTheLinksWhereHandComputationSays) {
  // A small probe disc just off a hand-computed link is clear at 0.06 m and
  // hit at 0.04 m (link radius 0, probe radius 0.05).
  struct Case {
    std::vector<double> lengths, q;
    std::array<double, 2> probe;  // a point on the arm
    std::array<double, 2> away;   // unit direction off the arm at that point
  };
  const double h = std::sqrt(0.5);
  const Case cases[] = {
      // Two unit links, up then right: joints (0,0), (0,1), (1,1); probe link 1's middle.
      {{1, 1}, {kPi / 2, -kPi / 2}, {0.5, 1.0}, {0, 1}},
      // Three links: right, up, left: joints (0,0), (1,0), (1,1), (0,1).
      {{1, 1, 1}, {0, kPi / 2, kPi / 2}, {0.5, 1.0}, {0, 1}},
      // Lengths 0.5, 2: 45 degrees, then back to 0: joints (0,0), (h/2, h/2), (h/2 + 2, h/2).
      {{0.5, 2.0}, {kPi / 4, -kPi / 4}, {h / 2 + 1.0, h / 2}, {0, -1}},
      // Base moved to (1, -1); a single link straight down: (1,-1) to (1,-2).
      {{1.0}, {-kPi / 2}, {1.0, -1.7}, {1, 0}},
  };
  for (std::size_t c = 0; c < std::size(cases); ++c) {
    const Case& t = cases[c];
    ArmModel m;
    m.lengths = t.lengths;
    m.link_radius = 0.0;
    m.self_collision = false;
    if (c == 3) {
      m.base_x = 1.0;
      m.base_y = -1.0;
    }
    for (const double off : {0.06, 0.04}) {
      m.obstacles = {{t.probe[0] + off * t.away[0], t.probe[1] + off * t.away[1], 0.05}};
      const auto cc = arm_checker(m.yaml());
      EXPECT_EQ(cc->point_valid(t.q.data()), off > 0.05) << "case " << c << " offset " << off;
      EXPECT_EQ(m.valid(t.q.data()), off > 0.05) << "the test's own model, case " << c;
    }
  }
}

TEST(PlanarArm, LinkThicknessCountsAgainstObstacles) {
  ArmModel m;
  m.lengths = {1.0};
  m.self_collision = false;
  m.link_radius = 0.1;
  m.obstacles = {{0.5, 0.25, 0.1}};  // 0.25 from the link, needs > 0.2
  const double q[1] = {0.0};
  EXPECT_TRUE(arm_checker(m.yaml())->point_valid(q));
  m.obstacles = {{0.5, 0.19, 0.1}};
  EXPECT_FALSE(arm_checker(m.yaml())->point_valid(q));
  m.obstacles = {{1.25, 0.0, 0.1}};  // beyond the tip: the capsule's round end
  EXPECT_TRUE(arm_checker(m.yaml())->point_valid(q));
  m.obstacles = {{1.15, 0.0, 0.1}};
  EXPECT_FALSE(arm_checker(m.yaml())->point_valid(q));
}

TEST(PlanarArm, SelfCollisionBetweenNonAdjacentLinks) {
  // Four unit links folded right, up, left, down: link 3 comes back to the base.
  ArmModel m;
  m.lengths = {1, 1, 1, 1};
  const double closed[4] = {0, kPi / 2, kPi / 2, kPi / 2};       // link 3 ends on link 0's start
  const double near[4] = {0, kPi / 2, kPi / 2, kPi / 2 - 0.01};  // tip 0.01 from link 0
  const double apart[4] = {0, kPi / 2, kPi / 2, kPi / 2 - 0.2};  // tip 0.2 from link 0
  const auto with = arm_checker(m.yaml());
  EXPECT_FALSE(with->point_valid(closed));
  EXPECT_FALSE(with->point_valid(near));  // 0.01 < 2 * link radius
  EXPECT_TRUE(with->point_valid(apart));
  m.self_collision = false;
  const auto without = arm_checker(m.yaml());
  EXPECT_TRUE(without->point_valid(closed));
  EXPECT_TRUE(without->point_valid(near));
  // Crossing links: link 3 longer, straight through link 0.
  m.self_collision = true;
  m.lengths = {1, 1, 1, 1.5};
  m.link_radius = 0.0;
  const double crossing[4] = {0.0, kPi / 2, kPi / 2, kPi / 2 + 0.3};
  EXPECT_FALSE(arm_checker(m.yaml())->point_valid(crossing));
  EXPECT_FALSE(m.valid(crossing));
  // Adjacent links never count, even folded back at a sharp angle.
  m.lengths = {1, 1};
  const double folded[2] = {0.0, 3.0};
  EXPECT_TRUE(arm_checker(m.yaml())->point_valid(folded));
}

TEST(PlanarArm, PointValidityAgreesWithTheTestsOwnGeometry) {
  const ArmModel m = seven_link_arm();
  const auto cc = arm_checker(m.yaml());
  Rng rng(11);
  const std::size_t n = 20000;
  std::vector<double> configs;
  for (std::size_t i = 0; i < n; ++i) {
    const auto q = random_config(rng, m);
    configs.insert(configs.end(), q.begin(), q.end());
  }
  std::vector<std::uint8_t> batch(n);
  cc->check_points(configs, batch);  // large enough for the host to split it across threads
  std::size_t valid = 0, compared = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* q = configs.data() + i * 7;
    ASSERT_EQ(cc->point_valid(q), batch[i] != 0) << "batch differs from one at a time at " << i;
    const double margin = m.margin(q);
    if (std::abs(margin) < 1e-9) continue;  // on the boundary: either answer is right
    ++compared;
    ASSERT_EQ(batch[i] != 0, margin > 0) << "configuration " << i << " margin " << margin;
    valid += batch[i];
  }
  EXPECT_GT(compared, n - 10);
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(valid, n / 20);
  EXPECT_LT(valid, n - n / 20);
}

TEST(PlanarArm, HandMadeMotions) {
  ArmModel m;
  m.lengths = {1.0};
  m.obstacles = {{0.0, 1.0, 0.1}};
  const auto cc = arm_checker(m.yaml());
  const double east[1] = {0.0}, west[1] = {3.0}, south[1] = {-kPi / 2}, north[1] = {kPi / 2};
  EXPECT_FALSE(cc->motion_valid(east, west));  // sweeps through the disc at +y
  EXPECT_FALSE(cc->motion_valid(west, east));
  EXPECT_TRUE(cc->motion_valid(east, south));    // the other way round
  EXPECT_TRUE(cc->motion_valid(east, east));     // no motion at a valid configuration
  EXPECT_FALSE(cc->motion_valid(north, north));  // no motion at an invalid one
  EXPECT_FALSE(cc->motion_valid(south, north));  // an invalid endpoint
  const double beyond[1] = {3.5};
  EXPECT_FALSE(cc->motion_valid(east, beyond));  // an endpoint outside the joint limits
}

TEST(PlanarArm, MotionChecksAreDiscretisedAtTheResolution) {
  // One unit link sweeping q from 0 to 1 rad, checked every 0.05 rad (20
  // steps). A disc at 0.5 m on bearing phi is hit only while |q - phi| < 0.01.
  const auto disc_at = [](double phi) {
    ArmModel m;
    m.lengths = {1.0};
    m.link_radius = 0.0;
    m.obstacles = {{0.5 * std::cos(phi), 0.5 * std::sin(phi), 0.5 * std::sin(0.01)}};
    return m;
  };
  const double a[1] = {0.0}, b[1] = {1.0};
  ASSERT_EQ(ArmModel::plugin_steps(a, b, 1, 0.05), 20u);
  // On a checked configuration (0.55 = 11 / 20; not a multiple of 0.1): found.
  EXPECT_FALSE(arm_checker(disc_at(0.55).yaml(0.05))->motion_valid(a, b));
  // Between two checked configurations: missed, as documented; a finer
  // resolution finds it.
  const ArmModel between = disc_at(0.575);
  EXPECT_TRUE(arm_checker(between.yaml(0.05))->motion_valid(a, b));
  EXPECT_LT(between.motion_margin(a, b, 200), 0.0);
  EXPECT_FALSE(arm_checker(between.yaml(0.005))->motion_valid(a, b));
}

TEST(PlanarArm, MotionsMatchAnIndependentDenseRecheck) {
  const ArmModel m = seven_link_arm();
  const double resolution = 0.02;
  const auto cc = arm_checker(m.yaml(resolution));
  Rng rng(5);
  const std::size_t n = 1500;
  std::vector<double> from, to;
  while (from.size() < n * 7) {
    const auto a = random_config(rng, m);
    if (!m.valid(a.data())) continue;
    // Short and long motions both.
    std::vector<double> b(7);
    const double span = rng.uniform() < 0.5 ? 0.3 : 2.0;
    for (std::size_t i = 0; i < 7; ++i) b[i] = std::clamp(a[i] + rng.uniform(-span, span), m.lo, m.hi);
    from.insert(from.end(), a.begin(), a.end());
    to.insert(to.end(), b.begin(), b.end());
  }
  std::vector<std::uint8_t> batch(n);
  cc->check_motions(from, to, batch);
  std::size_t valid = 0, thin_misses = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* a = from.data() + i * 7;
    const double* b = to.data() + i * 7;
    ASSERT_EQ(cc->motion_valid(a, b), batch[i] != 0) << "batch differs from one at a time at " << i;
    // 1. The documented discretisation, re-checked with the test's own model.
    const std::uint64_t steps = ArmModel::plugin_steps(a, b, 7, resolution);
    const double coarse = m.motion_margin(a, b, steps);
    if (std::abs(coarse) < 1e-9) continue;
    ASSERT_EQ(batch[i] != 0, coarse > 0) << "motion " << i << ": discretised margin " << coarse;
    // 2. Ten times denser (a superset of the plugin's configurations): an
    // invalid answer stays invalid; a valid one may hide a thin collision
    // between checks, which must stay rare and shallow.
    const double dense = m.motion_margin(a, b, steps * 10);
    if (batch[i]) {
      ++valid;
      if (dense <= 0) {
        ++thin_misses;
        EXPECT_GT(dense, -0.05) << "motion " << i << " hides a deep collision between checks";
      }
    } else {
      EXPECT_LE(dense, 0.0);
    }
  }
  EXPECT_GT(valid, n / 10);
  EXPECT_LT(valid, n - n / 10);
  EXPECT_LE(thin_misses, valid / 100) << thin_misses << " of " << valid << " valid motions hide a thin collision";
  RecordProperty("valid_motions", int(valid));
  RecordProperty("thin_misses", int(thin_misses));
}

TEST(PlanarArm, BatchRoadmapEdgesSurviveAFinerIndependentRecheck) {
  const ArmModel m = seven_link_arm();
  const double resolution = 0.02;
  const auto cc = arm_checker(m.yaml(resolution));
  const std::vector<double> start(7, 0.0);
  ASSERT_TRUE(m.valid(start.data()));
  BatchParams p;
  p.nodes = 400;
  p.k = 8;
  p.seed = 3;
  const Roadmap r = build_batch_roadmap(*cc, start, p);
  ASSERT_GT(r.size(), 50u);
  ASSERT_GE(r.edge_count(), r.size() - 1);
  std::size_t thin = 0;
  for (NodeId i = 0; i < r.size(); ++i) ASSERT_TRUE(m.valid(r.config(i).data())) << "node " << i;
  for (const Edge& e : r.edges()) {
    const double* a = r.config(e.a).data();
    const double* b = r.config(e.b).data();
    const std::uint64_t steps = ArmModel::plugin_steps(a, b, 7, resolution);
    EXPECT_GT(m.motion_margin(a, b, steps), 0.0) << "edge " << e.a << "-" << e.b;
    const double fine = m.motion_margin(a, b, std::max<std::uint64_t>(1, steps) * 10);
    if (fine <= 0.0) ++thin;
    EXPECT_GT(fine, -0.05) << "edge " << e.a << "-" << e.b << " hides a deep collision";
    EXPECT_NEAR(e.weight, euclidean_distance(a, b, 7), 1e-5);
  }
  EXPECT_LE(thin, r.edge_count() / 100) << thin << " of " << r.edge_count() << " edges fail the finer check";
  RecordProperty("nodes", int(r.size()));
  RecordProperty("edges", int(r.edge_count()));
  RecordProperty("thin_edges", int(thin));
}

TEST(PlanarArm, ObstaclesFromAFile) {
  test::TempDir dir;
  test::write_text(dir / "discs.yaml", "discs:\n  - {x: 0.5, y: 0.0, radius: 0.1}\n");
  const auto cc = arm_checker("{links: 1, link_length: 1, obstacles: {file: discs.yaml, key: discs}}", dir.path());
  const double q0[1] = {0.0}, q1[1] = {1.0};
  EXPECT_FALSE(cc->point_valid(q0));
  EXPECT_TRUE(cc->point_valid(q1));
}

TEST(PlanarArm, DefaultLinkLengthGivesAReachOfTwo) {
  // A disc just beyond the tip of the stretched-out default arm (7 x 2/7 m).
  const auto hit = arm_checker("{link_radius: 0, obstacles: [{x: 2.04, y: 0, radius: 0.05}]}");
  const auto miss = arm_checker("{link_radius: 0, obstacles: [{x: 2.06, y: 0, radius: 0.05}]}");
  const std::vector<double> q(7, 0.0);
  EXPECT_FALSE(hit->point_valid(q.data()));
  EXPECT_TRUE(miss->point_valid(q.data()));
  const auto three = arm_checker("{links: 3, link_radius: 0, obstacles: [{x: 2.04, y: 0, radius: 0.05}]}");
  EXPECT_FALSE(three->point_valid(q.data()));
}

TEST(PlanarArm, RefusesBadOptionsNamingTheField) {
  const auto has = [](const std::string& e, const std::string& what) { return e.find(what) != std::string::npos; };
  std::string e = error_of([] { arm_checker("{links: 0}"); });
  EXPECT_TRUE(has(e, "'links'")) << e;
  e = error_of([] { arm_checker("{links: 33}"); });
  EXPECT_TRUE(has(e, "'links'")) << e;
  e = error_of([] { arm_checker("{links: 3, link_lengths: [1, 1]}"); });
  EXPECT_TRUE(has(e, "'link_lengths'") && has(e, "'arm'")) << e;
  EXPECT_EQ(occurrences(e, "'arm'"), 1u) << e;
  e = error_of([] { arm_checker("{links: 2, link_lengths: [1, 0]}"); });
  EXPECT_TRUE(has(e, "'link_lengths'")) << e;
  e = error_of([] { arm_checker("{joint_min: 1, joint_max: 1}"); });
  EXPECT_TRUE(has(e, "'joint_min'")) << e;
  e = error_of([] { arm_checker("{links: 2, joint_limits: [[0, 1]]}"); });
  EXPECT_TRUE(has(e, "'joint_limits'")) << e;
  e = error_of([] { arm_checker("{links: 1, joint_limits: [[1, 0]]}"); });
  EXPECT_TRUE(has(e, "'joint_limits'")) << e;
  e = error_of([] { arm_checker("{obstacles: [{x: 1, y: 1}]}"); });
  EXPECT_TRUE(has(e, "'radius'")) << e;
  e = error_of([] { arm_checker("{resolution: 0}"); });
  EXPECT_TRUE(has(e, "'resolution'")) << e;
  e = error_of([] { arm_checker("{link_radius: -0.1}"); });
  EXPECT_TRUE(has(e, "'link_radius'")) << e;
}

TEST(PlanarArm, ConcurrentChecksAgreeWithSerialOnes) {
  const ArmModel m = seven_link_arm();
  const auto cc = arm_checker(m.yaml());
  Rng rng(23);
  constexpr std::size_t kThreads = 4, kBatch = 200;
  std::vector<std::vector<double>> from(kThreads), to(kThreads);
  for (std::size_t t = 0; t < kThreads; ++t)
    for (std::size_t i = 0; i < kBatch; ++i) {
      const auto a = random_config(rng, m), b = random_config(rng, m);
      from[t].insert(from[t].end(), a.begin(), a.end());
      for (std::size_t d = 0; d < 7; ++d) to[t].push_back(a[d] + 0.1 * (b[d] - a[d]));
    }
  std::vector<std::vector<std::uint8_t>> serial(kThreads, std::vector<std::uint8_t>(kBatch));
  for (std::size_t t = 0; t < kThreads; ++t) cc->check_motions(from[t], to[t], serial[t]);
  std::vector<std::vector<std::uint8_t>> parallel(kThreads, std::vector<std::uint8_t>(kBatch));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep) cc->check_motions(from[t], to[t], parallel[t]);
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t t = 0; t < kThreads; ++t) EXPECT_EQ(parallel[t], serial[t]);
}

// --------------------------------------------------------- declarations --

TEST(ExtraPluginOptions, EveryOptionIsDeclaredWithTypeBoundsAndHelp) {
  for (const PluginTemplateRef& ref : {find(PluginKind::activity, "grid_activity", "taws_grid_layer"),
                                       find(PluginKind::preference, "grid_preference", "taws_grid_layer"),
                                       find(PluginKind::activity, "rcll_machine", "taws_rcll_machine"),
                                       find(PluginKind::collision, "planar_arm", "taws_planar_arm")}) {
    SCOPED_TRACE(ref.name());
    EXPECT_FALSE(ref.description().empty());
    EXPECT_EQ(ref.flags() & TAWS_FLAG_SERIAL, 0u);  // evaluation is thread-safe
    ASSERT_GT(ref.option_count(), 0u);
    for (std::uint32_t i = 0; i < ref.option_count(); ++i) {
      const taws_option_decl& d = ref.options()[i];
      SCOPED_TRACE(d.name);
      EXPECT_EQ(d.struct_size, sizeof(taws_option_decl));
      ASSERT_NE(d.help, nullptr);
      EXPECT_GT(std::string(d.help).size(), 10u);
      EXPECT_FALSE(describe_option(d).empty());
      if (d.type == TAWS_OPTION_INT || d.type == TAWS_OPTION_REAL || d.type == TAWS_OPTION_REAL_LIST ||
          d.type == TAWS_OPTION_RECORDS) {
        EXPECT_LT(d.min_value, d.max_value);  // real bounds, never the host's (0, 0) = unbounded
      }
      if (d.default_value) {
        EXPECT_NO_THROW(YAML::Load(d.default_value));
      }
      for (std::uint32_t f = 0; f < d.field_count; ++f) {
        const taws_field_decl& fd = d.fields[f];
        EXPECT_EQ(fd.struct_size, sizeof(taws_field_decl)) << fd.name;
        EXPECT_NE(fd.help, nullptr) << fd.name;
        if (fd.type == TAWS_OPTION_REAL || fd.type == TAWS_OPTION_INT) {
          EXPECT_LT(fd.min_value, fd.max_value) << fd.name;
        }
      }
    }
  }
}

}  // namespace
}  // namespace taws
