// The GPU back end side by side with the CPU path, in the same run:
//   CudaMinPlusPeak/<form>          the GPU's min-plus register peak (independent add + min chains)
//   CudaFloydWarshall/nodes/<form>  blocked Floyd–Warshall: Gminplus_per_s over the kernels, peak_fraction of
//                                   the peak above (float: fminf(a + b, c); dpx: int32 __viaddmin_s32)
//   CpuFloydWarshall/nodes          the CPU kernel on the same matrix
//   CudaAllPairs / CpuAllPairs      TravelCosts of a 10 000-node batch roadmap, end to end
//   CudaSegments / CpuSegments*     segment checks on a 200 m x 200 m generated factory (16 M cells)
//   CudaScoring / CpuScoring*       40 rings with line of sight + 12 zones at 100 000 configurations
// GPU benchmarks report wall time (transfers included) and kernel_ms (kernels
// alone, device-resident data). Without a GPU they skip with a message; the
// CPU ones always run. Needs no dataset: every input is generated.
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "PerfSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Random.h"
#include "taws/core/Yaml.h"
#include "taws/kernels/Device.h"
#include "taws/kernels/MinPlus.h"
#include "taws/map/MapGenerator.h"
#include "taws/paths/TravelCosts.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace {

using namespace taws;
constexpr float kInf = std::numeric_limits<float>::infinity();

bool gpu_or_skip(benchmark::State& state) {
  if (kernels::cuda_device_count() > 0) return true;
  static const std::string why = "no CUDA device: " + kernels::cuda_device_description();
  state.SkipWithError(why.c_str());
  return false;
}

// -------------------------------------------------------- min-plus peak -- //

double measured_peak(bool fixed) {
  static double peaks[2] = {0.0, 0.0};
  double& p = peaks[fixed ? 1 : 0];
  if (p == 0.0 && kernels::cuda_device_count() > 0) kernels::cuda_minplus_peak(&p, fixed, nullptr);
  return p;
}

void BM_CudaMinPlusPeak(benchmark::State& state, bool fixed) {
  if (!gpu_or_skip(state)) return;
  double rate = 0.0;
  for (auto _ : state) {
    std::string error;
    if (!kernels::cuda_minplus_peak(&rate, fixed, &error)) return state.SkipWithError(error.c_str());
  }
  state.counters["Gminplus_per_s"] = rate * 1e-9;
  state.SetLabel(kernels::cuda_device_description());
}

// -------------------------------------------------------- Floyd–Warshall -- //

// A sparse random graph as a dense matrix: mean degree 8, weights in [1, 100).
std::vector<float> graph_matrix(std::size_t n) {
  constexpr double kDegree = 8.0;
  Rng rng(7);
  std::vector<float> d(n * n, kInf);
  for (std::size_t i = 0; i < n; ++i) {
    d[i * n + i] = 0.0f;
    for (int e = 0; e < int(kDegree); ++e) d[i * n + rng.below(n)] = float(rng.uniform(1.0, 100.0));
  }
  return d;
}

void BM_CudaFloydWarshall(benchmark::State& state, bool fixed) {
  if (!gpu_or_skip(state)) return;
  const std::size_t n = std::size_t(state.range(0));
  const std::vector<float> input = graph_matrix(n);
  std::vector<std::int32_t> fixed_input;
  if (fixed) {
    fixed_input.resize(input.size());
    // Costs in 1/1000: paths of up to ~1000 hops stay below kFixedInfinity.
    for (std::size_t i = 0; i < input.size(); ++i)
      fixed_input[i] = input[i] == kInf ? kernels::kFixedInfinity : std::int32_t(input[i] * 1000.0f);
  }
  double kernel_ms = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<float> d = input;
    std::vector<std::int32_t> di = fixed_input;
    state.ResumeTiming();
    std::string error;
    kernels::CudaTiming t;
    const bool ok = fixed ? kernels::floyd_warshall_fixed_cuda(di.data(), n, n, &error, &t)
                          : kernels::floyd_warshall_cuda(d.data(), n, n, &error, &t);
    if (!ok) return state.SkipWithError(error.c_str());
    kernel_ms = t.kernel_ms;
  }
  const double minplus = double(n) * double(n) * double(n);
  const double rate = minplus / (kernel_ms * 1e-3);
  state.counters["kernel_ms"] = kernel_ms;
  state.counters["Gminplus_per_s"] = rate * 1e-9;
  state.counters["peak_Gminplus_per_s"] = measured_peak(fixed) * 1e-9;
  state.counters["peak_fraction"] = measured_peak(fixed) > 0.0 ? rate / measured_peak(fixed) : 0.0;
}

