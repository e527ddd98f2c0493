// Every GPU kernel against its CPU twin on random inputs: Floyd–Warshall
// within 1e-5 relative (its sums may associate differently), the fixed-point
// form, the batched rows, segment checks and ring scores exactly, soft zones
// to one float ulp (CUDA's exp is not glibc's). Each test skips with a
// message where no GPU is present; DeviceTwinTest checks the twins themselves.
// The last tests take the engine's own GPU paths (GridCollisionChecker,
// TravelCosts, RoadmapScores with device cuda) against its CPU paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "kernels/DeviceInputs.h"
#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/kernels/Device.h"
#include "taws/kernels/MinPlus.h"
#include "taws/map/MapGenerator.h"
#include "taws/paths/TravelCosts.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/RoadmapScores.h"
#include "taws/plugins/ScorePrimitives.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace taws {
namespace {

using test::kInf;

#define TAWS_REQUIRE_GPU()                                                                               \
  do {                                                                                                   \
    if (kernels::cuda_device_count() == 0)                                                               \
      GTEST_SKIP() << "no CUDA device (" << kernels::cuda_device_description() << "); GPU path not run"; \
  } while (0)

// Relative agreement, with +inf exactly where the other has it.
void expect_close(const std::vector<float>& got, const std::vector<float>& want, std::size_t n, std::size_t ld,
                  const std::string& what) {
  constexpr double kRelative = 1e-5;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const float g = got[i * ld + j], w = want[i * ld + j];
      if (w == kInf || g == kInf) {
        ASSERT_EQ(g, w) << what << " (" << i << ", " << j << ")";
        continue;
      }
      ASSERT_LE(std::abs(double(g) - double(w)), kRelative * std::max(1.0, std::abs(double(w))))
          << what << " (" << i << ", " << j << "): gpu " << g << ", cpu " << w;
    }
}

TEST(Cuda, AutoSelectsTheGpuWhenOneIsPresent) {
  TAWS_REQUIRE_GPU();
  std::string note, error;
  EXPECT_EQ(kernels::select_device("auto", &note, &error), kernels::DeviceKind::cuda);
  EXPECT_EQ(kernels::select_device("cuda", &note, &error), kernels::DeviceKind::cuda);
  EXPECT_TRUE(error.empty()) << error;
  RecordProperty("device", kernels::cuda_device_description());
}

TEST(Cuda, FloydWarshallMatchesTheCpuAcrossTileEdges) {
  TAWS_REQUIRE_GPU();
  Rng rng(1);
  for (std::size_t n : {1u, 2u, 63u, 64u, 65u, 130u, 257u, 1000u}) {
    const test::CsrGraph g = test::random_graph(rng, n, 8);
    const std::size_t ld = n + 3;  // the host matrix is not tile-aligned
    std::vector<float> cpu = test::dense_costs(g, ld), gpu = cpu;
    kernels::floyd_warshall(cpu.data(), n, ld);
    std::string error;
    kernels::CudaTiming timing;
    ASSERT_TRUE(kernels::floyd_warshall_cuda(gpu.data(), n, ld, &error, &timing)) << error;
    expect_close(gpu, cpu, n, ld, "n = " + std::to_string(n));
    EXPECT_GE(timing.total_ms, timing.kernel_ms);
  }
}

TEST(Cuda, FixedPointFloydWarshallWithDpxEqualsTheCpuExactly) {
  TAWS_REQUIRE_GPU();
  Rng rng(2);
  for (std::size_t n : {5u, 64u, 200u, 513u}) {
    const test::CsrGraph g = test::random_graph(rng, n, 6);
    std::vector<std::int32_t> cpu(n * n, kernels::kFixedInfinity);
    for (std::size_t i = 0; i < n; ++i) {
      cpu[i * n + i] = 0;
      for (std::uint64_t k = g.offsets[i]; k < g.offsets[i + 1]; ++k)
        cpu[i * n + g.targets[k]] = std::int32_t(g.weights[k] * 1e6f);
    }
    std::vector<std::int32_t> gpu = cpu;
    kernels::floyd_warshall_fixed(cpu.data(), n, n);
    std::string error;
    ASSERT_TRUE(kernels::floyd_warshall_fixed_cuda(gpu.data(), n, n, &error)) << error;
    ASSERT_EQ(gpu, cpu) << "n = " << n;
  }
}

