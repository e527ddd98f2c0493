// Roadmap construction: the paper's expansion DPRM on the reference house, and
// the batch builder against OMPL's PRM building the same number of vertices.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>

#include "PerfSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/map/MapIO.h"
#include "taws/paths/TravelCosts.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace {

using namespace taws;
namespace ob = ompl::base;
namespace og = ompl::geometric;

struct House {
  RosMap map;
  std::unique_ptr<GridCollisionChecker> checker;
};

const House* house() {
  static const House* h = []() -> const House* {
    const auto path = perf::house_map_path();
    if (path.empty()) return nullptr;
    auto* out = new House{load_ros_map(path), nullptr};
    out->checker = std::make_unique<GridCollisionChecker>(out->map.grid);
    return out;
  }();
  return h;
}

// The reference DPRM (SPEC §3 defaults) plus its all-pairs costs: what `taws plan` pays before sampling.
void BM_ExpansionReferencePlusAllPairs(benchmark::State& state) {
  const House* h = house();
  if (!h) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(0)));
  std::size_t nodes = 0;
  for (auto _ : state) {
    const Roadmap r = build_expansion_roadmap(*h->checker, perf::kHouseStart, ExpansionParams{});
    const TravelCosts costs(r);
    nodes = r.size();
    benchmark::DoNotOptimize(costs.cost(0, 1));
  }
  state.counters["nodes"] = double(nodes);
}

void BM_TawsBatchRoadmap(benchmark::State& state) {
  const House* h = house();
  if (!h) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  BatchParams p;
  p.nodes = std::size_t(state.range(0));
  p.k = 10;
  std::size_t nodes = 0, edges = 0;
  for (auto _ : state) {
    const Roadmap r = build_batch_roadmap(*h->checker, perf::kHouseStart, p);
    nodes = r.size();
    edges = r.edge_count();
  }
  state.counters["nodes"] = double(nodes);
  state.counters["edges"] = double(edges);
  state.counters["vertices_per_s"] = benchmark::Counter(double(nodes), benchmark::Counter::kIsIterationInvariantRate);
}

// OMPL's PRM growing the same number of vertices: k = 10 nearest and a discrete
// motion validator checking every map cell along each edge.
void BM_OmplPrmRoadmap(benchmark::State& state) {
  const House* h = house();
  if (!h) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  const std::size_t target = std::size_t(state.range(0));
  const auto& b = h->checker->bounds();
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  for (int d = 0; d < 2; ++d) {
    bounds.setLow(d, b.lower[d]);
    bounds.setHigh(d, b.upper[d]);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const GridCollisionChecker* checker = h->checker.get();
  si->setStateValidityChecker([checker](const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return checker->point_free(v->values[0], v->values[1]);
  });
  si->setStateValidityCheckingResolution(h->map.grid.resolution() / space->getMaximumExtent());
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  start[0] = perf::kHouseStart[0];
  start[1] = perf::kHouseStart[1];
  goal[0] = 1.0;
  goal[1] = 1.0;
  pdef->setStartAndGoalStates(start, goal);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  std::size_t nodes = 0, edges = 0;
  for (auto _ : state) {
    state.PauseTiming();
    og::PRM prm(si);
    prm.setProblemDefinition(pdef);
    prm.setMaxNearestNeighbors(10);
    prm.setup();
    state.ResumeTiming();
    prm.growRoadmap(ob::PlannerTerminationCondition([&] { return prm.milestoneCount() >= target; }));
    nodes = prm.milestoneCount();
    edges = prm.edgeCount();
  }
  state.counters["nodes"] = double(nodes);
  state.counters["edges"] = double(edges);
  state.counters["vertices_per_s"] = benchmark::Counter(double(nodes), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_ExpansionReferencePlusAllPairs)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TawsBatchRoadmap)
    ->ArgNames({"nodes", "threads"})
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Args({5000, 1})
    ->Args({5000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_OmplPrmRoadmap)->ArgName("nodes")->Arg(1000)->Arg(5000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
