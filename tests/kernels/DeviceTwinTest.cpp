// The CPU twins of the GPU entry points (kernels/Device.h) must be correct on
// their own: they are what the GPU results are compared with. Each is checked
// against the engine's reference for the same contract: the grid traversal of
// GridTraversal.cpp, Dijkstra, and for the host-evaluated score primitives the
// built-in plugins' own evaluate (the host's CPU path and the GPU's inputs,
// the exact traversal over the sight mask). These run on every machine.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "kernels/DeviceInputs.h"
#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/collision/GridTraversal.h"
#include "taws/core/Device.h"
#include "taws/core/Error.h"
#include "taws/kernels/MinPlus.h"
#include "taws/map/MapIO.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/ScorePrimitives.h"

namespace taws {
namespace {

using test::kInf;

TEST(DeviceSelection, CpuIsAlwaysThereAndUnknownRequestsAreErrors) {
  std::string note, error;
  EXPECT_EQ(kernels::select_device("cpu", &note, &error), DeviceKind::cpu);
  EXPECT_TRUE(note.empty());
  EXPECT_TRUE(error.empty());
  EXPECT_EQ(kernels::select_device("gpu", &note, &error), DeviceKind::cpu);
  EXPECT_NE(error.find("expected cpu, cuda or auto"), std::string::npos) << error;
  EXPECT_THROW(resolve_device("gpu", "--device"), Error);
}

TEST(DeviceSelection, AutoFallsBackToTheCpuWithANoteWithoutAGpu) {
  std::string note, error;
  const DeviceKind kind = kernels::select_device("auto", &note, &error);
  EXPECT_TRUE(error.empty()) << error;
  if (kernels::cuda_compiled() && kernels::cuda_device_count() > 0) {
    EXPECT_EQ(kind, DeviceKind::cuda);
    return;
  }
  EXPECT_EQ(kind, DeviceKind::cpu);
  EXPECT_NE(note.find("running on the CPU"), std::string::npos) << note;
  EXPECT_EQ(note.find('\n'), std::string::npos) << "the note is one line";
  // Asking for cuda explicitly is an error naming the field.
  try {
    resolve_device("cuda", "scenario.yaml: device");
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scenario.yaml: device: cuda requested but ", 0), 0u) << e.what();
  }
}

// The engine is created with its device once per run: the command line
// resolves --device before any work and says in one line where auto went.
TEST(DeviceSelection, TheCommandLineResolvesTheDeviceOnceWithAOneLineNote) {
  const std::filesystem::path taws = test::taws_program();
  if (!std::filesystem::exists(taws)) GTEST_SKIP() << taws << " not built (a moved test program)";
  test::TempDir dir;
  save_ros_map(test::make_grid(80, 60, 0.05, {{0, 30, 50, 32}}), dir / "map.yaml");
  const std::string roadmap =
      taws.string() + " -v roadmap --map " + (dir / "map.yaml").string() + " --strategy batch --nodes 300 --device ";
  const bool gpu = kernels::cuda_device_count() > 0;
  // Lines of stderr that report the device choice.
  const auto device_notes = [](const std::string& err) {
    std::size_t notes = 0;
    std::istringstream lines(err);
    for (std::string line; std::getline(lines, line);) notes += line.rfind("taws: device", 0) == 0 ? 1 : 0;
    return notes;
  };
  const auto automatic = test::run_command(roadmap + "auto");
  ASSERT_EQ(automatic.status, 0) << automatic.err;
  EXPECT_EQ(nlohmann::json::parse(automatic.out).at("device"), gpu ? "cuda" : "cpu");
  if (!gpu) {
    EXPECT_NE(automatic.err.find("device auto: "), std::string::npos) << automatic.err;
    EXPECT_NE(automatic.err.find("; running on the CPU\n"), std::string::npos) << automatic.err;
  }
  EXPECT_EQ(device_notes(automatic.err), 1u) << automatic.err;
  const auto cpu = test::run_command(roadmap + "cpu");
  ASSERT_EQ(cpu.status, 0) << cpu.err;
  EXPECT_EQ(nlohmann::json::parse(cpu.out).at("device"), "cpu");
  EXPECT_EQ(device_notes(cpu.err), 0u) << cpu.err;
  if (!gpu) {
    const auto cuda = test::run_command(roadmap + "cuda");
    EXPECT_EQ(cuda.status, 2) << cuda.err;
    EXPECT_NE(cuda.err.find("--device: cuda requested but "), std::string::npos) << cuda.err;
    EXPECT_TRUE(cuda.out.empty()) << cuda.out;
  }
}

TEST(DeviceTwins, GpuEntryPointsFailCleanlyWithoutADevice) {
  if (kernels::cuda_device_count() > 0) GTEST_SKIP() << "a CUDA device is present; CudaTest covers it";
  std::string error;
  float d[1] = {0.0f};
  EXPECT_FALSE(kernels::floyd_warshall_cuda(d, 1, 1, &error));
  EXPECT_FALSE(error.empty());
  const std::uint8_t cell = 0;
  const kernels::CudaGrid grid({&cell, 1, 1}, &error);
  EXPECT_FALSE(grid.valid());
  const double segment[4] = {0.5, 0.5, 0.5, 0.5};
  std::uint8_t out = 7;
  EXPECT_FALSE(kernels::segments_clear_cuda(grid, segment, 1, &out, false, &error));
}

TEST(DeviceTwins, SegmentsClearEqualsTheEngineTraversalIncludingLatticeTies) {
  Rng rng(5);
  std::size_t clear = 0, total = 0;
  for (const auto& [w, h] : {std::pair<std::uint32_t, std::uint32_t>{97, 61}, {1, 1}, {256, 3}}) {
    const std::vector<std::uint8_t> mask = test::random_mask(rng, w, h, int(w * h / 60) + 1);
    const std::vector<double> segs = test::random_segments(rng, w, h, 20000, 30.0);
    const std::size_t n = segs.size() / 4;
    for (bool exempt : {false, true}) {
      std::vector<std::uint8_t> out(n, 7);
      kernels::segments_clear({mask.data(), w, h}, segs.data(), n, out.data(), exempt);
      const GridView view{mask.data(), w, h};
      for (std::size_t i = 0; i < n; ++i) {
        const double* s = segs.data() + 4 * i;
        const bool expected = segment_clear(view, s[0], s[1], s[2], s[3], exempt);
        ASSERT_EQ(out[i], expected ? 1 : 0) << w << "x" << h << " segment " << i << ": (" << s[0] << ", " << s[1]
                                            << ") -> (" << s[2] << ", " << s[3] << ") exempt " << exempt;
        clear += expected;
        ++total;
      }
    }
  }
  // Both answers must occur often for the comparison to mean anything.
  EXPECT_GT(clear, total / 10);
  EXPECT_LT(clear, total - total / 10);
}

TEST(DeviceTwins, MultiSourceRowsEqualDijkstraBitForBit) {
  Rng rng(9);
  const test::CsrGraph g = test::random_graph(rng, 700, 8);
  const kernels::CsrView view = g.view();
  const std::vector<std::uint32_t> sources = {0, 5, 5, 699, 96, 350};  // repeats and an isolated node (96)
  constexpr std::size_t kPad = 3;
  const std::size_t ld = view.nodes + kPad;
  std::vector<float> rows(sources.size() * ld, -1.0f);
  kernels::multi_source_shortest_paths(view, sources.data(), sources.size(), rows.data(), ld);
  kernels::DijkstraWorkspace ws;
  std::vector<float> want(view.nodes);
  for (std::size_t k = 0; k < sources.size(); ++k) {
    kernels::dijkstra(view, sources[k], want.data(), ws);
    ASSERT_EQ(std::memcmp(rows.data() + k * ld, want.data(), view.nodes * sizeof(float)), 0) << "source " << sources[k];
    for (std::size_t p = 0; p < kPad; ++p) ASSERT_EQ(rows[k * ld + view.nodes + p], -1.0f) << "padding written";
  }
}

TEST(DeviceTwins, FixedPointFloydWarshallIsExactOnIntegerCosts) {
  Rng rng(13);
  const test::CsrGraph g = test::random_graph(rng, 300, 6);
  const std::size_t n = g.offsets.size() - 1;
  // Integer weights (1..1000): their float sums are exact, so Dijkstra is an exact reference.
  test::CsrGraph gi = g;
  for (float& w : gi.weights) w = std::floor(w * 1000.0f) + 1.0f;
  std::vector<std::int32_t> d(n * n, kernels::kFixedInfinity);
  for (std::size_t i = 0; i < n; ++i) {
    d[i * n + i] = 0;
    for (std::uint64_t k = gi.offsets[i]; k < gi.offsets[i + 1]; ++k)
      d[i * n + gi.targets[k]] = std::min(d[i * n + gi.targets[k]], std::int32_t(gi.weights[k]));
  }
  kernels::floyd_warshall_fixed(d.data(), n, n);
  kernels::DijkstraWorkspace ws;
  std::vector<float> want(n);
  std::size_t unreachable = 0;
  for (std::size_t s = 0; s < n; ++s) {
    kernels::dijkstra(gi.view(), std::uint32_t(s), want.data(), ws);
    for (std::size_t v = 0; v < n; ++v) {
      const std::int32_t expected = want[v] == kInf ? kernels::kFixedInfinity : std::int32_t(want[v]);
      ASSERT_EQ(d[s * n + v], expected) << s << " -> " << v;
      unreachable += want[v] == kInf;
    }
  }
  EXPECT_GT(unreachable, 0u) << "isolated nodes keep the fixed infinity";
}

// ------------------------------------------------ scoring vs the plugins -- //

// The build's plugin folder; for a moved test program (perf/device_bundle.sh)
// the one beside it, or the first folder of TAWS_PLUGIN_PATH.
std::filesystem::path plugin_file(const std::string& module) {
  const std::string name = "taws_" + module + ".so";
  const std::filesystem::path built = std::filesystem::path(TAWS_BINARY_DIR) / "plugins" / name;
  if (std::filesystem::exists(built)) return built;
  if (const auto beside = PluginRegistry::builtin_folder() / name; std::filesystem::exists(beside)) return beside;
  const char* env = std::getenv("TAWS_PLUGIN_PATH");
  const std::string first = env ? std::string(env).substr(0, std::string(env).find(':')) : std::string();
  return std::filesystem::path(first) / name;
}
PluginRegistry& registry() {
  static PluginRegistry r(PluginSearchOptions{{}, false, false});
  return r;
}

// Values of every function of `plugin` at `coords` (x, y per point), out[j * n + i], through the plugin boundary.
std::vector<float> through_plugin(const ScoringPlugin& plugin, const std::vector<double>& coords) {
  const std::size_t n = coords.size() / 2;
  std::vector<float> out(plugin.function_count() * n);
  plugin.evaluate(coords, 2, 0, plugin.function_count(), out.data(), n);
  return out;
}

// Points near the centres (so that many fall inside the rings) and anywhere on the map.
std::vector<double> points_near(Rng& rng, const std::vector<std::array<double, 2>>& centres, const double lo[2],
                                const double hi[2], std::size_t n) {
  std::vector<double> c;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 4 == 0) {
      c.push_back(rng.uniform(lo[0], hi[0]));
      c.push_back(rng.uniform(lo[1], hi[1]));
      continue;
    }
    const auto& q = centres[rng.below(centres.size())];
    const double r = rng.uniform(0.0, 2.2), a = rng.uniform(-std::numbers::pi, std::numbers::pi);
    c.push_back(q[0] + r * std::cos(a));
    c.push_back(q[1] + r * std::sin(a));
  }
  return c;
}

