// Segment checks on the reference house: the engine's batched motion validity
// against a raw Embree rtcOccluded1 loop over the same scene and segments.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>

#include "PerfSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Random.h"
#include "taws/map/MapIO.h"

namespace {

using namespace taws;

// Segments like roadmap edges: both ends free, up to 2 m long.
constexpr std::size_t kSegments = 1 << 20;
constexpr double kMaxLength = 2.0;

struct Scene {
  std::unique_ptr<RosMap> map;
  std::unique_ptr<GridCollisionChecker> checker;
  std::vector<double> from, to;  // world frame, for the engine
  std::vector<float> org, dir;   // grid frame, for raw Embree
  std::vector<std::uint8_t> out;
};

Scene* scene() {
  static Scene* s = [] {
    const auto path = perf::house_map_path();
    if (path.empty()) return static_cast<Scene*>(nullptr);
    auto* sc = new Scene;
    sc->map = std::make_unique<RosMap>(load_ros_map(path));
    sc->checker = std::make_unique<GridCollisionChecker>(sc->map->grid);
    Rng rng(1);
    double lo[2], hi[2];
    sc->map->grid.world_bounds(lo, hi);
    while (sc->from.size() < 2 * kSegments) {
      const double x0 = rng.uniform(lo[0], hi[0]), y0 = rng.uniform(lo[1], hi[1]);
      const double a = rng.uniform(0, 6.283185307179586), l = rng.uniform(0, kMaxLength);
      const double x1 = x0 + l * std::cos(a), y1 = y0 + l * std::sin(a);
      if (!sc->checker->point_free(x0, y0) || !sc->checker->point_free(x1, y1)) continue;
      sc->from.insert(sc->from.end(), {x0, y0});
      sc->to.insert(sc->to.end(), {x1, y1});
      double gx0, gy0, gx1, gy1;
      sc->map->grid.world_to_grid(x0, y0, gx0, gy0);
      sc->map->grid.world_to_grid(x1, y1, gx1, gy1);
      sc->org.insert(sc->org.end(), {float(gx0), float(gy0)});
      sc->dir.insert(sc->dir.end(), {float(gx1 - gx0), float(gy1 - gy0)});
    }
    sc->out.resize(kSegments);
    return sc;
  }();
  return s;
}

void BM_RawEmbreeOccluded1(benchmark::State& state) {
  Scene* sc = scene();
  if (!sc) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(0)));
  const RTCScene rtc = sc->checker->scene();
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, kSegments, 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i < r.end(); ++i) {
                          sc->out[i] = embree_segment_clear(rtc, sc->org[2 * i], sc->org[2 * i + 1], 0.0f,
                                                            sc->dir[2 * i], sc->dir[2 * i + 1], 0.0f);
                        }
                      });
    benchmark::DoNotOptimize(sc->out.data());
  }
  state.counters["segments_per_s"] =
      benchmark::Counter(double(kSegments), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_EngineCheckMotions(benchmark::State& state) {
  Scene* sc = scene();
  if (!sc) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(0)));
  for (auto _ : state) {
    sc->checker->check_motions(sc->from, sc->to, sc->out);
    benchmark::DoNotOptimize(sc->out.data());
  }
  std::size_t valid = 0;
  for (auto v : sc->out) valid += v;
  state.counters["segments_per_s"] =
      benchmark::Counter(double(kSegments), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["valid_fraction"] = double(valid) / double(kSegments);
  state.counters["wall_primitives"] = double(sc->checker->wall_count());
}

BENCHMARK(BM_RawEmbreeOccluded1)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EngineCheckMotions)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