TEST(Cuda, BatchedRowsEqualDijkstraBitForBitInSharedAndGlobalMemory) {
  TAWS_REQUIRE_GPU();
  Rng rng(3);
  // 3000 nodes keep the row in shared memory; 60 000 do not (6 bytes per node > 227 KiB).
  for (std::size_t n : {3000u, 60000u}) {
    const test::CsrGraph g = test::random_graph(rng, n, 10);
    const kernels::CsrView view = g.view();
    std::vector<std::uint32_t> sources;
    for (std::size_t k = 0; k < 40; ++k) sources.push_back(std::uint32_t(rng.below(n)));
    sources.push_back(96);  // isolated
    const std::size_t ld = n + 1;
    std::vector<float> cpu(sources.size() * ld, -1.0f), gpu = cpu;
    kernels::multi_source_shortest_paths(view, sources.data(), sources.size(), cpu.data(), ld);
    std::string error;
    ASSERT_TRUE(kernels::multi_source_shortest_paths_cuda(view, sources.data(), sources.size(), gpu.data(), ld, &error))
        << error;
    for (std::size_t k = 0; k < sources.size(); ++k)
      ASSERT_EQ(std::memcmp(gpu.data() + k * ld, cpu.data() + k * ld, n * sizeof(float)), 0)
          << "n = " << n << ", source " << sources[k];
    for (std::size_t k = 0; k < sources.size(); ++k) ASSERT_EQ(gpu[k * ld + n], -1.0f) << "padding written";
  }
}

TEST(Cuda, SegmentChecksEqualTheCpuTraversalExactly) {
  TAWS_REQUIRE_GPU();
  Rng rng(4);
  for (const auto& [w, h] : {std::pair<std::uint32_t, std::uint32_t>{97, 61}, {1024, 777}}) {
    const std::vector<std::uint8_t> mask = test::random_mask(rng, w, h, int(w * h / 60) + 1);
    const std::vector<double> segs = test::random_segments(rng, w, h, 1 << 18, 40.0);
    const std::size_t n = segs.size() / 4;
    std::string error;
    const kernels::CudaGrid grid({mask.data(), w, h}, &error);
    ASSERT_TRUE(grid.valid()) << error;
    for (bool exempt : {false, true}) {
      std::vector<std::uint8_t> cpu(n), gpu(n, 7);
      kernels::segments_clear({mask.data(), w, h}, segs.data(), n, cpu.data(), exempt);
      ASSERT_TRUE(kernels::segments_clear_cuda(grid, segs.data(), n, gpu.data(), exempt, &error)) << error;
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(gpu[i], cpu[i]) << w << "x" << h << " segment " << i << " exempt " << exempt;
    }
  }
}

TEST(Cuda, RingScoresWithLineOfSightEqualTheCpuExactly) {
  TAWS_REQUIRE_GPU();
  Rng rng(5);
  constexpr std::uint32_t kW = 400, kH = 300;
  constexpr double kResolution = 0.05;
  const std::vector<std::uint8_t> occupied = test::random_mask(rng, kW, kH, 900);
  const kernels::SightGrid sight{{occupied.data(), kW, kH}, {-1.0, 0.5, std::cos(0.2), std::sin(0.2), kResolution}};
  const test::Points p = test::random_points(rng, 50000, 18.0);
  const test::RingArrays r = test::random_rings(rng, 40, 18.0);
  for (bool los : {false, true}) {
    const std::size_t stride = p.x.size() + 5;
    std::vector<float> cpu(r.cx.size() * stride, -1.0f), gpu = cpu;
    kernels::score_rings(p.x.data(), p.y.data(), p.x.size(), r.rings(los), &sight, cpu.data(), stride);
    std::string error;
    ASSERT_TRUE(
        kernels::score_rings_cuda(p.x.data(), p.y.data(), p.x.size(), r.rings(los), &sight, gpu.data(), stride, &error))
        << error;
    ASSERT_EQ(std::memcmp(gpu.data(), cpu.data(), cpu.size() * sizeof(float)), 0) << "line of sight " << los;
  }
}