// The sight mask of `host` and its world-to-grid map: what the GPU kernel reads.
kernels::SightGrid sight_grid(const PluginHost& host) {
  const OccupancyGrid& g = host.grid_scene()->grid();
  return {{host.sight_mask().data(), g.width(), g.height()},
          {g.origin().x, g.origin().y, std::cos(g.origin().yaw), std::sin(g.origin().yaw), g.resolution()}};
}

// The host's evaluation of the declared primitives equals the plugin's own
// evaluate bit for bit, and so does the kernels' CPU loop with the exact
// traversal over the sight mask (the GPU kernel's inputs).
void expect_same_values(const PluginHost& host, const ScoringPlugin& plugin, const std::vector<double>& coords,
                        std::size_t* positives) {
  ASSERT_NE(plugin.primitives(), nullptr) << plugin.template_name() << " declares no primitives";
  const std::vector<float> want = through_plugin(plugin, coords);
  const std::size_t n = coords.size() / 2, f = plugin.function_count();
  std::vector<float> own(want.size(), -1.0f), twin(want.size(), -1.0f);
  plugin.evaluate_callback(coords, 2, 0, f, own.data(), n);
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = coords[2 * i], y[i] = coords[2 * i + 1];
  const kernels::SightGrid grid = sight_grid(host);
  const kernels::GridSight sight(grid);
  kernels::score_primitives(plugin.primitives()->program(), 0, f, x.data(), y.data(), n, twin.data(), n, &sight);
  for (std::size_t k = 0; k < want.size(); ++k) {
    ASSERT_EQ(std::memcmp(&want[k], &own[k], sizeof(float)), 0)
        << plugin.template_name() << " function " << k / n << " at (" << coords[2 * (k % n)] << ", "
        << coords[2 * (k % n) + 1] << "): host " << want[k] << ", plugin " << own[k];
    ASSERT_EQ(std::memcmp(&twin[k], &own[k], sizeof(float)), 0)
        << plugin.template_name() << " function " << k / n << " at (" << coords[2 * (k % n)] << ", "
        << coords[2 * (k % n) + 1] << "): sight-mask twin " << twin[k] << ", plugin " << own[k];
    *positives += want[k] > 0.0f && want[k] < 1.0f ? 1 : 0;
  }
}