void BM_CpuFloydWarshall(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0));
  const std::vector<float> input = graph_matrix(n);
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<float> d = input;
    state.ResumeTiming();
    kernels::floyd_warshall(d.data(), n, n);
    benchmark::DoNotOptimize(d.data());
  }
  const double minplus = double(n) * double(n) * double(n);
  state.counters["Gminplus_per_s"] = benchmark::Counter(minplus * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(kernels::to_string(kernels::best_isa()));
}

// ------------------------------------------------------------ all-pairs -- //

// A generated factory with a k = 10 batch roadmap, like the foundation's APSP anchors.
struct RoadmapSetup {
  GeneratedMap map;
  std::unique_ptr<GridCollisionChecker> checker;
  Roadmap roadmap;
};

const RoadmapSetup& roadmap_setup(std::size_t nodes) {
  static std::map<std::size_t, std::unique_ptr<RoadmapSetup>> cache;
  auto& slot = cache[nodes];
  if (!slot) {
    constexpr double kSide = 60.0;
    MapGeneratorParams p;
    p.style = MapStyle::factory;
    p.width_m = kSide;
    p.height_m = kSide;
    p.seed = 5;
    slot = std::make_unique<RoadmapSetup>();
    slot->map = generate_map(p);
    slot->checker = std::make_unique<GridCollisionChecker>(slot->map.grid, GridCollisionOptions{0.2, false});
    double start[2];
    if (!slot->checker->nearest_free_point(kSide / 2, kSide / 2, start[0], start[1])) std::abort();
    BatchParams b;
    b.nodes = nodes;
    b.k = 10;
    slot->roadmap = build_batch_roadmap(*slot->checker, start, b);
  }
  return *slot;
}

void all_pairs(benchmark::State& state, kernels::DeviceKind device, ApspMethod method) {
  if (device == kernels::DeviceKind::cuda && !gpu_or_skip(state)) return;
  const Roadmap& r = roadmap_setup(std::size_t(state.range(0))).roadmap;
  TravelCostOptions o;
  o.method = method;
  o.device = device;
  for (auto _ : state) {
    const TravelCosts costs(r, o);
    if (costs.device() != device) return state.SkipWithError("the GPU path failed; see the warning above");
    benchmark::DoNotOptimize(costs.cost(0, NodeId(r.size() - 1)));
  }
  state.counters["nodes"] = double(r.size());
  state.counters["edges"] = double(r.edge_count());
}

void BM_CudaAllPairs(benchmark::State& state, ApspMethod method) {
  all_pairs(state, kernels::DeviceKind::cuda, method);
}
// All cores, the engine's default CPU method (row-reusing Dijkstra).
void BM_CpuAllPairs(benchmark::State& state) {
  all_pairs(state, kernels::DeviceKind::cpu, ApspMethod::dijkstra);
}

// -------------------------------------------------------- segment checks -- //

constexpr std::size_t kSegments = std::size_t(1) << 22;
constexpr double kSegmentLength = 2.0;  // metres: roadmap edges

struct SegmentSetup {
  GeneratedMap map;
  std::unique_ptr<GridCollisionChecker> checker;
  std::vector<double> from, to;  // world frame, for the engine
  std::vector<double> grid;      // x0, y0, x1, y1 in grid coordinates, for the kernels
};