TEST(Cuda, ZoneScoresEqualTheCpuHardExactlySoftToOneUlp) {
  TAWS_REQUIRE_GPU();
  Rng rng(6);
  const test::Points p = test::random_points(rng, 100000, 15.0);
  const test::RingArrays r = test::random_rings(rng, 24, 15.0);
  const std::size_t n = p.x.size();
  std::vector<float> cpu(r.cx.size() * n), gpu(cpu.size(), -1.0f);
  kernels::score_zones(p.x.data(), p.y.data(), n, r.zones(), cpu.data(), n);
  std::string error;
  ASSERT_TRUE(kernels::score_zones_cuda(p.x.data(), p.y.data(), n, r.zones(), gpu.data(), n, &error)) << error;
  std::size_t off_by_one_ulp = 0;
  for (std::size_t k = 0; k < cpu.size(); ++k) {
    if (r.hard[k / n] || cpu[k] == 1.0f) {
      ASSERT_EQ(gpu[k], cpu[k]) << "zone " << k / n << ", point " << k % n;
    } else if (gpu[k] != cpu[k]) {
      ASSERT_EQ(std::nextafter(cpu[k], gpu[k]), gpu[k]) << "zone " << k / n << ", point " << k % n;
      ++off_by_one_ulp;
    }
  }
  RecordProperty("soft_values_off_by_one_ulp", int(off_by_one_ulp));
}

TEST(Cuda, MinPlusPeakIsMeasured) {
  TAWS_REQUIRE_GPU();
  for (bool fixed : {false, true}) {
    double rate = 0.0;
    std::string error;
    ASSERT_TRUE(kernels::cuda_minplus_peak(&rate, fixed, &error)) << error;
    EXPECT_GT(rate, 1e11) << (fixed ? "dpx" : "float");
  }
}

// ------------------------------------- the engine's GPU paths vs its CPU paths -- //

GeneratedMap factory_map(double side, std::uint64_t seed) {
  MapGeneratorParams p;
  p.style = MapStyle::factory;
  p.width_m = side;
  p.height_m = side;
  p.seed = seed;
  return generate_map(p);
}

TEST(Cuda, EngineSegmentChecksOnTheGpuEqualTheCpuAwayFromCellCorners) {
  TAWS_REQUIRE_GPU();
  const GeneratedMap map = factory_map(40.0, 4);
  const OccupancyGrid& g = map.grid;
  const GridCollisionChecker cpu(g, {0.2, false, kernels::DeviceKind::cpu});
  const GridCollisionChecker gpu(g, {0.2, false, kernels::DeviceKind::cuda});
  std::string error;
  ASSERT_TRUE(kernels::CudaGrid({gpu.inflated_mask().data(), g.width(), g.height()}, &error).valid()) << error;
  Rng rng(8);
  double lo[2], hi[2];
  g.world_bounds(lo, hi);
  std::vector<double> from, to;
  constexpr std::size_t kSegments = 1 << 16;  // far above the GPU's minimum batch
  while (from.size() < 2 * kSegments) {
    const double x0 = rng.uniform(lo[0], hi[0]), y0 = rng.uniform(lo[1], hi[1]);
    const double a = rng.uniform(0, 2 * std::numbers::pi), l = rng.uniform(0, 3.0);
    const double x1 = x0 + l * std::cos(a), y1 = y0 + l * std::sin(a);
    if (!cpu.point_free(x0, y0) || !cpu.point_free(x1, y1)) continue;
    from.insert(from.end(), {x0, y0});
    to.insert(to.end(), {x1, y1});
  }
  std::vector<std::uint8_t> want(kSegments), got(kSegments, 7);
  cpu.check_motions(from, to, want);
  gpu.check_motions(from, to, got);
  std::size_t blocked = 0, corner_cases = 0;
  for (std::size_t i = 0; i < kSegments; ++i) {
    blocked += !want[i];
    if (got[i] == want[i]) continue;
    double gx0, gy0, gx1, gy1;
    g.world_to_grid(from[2 * i], from[2 * i + 1], gx0, gy0);
    g.world_to_grid(to[2 * i], to[2 * i + 1], gx1, gy1);
    ASSERT_TRUE(test::near_lattice_corner(gx0, gy0, gx1, gy1, 1e-3))
        << "segment " << i << ": gpu " << int(got[i]) << ", cpu " << int(want[i]);
    ++corner_cases;
  }
  EXPECT_GT(blocked, kSegments / 20);
  EXPECT_LT(blocked, kSegments - kSegments / 20);
  RecordProperty("corner_cases", int(corner_cases));
}