TEST(DeviceTwins, RingAndZoneTwinsEqualThePluginsOnASyntheticMap) {
  // 12 m x 9 m at 0.05 m, walls and pillars, rotated origin: every step of the world-to-grid map matters.
  const OccupancyGrid grid = test::make_grid(
      240, 180, 0.05, {{0, 90, 200, 93}, {120, 0, 123, 70}, {60, 30, 66, 36}, {150, 120, 170, 124}, {30, 140, 34, 175}},
      {-2.0, 1.0, 0.3});
  const GridCollisionChecker checker(grid);
  const PluginHost host(&checker, ".");
  double lo[2], hi[2];
  grid.world_bounds(lo, hi);
  Rng rng(21);
  std::vector<std::array<double, 2>> centres;
  std::string rings = "instances: [", hard = "hard_regions: [", soft = "soft_regions: [";
  for (int k = 0; k < 12; ++k) {
    double x, y;
    // Centres at cell corners of the grid frame for some: the lattice ties the reference data has.
    grid.grid_to_world(k % 3 == 0 ? double(20 + 17 * k) : 20.5 + 17 * k, k % 3 == 0 ? 100.0 : 40.25 + 9 * k, x, y);
    centres.push_back({x, y});
    const std::string rec = "{name: c" + std::to_string(k) + ", x: " + std::to_string(x) + ", y: " + std::to_string(y);
    rings += (k ? ", " : "") + rec + ", radius: 1.3, std_dev: 0.3}";
    (k % 2 ? hard : soft) += std::string(k > 1 ? ", " : "") + rec + ", radius: " + std::to_string(0.1 + 0.1 * k) +
                             ", std_dev: " + std::to_string(0.05 + 0.03 * k) + "}";
  }
  const auto ring =
      std::make_unique<ActivityPlugin>(registry().find(PluginKind::activity, "ring", plugin_file("ring")), "rings",
                                       test::yaml_value(rings + "]"), host, "test.yaml: activities[0]");
  const auto zone = std::make_unique<PreferencePlugin>(
      registry().find(PluginKind::preference, "zone", plugin_file("zone")), "zones",
      test::yaml_value("{" + hard + "], " + soft + "]}"), host, "test.yaml: preferences[0]");
  const std::vector<double> coords = points_near(rng, centres, lo, hi, 6000);
  std::size_t fractional = 0;
  expect_same_values(host, *ring, coords, &fractional);
  expect_same_values(host, *zone, coords, &fractional);
  EXPECT_GT(fractional, 100u) << "soft zones must produce values strictly between 0 and 1";
  // The walls must block the sight often, else line of sight is not tested.
  const std::vector<float> with_sight = through_plugin(*ring, coords);
  std::vector<double> x, y;
  for (std::size_t i = 0; i < coords.size(); i += 2) x.push_back(coords[i]), y.push_back(coords[i + 1]);
  std::vector<double> cx, cy, radius(centres.size(), 1.3), std_dev(centres.size(), 0.3);
  for (const auto& c : centres) cx.push_back(c[0]), cy.push_back(c[1]);
  std::vector<float> in_ring(with_sight.size());
  kernels::score_rings(x.data(), y.data(), x.size(),
                       {cx.data(), cy.data(), radius.data(), std_dev.data(), cx.size(), false}, nullptr, in_ring.data(),
                       x.size());
  std::size_t inside = 0, blocked = 0;
  for (std::size_t k = 0; k < in_ring.size(); ++k) {
    inside += in_ring[k] > 0.0f;
    blocked += in_ring[k] > 0.0f && with_sight[k] == 0.0f;
  }
  EXPECT_GT(blocked, inside / 20) << inside << " in a ring, " << blocked << " of them without sight";
  EXPECT_LT(blocked, inside / 2);
}