const SegmentSetup& segment_setup() {
  static const SegmentSetup* s = [] {
    constexpr double kSide = 200.0;
    MapGeneratorParams p;
    p.style = MapStyle::factory;
    p.width_m = kSide;
    p.height_m = kSide;
    p.seed = 3;
    auto* out = new SegmentSetup;
    out->map = generate_map(p);
    out->checker = std::make_unique<GridCollisionChecker>(out->map.grid, GridCollisionOptions{0.2, false});
    Rng rng(1);
    while (out->from.size() < 2 * kSegments) {
      const double x0 = rng.uniform(0, kSide), y0 = rng.uniform(0, kSide);
      const double a = rng.uniform(0, 2 * std::numbers::pi), l = rng.uniform(0, kSegmentLength);
      const double x1 = x0 + l * std::cos(a), y1 = y0 + l * std::sin(a);
      if (!out->checker->point_free(x0, y0) || !out->checker->point_free(x1, y1)) continue;
      out->from.insert(out->from.end(), {x0, y0});
      out->to.insert(out->to.end(), {x1, y1});
      double g[4];
      out->map.grid.world_to_grid(x0, y0, g[0], g[1]);
      out->map.grid.world_to_grid(x1, y1, g[2], g[3]);
      out->grid.insert(out->grid.end(), g, g + 4);
    }
    return out;
  }();
  return *s;
}

