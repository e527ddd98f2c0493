// The path to very large roadmaps: batch roadmaps of 1 000 to 100 000 nodes on a
// large generated factory (200 m x 200 m at 0.05 m, 16 M cells) with 2 threads
// (the sizes between feed the scaling plot of perf_report).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "PerfSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/map/MapGenerator.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace {

using namespace taws;

constexpr double kSide = 200.0;

struct Large {
  GeneratedMap map;
  std::unique_ptr<GridCollisionChecker> checker;
  double start[2];
};

const Large& large() {
  static const Large* l = [] {
    MapGeneratorParams p;
    p.style = MapStyle::factory;
    p.width_m = kSide;
    p.height_m = kSide;
    p.seed = 3;
    auto* out = new Large{generate_map(p), nullptr, {0, 0}};
    out->checker = std::make_unique<GridCollisionChecker>(out->map.grid, GridCollisionOptions{0.2, false});
    if (!out->checker->nearest_free_point(kSide / 2, kSide / 2, out->start[0], out->start[1])) std::abort();
    return out;
  }();
  return *l;
}

void BM_LargeBatchRoadmap(benchmark::State& state) {
  const Large& l = large();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  BatchParams p;
  p.nodes = std::size_t(state.range(0));
  p.k = 10;
  std::size_t nodes = 0, edges = 0, checks = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const Roadmap r = build_batch_roadmap(*l.checker, l.start, p);
    nodes = r.size();
    edges = r.edge_count();
    checks = r.provenance.motion_checks;
    seconds = r.provenance.build_seconds;
    benchmark::DoNotOptimize(r.targets().data());
  }
  state.counters["nodes"] = double(nodes);
  state.counters["edges"] = double(edges);
  state.counters["nodes_per_s"] = double(nodes) / seconds;
  state.counters["segment_checks_per_s"] = double(checks) / seconds;
  state.counters["peak_rss_mib"] = double(perf::peak_rss_bytes()) / (1024.0 * 1024.0);
  state.counters["map_cells"] = double(l.map.grid.cell_count());
  state.counters["wall_primitives"] = double(l.checker->wall_count());
}

BENCHMARK(BM_LargeBatchRoadmap)
    ->ArgName("nodes")
    ->Arg(1000)
    ->Arg(3000)
    ->Arg(10000)
    ->Arg(30000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// Generating a 500 m x 500 m factory (10 000 x 10 000 cells, one connected free
// space, > 1 000 machines): the target is a few seconds, cold, one thread.
void BM_GenerateFactory500m(benchmark::State& state) {
  MapGeneratorParams p;
  p.style = MapStyle::factory;
  p.width_m = 500.0;
  p.height_m = 500.0;
  p.seed = 1;
  std::size_t machines = 0, cells = 0;
  for (auto _ : state) {
    const GeneratedMap m = generate_map(p);
    machines = m.machines.size();
    cells = m.grid.cell_count();
    benchmark::DoNotOptimize(m.grid.states().data());
  }
  state.counters["machines"] = double(machines);
  state.counters["cells_per_s"] = benchmark::Counter(double(cells), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_GenerateFactory500m)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