TEST(DeviceTwins, RingAndZoneTwinsEqualThePluginsOnTheReferenceHouse) {
  TAWS_REQUIRE_DATASET();
  const auto robis = test::robis_dir();
  const RosMap map = load_ros_map(robis / "maps" / "simple_house.yaml");
  const GridCollisionChecker checker(map.grid);
  const PluginHost host(&checker, robis);
  const auto ring = std::make_unique<ActivityPlugin>(
      registry().find(PluginKind::activity, "ring", plugin_file("ring")), "doughnuts",
      test::yaml_value("instances: {file: object_config/simple_house_40doughnuts_variant00.yaml}"), host,
      "test.yaml: activities[0]");
  const auto zone = std::make_unique<PreferencePlugin>(
      registry().find(PluginKind::preference, "zone", plugin_file("zone")), "doors",
      test::yaml_value("{hard_regions: {file: prefs/prefs_doors.yaml}, soft_regions: {file: prefs/prefs_doors.yaml}}"),
      host, "test.yaml: preferences[0]");
  std::vector<std::array<double, 2>> centres;
  for (const auto& a : ring->activities()) centres.push_back({a.anchor[0], a.anchor[1]});
  double lo[2], hi[2];
  map.grid.world_bounds(lo, hi);
  Rng rng(3);
  const std::vector<double> coords = points_near(rng, centres, lo, hi, 20000);
  std::size_t fractional = 0;
  expect_same_values(host, *ring, coords, &fractional);
  expect_same_values(host, *zone, coords, &fractional);
}