TEST(Cuda, EngineTravelCostsOnTheGpuEqualTheCpu) {
  TAWS_REQUIRE_GPU();
  const GeneratedMap map = factory_map(30.0, 6);
  const GridCollisionChecker checker(map.grid, {0.2, false});
  double start[2];
  ASSERT_TRUE(checker.nearest_free_point(15.0, 15.0, start[0], start[1]));
  BatchParams b;
  b.nodes = 3000;
  const Roadmap r = build_batch_roadmap(checker, start, b);
  for (ApspMethod method : {ApspMethod::dijkstra, ApspMethod::floyd_warshall}) {
    TravelCostOptions o;
    o.method = method;
    const TravelCosts cpu(r, o);
    o.device = kernels::DeviceKind::cuda;
    const TravelCosts gpu(r, o);
    ASSERT_EQ(gpu.device(), kernels::DeviceKind::cuda) << to_string(method) << ": the GPU path fell back";
    for (NodeId i = 0; i < r.size(); ++i)
      for (NodeId j = 0; j < r.size(); ++j) {
        const float c = cpu.cost(i, j), d = gpu.cost(i, j);
        if (method == ApspMethod::dijkstra || c == kInf) {
          ASSERT_EQ(std::memcmp(&c, &d, sizeof c), 0) << to_string(method) << " " << i << " -> " << j;
        } else {
          ASSERT_LE(std::abs(double(c) - double(d)), 1e-5 * std::max(1.0, double(c))) << i << " -> " << j;
        }
      }
  }
}

// Soft values (profiles with exp) may differ by one float ulp: CUDA's exp is not glibc's.
void expect_gpu_values(const std::vector<float>& got, const std::vector<float>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    if (got[k] != want[k]) {
      ASSERT_EQ(std::nextafter(want[k], got[k]), got[k])
          << what << " value " << k << ": gpu " << got[k] << ", cpu " << want[k];
    }
  }
}