void segment_counters(benchmark::State& state, const std::vector<std::uint8_t>& out) {
  std::size_t clear = 0;
  for (auto v : out) clear += v;
  state.counters["segments_per_s"] =
      benchmark::Counter(double(kSegments), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["clear_fraction"] = double(clear) / double(kSegments);
}

void BM_CudaSegments(benchmark::State& state) {
  if (!gpu_or_skip(state)) return;
  const SegmentSetup& s = segment_setup();
  const auto& g = s.map.grid;
  std::string error;
  const kernels::CudaGrid grid({s.checker->inflated_mask().data(), g.width(), g.height()}, &error);
  if (!grid.valid()) return state.SkipWithError(error.c_str());
  std::vector<std::uint8_t> out(kSegments);
  double kernel_ms = 0.0, total_ms = 0.0;
  for (auto _ : state) {
    kernels::CudaTiming t;
    if (!kernels::segments_clear_cuda(grid, s.grid.data(), kSegments, out.data(), false, &error, &t)) {
      return state.SkipWithError(error.c_str());
    }
    kernel_ms += t.kernel_ms;
    total_ms += t.total_ms;
  }
  segment_counters(state, out);
  const double iterations = double(state.iterations());
  // Kernels alone: the segments already on the device, as in a GPU-resident pipeline.
  state.counters["kernel_ms"] = kernel_ms / iterations;
  state.counters["kernel_segments_per_s"] = double(kSegments) / (kernel_ms / iterations * 1e-3);
  state.counters["total_ms"] = total_ms / iterations;
}

// The CPU twin (the same traversal) and the engine's Embree path, all threads.
void BM_CpuSegmentsTraversal(benchmark::State& state) {
  const SegmentSetup& s = segment_setup();
  const auto& g = s.map.grid;
  std::vector<std::uint8_t> out(kSegments);
  for (auto _ : state) {
    kernels::segments_clear({s.checker->inflated_mask().data(), g.width(), g.height()}, s.grid.data(), kSegments,
                            out.data());
    benchmark::DoNotOptimize(out.data());
  }
  segment_counters(state, out);
}

void BM_CpuSegmentsEngine(benchmark::State& state) {
  const SegmentSetup& s = segment_setup();
  std::vector<std::uint8_t> out(kSegments);
  for (auto _ : state) {
    s.checker->check_motions(s.from, s.to, out);
    benchmark::DoNotOptimize(out.data());
  }
  segment_counters(state, out);
}

// --------------------------------------------------------------- scoring -- //

constexpr std::size_t kScoreNodes = 100000;
constexpr std::size_t kRings = 40, kZones = 12;

struct ScoringSetup {
  GeneratedMap map;
  std::unique_ptr<GridCollisionChecker> checker;
  std::unique_ptr<PluginRegistry> registry;
  std::unique_ptr<PluginHost> host;
  std::unique_ptr<ActivityPlugin> rings;
  std::unique_ptr<PreferencePlugin> zones;
  std::vector<double> coords, x, y;
  std::vector<double> ring_x, ring_y, ring_r, ring_s, zone_x, zone_y, zone_r, zone_s;
  std::vector<std::uint8_t> zone_hard;
  kernels::SightGrid sight;
};

// A generated house (the dataset's size) with doughnut-like rings and door-like zones on free cells.
const ScoringSetup& scoring_setup() {
  static const ScoringSetup* s = [] {
    auto* out = new ScoringSetup;
    MapGeneratorParams p;
    p.style = MapStyle::house;
    p.width_m = 13.0;
    p.height_m = 10.75;
    p.seed = 2;
    out->map = generate_map(p);
    const OccupancyGrid& g = out->map.grid;
    out->checker = std::make_unique<GridCollisionChecker>(g);
    out->registry = std::make_unique<PluginRegistry>();
    out->host = std::make_unique<PluginHost>(out->checker.get(), ".");
    Rng rng(4);
    double lo[2], hi[2];
    g.world_bounds(lo, hi);
    const auto free_point = [&](double& x, double& y) {
      do {
        x = rng.uniform(lo[0], hi[0]);
        y = rng.uniform(lo[1], hi[1]);
      } while (!out->checker->point_free(x, y));
    };
    std::string rings = "instances: [", hard = "hard_regions: [", soft = "soft_regions: [";
    for (std::size_t j = 0; j < kRings; ++j) {
      double x, y;
      free_point(x, y);
      out->ring_x.push_back(x), out->ring_y.push_back(y), out->ring_r.push_back(1.3), out->ring_s.push_back(0.3);
      rings += (j ? ", {name: d" : "{name: d") + std::to_string(j) + ", x: " + std::to_string(x) +
               ", y: " + std::to_string(y) + "}";
    }
    for (std::size_t j = 0; j < kZones; ++j) {
      double x, y;
      free_point(x, y);
      const bool is_hard = j < kZones / 2;
      out->zone_x.push_back(x), out->zone_y.push_back(y), out->zone_r.push_back(0.2), out->zone_s.push_back(0.25);
      out->zone_hard.push_back(is_hard);
      (is_hard ? hard : soft) += std::string(j % (kZones / 2) ? ", " : "") + "{name: z" + std::to_string(j) +
                                 ", x: " + std::to_string(x) + ", y: " + std::to_string(y) +
                                 ", radius: 0.2, std_dev: 0.25}";
    }
    // The kernels get the very numbers the plugins parse (the text above rounds them).
    const auto reparse = [](std::vector<double>& v) {
      for (double& a : v) a = std::stod(std::to_string(a));
    };
    for (auto* v : {&out->ring_x, &out->ring_y, &out->zone_x, &out->zone_y}) reparse(*v);
    out->rings = std::make_unique<ActivityPlugin>(out->registry->find(PluginKind::activity, "ring"), "doughnuts",
                                                  value_from_yaml(YAML::Load(rings + "]")), *out->host, "bench");
    out->zones = std::make_unique<PreferencePlugin>(out->registry->find(PluginKind::preference, "zone"), "doors",
                                                    value_from_yaml(YAML::Load("{" + hard + "], " + soft + "]}")),
                                                    *out->host, "bench");
    for (std::size_t i = 0; i < kScoreNodes; ++i) {
      double x, y;
      free_point(x, y);
      out->coords.insert(out->coords.end(), {x, y});
      out->x.push_back(x);
      out->y.push_back(y);
    }
    out->sight.occupied = {out->host->sight_mask().data(), g.width(), g.height()};
    out->sight.frame = {g.origin().x, g.origin().y, std::cos(g.origin().yaw), std::sin(g.origin().yaw), g.resolution()};
    return out;
  }();
  return *s;
}

kernels::RingSet ring_set(const ScoringSetup& s) {
  return {s.ring_x.data(), s.ring_y.data(), s.ring_r.data(), s.ring_s.data(), kRings, true};
}
kernels::ZoneSet zone_set(const ScoringSetup& s) {
  return {s.zone_x.data(), s.zone_y.data(), s.zone_r.data(), s.zone_s.data(), s.zone_hard.data(), kZones};
}

void scoring_counters(benchmark::State& state, const std::vector<float>& rings) {
  std::size_t enabled = 0;
  for (float v : rings) enabled += v > 0.0f;
  state.counters["nodes"] = double(kScoreNodes);
  state.counters["functions"] = double(kRings + kZones);
  state.counters["enabled_pairs"] = double(enabled);
}

void BM_CudaScoring(benchmark::State& state) {
  if (!gpu_or_skip(state)) return;
  const ScoringSetup& s = scoring_setup();
  std::vector<float> rings(kRings * kScoreNodes), zones(kZones * kScoreNodes);
  double kernel_ms = 0.0;
  for (auto _ : state) {
    std::string error;
    kernels::CudaTiming tr, tz;
    if (!kernels::score_rings_cuda(s.x.data(), s.y.data(), kScoreNodes, ring_set(s), &s.sight, rings.data(),
                                   kScoreNodes, &error, &tr) ||
        !kernels::score_zones_cuda(s.x.data(), s.y.data(), kScoreNodes, zone_set(s), zones.data(), kScoreNodes, &error,
                                   &tz)) {
      return state.SkipWithError(error.c_str());
    }
    kernel_ms += tr.kernel_ms + tz.kernel_ms;
  }
  scoring_counters(state, rings);
  state.counters["kernel_ms"] = kernel_ms / double(state.iterations());
}

void BM_CpuScoringTwins(benchmark::State& state) {
  const ScoringSetup& s = scoring_setup();
  std::vector<float> rings(kRings * kScoreNodes), zones(kZones * kScoreNodes);
  for (auto _ : state) {
    kernels::score_rings(s.x.data(), s.y.data(), kScoreNodes, ring_set(s), &s.sight, rings.data(), kScoreNodes);
    kernels::score_zones(s.x.data(), s.y.data(), kScoreNodes, zone_set(s), zones.data(), kScoreNodes);
  }
  scoring_counters(state, rings);
}

// The engine's CPU path: the plugins through the boundary, in parallel 1024-configuration blocks.
void BM_CpuScoringPlugins(benchmark::State& state) {
  const ScoringSetup& s = scoring_setup();
  constexpr std::size_t kBlock = 1024;
  std::vector<float> rings(kRings * kScoreNodes), zones(kZones * kScoreNodes);
  for (auto _ : state) {
    tbb::parallel_for(std::size_t(0), (kScoreNodes + kBlock - 1) / kBlock, [&](std::size_t b) {
      const std::size_t begin = b * kBlock, m = std::min(kBlock, kScoreNodes - begin);
      const std::span<const double> configs(s.coords.data() + 2 * begin, 2 * m);
      std::vector<float> buffer(std::max(kRings, kZones) * m);
      s.rings->evaluate(configs, 2, 0, kRings, buffer.data(), m);
      for (std::size_t j = 0; j < kRings; ++j)
        std::copy_n(buffer.data() + j * m, m, rings.data() + j * kScoreNodes + begin);
      s.zones->evaluate(configs, 2, 0, kZones, buffer.data(), m);
      for (std::size_t j = 0; j < kZones; ++j)
        std::copy_n(buffer.data() + j * m, m, zones.data() + j * kScoreNodes + begin);
    });
  }
  scoring_counters(state, rings);
}

// --------------------------------------------------------- registration -- //

constexpr std::int64_t kFloydNodes = 8192;
constexpr std::int64_t kCpuFloydNodes = 2048;
constexpr std::int64_t kAllPairsNodes = 10000;

BENCHMARK_CAPTURE(BM_CudaMinPlusPeak, float, false)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(BM_CudaMinPlusPeak, dpx, true)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_CAPTURE(BM_CudaFloydWarshall, float, false)
    ->ArgName("nodes")
    ->Arg(kCpuFloydNodes)
    ->Arg(kFloydNodes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_CudaFloydWarshall, dpx, true)
    ->ArgName("nodes")
    ->Arg(kCpuFloydNodes)
    ->Arg(kFloydNodes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_CpuFloydWarshall)
    ->ArgName("nodes")
    ->Arg(kCpuFloydNodes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_CudaAllPairs, dijkstra, ApspMethod::dijkstra)
    ->ArgName("nodes")
    ->Arg(kAllPairsNodes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_CudaAllPairs, floyd_warshall, ApspMethod::floyd_warshall)
    ->ArgName("nodes")
    ->Arg(kAllPairsNodes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_CpuAllPairs)
    ->ArgName("nodes")
    ->Arg(kAllPairsNodes)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_CudaSegments)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);
BENCHMARK(BM_CpuSegmentsTraversal)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_CpuSegmentsEngine)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_CudaScoring)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(20);
BENCHMARK(BM_CpuScoringTwins)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_CpuScoringPlugins)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