// Every family of the built-in plugins declares its functions: gaussian rings,
// sectors, and the general regions of zone (discs, rings, polygons; epsilon and
// smooth), all equal to the plugins' own values.
TEST(DeviceTwins, EveryBuiltInFamilyIsScoredByThePrimitives) {
  const OccupancyGrid grid = test::make_grid(100, 80, 0.1, {{40, 0, 43, 50}});
  const GridCollisionChecker checker(grid);
  const PluginHost host(&checker, ".");
  const auto gaussian = std::make_unique<ActivityPlugin>(
      registry().find(PluginKind::activity, "ring", plugin_file("ring")), "g",
      test::yaml_value("{profile: gaussian, instances: [{name: a, x: 3, y: 3}, {name: b, x: 6, y: 2, radius: 0.5}]}"),
      host, "test.yaml: activities[0]");
  const auto sector = std::make_unique<ActivityPlugin>(
      registry().find(PluginKind::activity, "sector", plugin_file("ring")), "s",
      test::yaml_value("{instances: [{name: a, x: 5, y: 4, radius: 1.5, std_dev: 0.3, angle: 2.5, arclen: 2.5},"
                       " {name: b, x: 2, y: 6, angle: -3, arclen: 6.283185307179586}]}"),
      host, "test.yaml: activities[1]");
  const auto regions = std::make_unique<PreferencePlugin>(
      registry().find(PluginKind::preference, "zone", plugin_file("zone")), "p",
      test::yaml_value(
          "regions: [{name: r, kind: hard, shape: polygon, points: [1, 1, 4, 1.5, 3, 4]},"
          " {name: s, kind: soft, shape: polygon, points: [5, 5, 9, 5, 9, 7, 5, 7], profile: smooth,"
          "  std_dev: 0.5, epsilon: 0.3},"
          " {name: t, kind: soft, shape: ring, x: 7, y: 3, inner: 0.5, outer: 1.5},"
          " {name: u, kind: soft, shape: disc, x: 2, y: 6, radius: 1, profile: smooth, std_dev: 0.2},"
          " {name: v, kind: soft, shape: disc, x: 8, y: 1, radius: 0.4, profile: reference, std_dev: 0.3}]"),
      host, "test.yaml: preferences[0]");
  Rng rng(17);
  std::vector<double> coords;
  for (int i = 0; i < 8000; ++i) coords.insert(coords.end(), {rng.uniform(-0.5, 10.5), rng.uniform(-0.5, 8.5)});
  std::size_t fractional = 0;
  expect_same_values(host, *gaussian, coords, &fractional);
  expect_same_values(host, *sector, coords, &fractional);
  expect_same_values(host, *regions, coords, &fractional);
  EXPECT_GT(fractional, 1000u);
}

}  // namespace
}  // namespace taws