TEST(Cuda, DeclaredPrimitivesOnTheGpuEqualTheCpu) {
  TAWS_REQUIRE_GPU();
  MapGeneratorParams p;
  p.style = MapStyle::house;
  p.width_m = 13.0;
  p.height_m = 10.75;
  p.seed = 2;
  const GeneratedMap map = generate_map(p);
  const GridCollisionChecker checker(map.grid);
  const PluginHost host(&checker, ".");
  PluginRegistry registry;
  Rng rng(12);
  double lo[2], hi[2];
  map.grid.world_bounds(lo, hi);
  std::string rings = "instances: [", sectors = "instances: [", hard = "hard_regions: [", soft = "soft_regions: [";
  for (int k = 0; k < 16; ++k) {
    const std::string rec = "{name: c" + std::to_string(k) + ", x: " + std::to_string(rng.uniform(lo[0], hi[0])) +
                            ", y: " + std::to_string(rng.uniform(lo[1], hi[1]));
    rings += (k ? ", " : "") + rec + "}";
    sectors += (k ? ", " : "") + rec + ", angle: " + std::to_string(rng.uniform(-3.0, 3.0)) + "}";
    (k % 2 ? hard : soft) += std::string(k > 1 ? ", " : "") + rec + ", radius: 0.3, std_dev: 0.25}";
  }
  const std::string regions =
      "regions: [{name: r, kind: hard, shape: polygon, points: [1, 1, 4, 1.5, 3, 4]},"
      " {name: s, kind: soft, shape: polygon, points: [5, 5, 9, 5, 9, 7, 5, 7], profile: smooth, std_dev: 0.5},"
      " {name: t, kind: soft, shape: ring, x: 7, y: 3, inner: 0.5, outer: 1.5}]";
  const ActivityPlugin ring(registry.find(PluginKind::activity, "ring"), "rings", test::yaml_value(rings + "]"), host,
                            "test.yaml: activities[0]");
  const ActivityPlugin gaussian(registry.find(PluginKind::activity, "ring"), "gaussian",
                                test::yaml_value("{profile: gaussian, " + rings + "]}"), host,
                                "test.yaml: activities[1]");
  const ActivityPlugin sector(registry.find(PluginKind::activity, "sector"), "sectors", test::yaml_value(sectors + "]"),
                              host, "test.yaml: activities[2]");
  const PreferencePlugin zone(registry.find(PluginKind::preference, "zone"), "zones",
                              test::yaml_value("{" + hard + "], " + soft + "], " + regions + "}"), host,
                              "test.yaml: preferences[0]");
  std::vector<double> coords, x, y;
  for (int i = 0; i < 50000; ++i) {
    x.push_back(rng.uniform(lo[0], hi[0]));
    y.push_back(rng.uniform(lo[1], hi[1]));
    coords.insert(coords.end(), {x.back(), y.back()});
  }
  const std::size_t n = x.size();
  for (const ScoringPlugin* plugin : std::vector<const ScoringPlugin*>{&ring, &gaussian, &sector, &zone}) {
    ASSERT_NE(plugin->primitives(), nullptr) << plugin->instance_name();
    const std::size_t values = plugin->function_count() * n;
    std::vector<float> want(values), got(values, -1.0f);
    plugin->evaluate(coords, 2, 0, plugin->function_count(), want.data(), n);
    std::string error;
    ASSERT_TRUE(plugin->primitives()->evaluate_cuda(x.data(), y.data(), n, got.data(), n, &error)) << error;
    if (plugin == &ring || plugin == &sector) {
      ASSERT_EQ(std::memcmp(got.data(), want.data(), values * sizeof(float)), 0) << plugin->instance_name();
    } else {
      expect_gpu_values(got, want, plugin->instance_name());
    }
  }
  // The engine's whole-roadmap scoring on the GPU against the CPU.
  double start[2];
  ASSERT_TRUE(checker.nearest_free_point(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), start[0], start[1]));
  BatchParams bp;
  bp.nodes = 3000;
  const Roadmap roadmap = build_batch_roadmap(checker, start, bp);
  const ActivityPlugin* activities[] = {&ring, &sector};
  const PreferencePlugin* preferences[] = {&zone};
  const RoadmapScores cpu = RoadmapScores::compute(roadmap, activities, preferences, kernels::DeviceKind::cpu);
  const RoadmapScores gpu = RoadmapScores::compute(roadmap, activities, preferences, kernels::DeviceKind::cuda);
  for (std::size_t a = 0; a < cpu.activities().size(); ++a) {
    ASSERT_EQ(cpu.activity_nodes(a).size(), gpu.activity_nodes(a).size()) << "activity " << a;
  }
  for (NodeId v = 0; v < roadmap.size(); ++v) ASSERT_EQ(cpu.may_dwell(v), gpu.may_dwell(v)) << "node " << v;
}

}  // namespace
}  // namespace taws
