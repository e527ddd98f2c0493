// Whole-roadmap scoring: 40 `ring` doughnuts with line of sight and the 12
// `zone` regions of prefs_doors.yaml over a 10 000-node roadmap of the
// reference house, both scored by the host's evaluation of the primitives they
// declare (RoadmapScores on the CPU); and per-plugin throughput, batched
// against one configuration per call, of that path and of the plugins' own
// evaluate through the plugin boundary.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "PerfSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Yaml.h"
#include "taws/map/MapIO.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/RoadmapScores.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace {

using namespace taws;

struct Setup {
  std::unique_ptr<RosMap> map;
  std::unique_ptr<GridCollisionChecker> checker;
  std::unique_ptr<PluginRegistry> registry;
  std::unique_ptr<PluginHost> host;
  std::unique_ptr<ActivityPlugin> rings;
  std::unique_ptr<PreferencePlugin> zones;
  std::unique_ptr<Roadmap> roadmap;
};

const Setup* setup() {
  static const Setup* s = []() -> const Setup* {
    const auto path = perf::house_map_path();
    if (path.empty()) return nullptr;
    const auto robis = path.parent_path().parent_path();
    auto* out = new Setup;
    out->map = std::make_unique<RosMap>(load_ros_map(path));
    out->checker = std::make_unique<GridCollisionChecker>(out->map->grid);
    out->registry = std::make_unique<PluginRegistry>();
    out->host = std::make_unique<PluginHost>(out->checker.get(), robis);
    const Value ring_options =
        value_from_yaml(YAML::Load("{instances: {file: object_config/simple_house_40doughnuts_variant00.yaml}}"));
    const Value zone_options = value_from_yaml(
        YAML::Load("{hard_regions: {file: prefs/prefs_doors.yaml}, soft_regions: {file: prefs/prefs_doors.yaml}}"));
    out->rings = std::make_unique<ActivityPlugin>(out->registry->find(PluginKind::activity, "ring"), "doughnuts",
                                                  ring_options, *out->host, "bench");
    out->zones = std::make_unique<PreferencePlugin>(out->registry->find(PluginKind::preference, "zone"), "doors",
                                                    zone_options, *out->host, "bench");
    BatchParams p;
    p.nodes = 10000;
    out->roadmap = std::make_unique<Roadmap>(build_batch_roadmap(*out->checker, perf::kHouseStart, p));
    return out;
  }();
  return s;
}

void BM_ScoreRoadmap(benchmark::State& state) {
  const Setup* s = setup();
  if (!s) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  const ActivityPlugin* a[] = {s->rings.get()};
  const PreferencePlugin* f[] = {s->zones.get()};
  std::size_t enabled = 0;
  for (auto _ : state) {
    const RoadmapScores scores = RoadmapScores::compute(*s->roadmap, a, f);
    enabled = 0;
    for (std::size_t i = 0; i < scores.activities().size(); ++i) enabled += scores.activity_nodes(i).size();
  }
  state.counters["nodes"] = double(s->roadmap->size());
  state.counters["activities"] = double(s->rings->function_count());
  state.counters["preferences"] = double(s->zones->function_count());
  state.counters["enabled_pairs"] = double(enabled);
}

// Configurations per second for one plugin, `batch` configurations per call:
// through ScoringPlugin::evaluate (the host's primitives) or, with
// `own_evaluate`, the plugin's evaluate callback.
void throughput(benchmark::State& state, const ScoringPlugin& plugin, bool own_evaluate = false) {
  const Setup* s = setup();
  const std::size_t batch = std::size_t(state.range(0));
  const std::size_t n = s->roadmap->size();
  std::vector<float> out(plugin.function_count() * batch);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
  std::size_t offset = 0;
  for (auto _ : state) {
    if (offset + batch > n) offset = 0;
    const std::span<const double> configs(s->roadmap->coords().data() + offset * 2, batch * 2);
    if (own_evaluate) {
      plugin.evaluate_callback(configs, 2, 0, plugin.function_count(), out.data(), batch);
    } else {
      plugin.evaluate(configs, 2, 0, plugin.function_count(), out.data(), batch);
    }
    offset += batch;
  }
  state.counters["configs_per_s"] = benchmark::Counter(double(batch), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["evaluations_per_s"] =
      benchmark::Counter(double(batch * plugin.function_count()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_RingThroughput(benchmark::State& state) {
  const Setup* s = setup();
  if (!s) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  throughput(state, *s->rings);
}

void BM_ZoneThroughput(benchmark::State& state) {
  const Setup* s = setup();
  if (!s) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  throughput(state, *s->zones);
}

void BM_RingThroughputOwnEvaluate(benchmark::State& state) {
  const Setup* s = setup();
  if (!s) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  throughput(state, *s->rings, true);
}

void BM_ZoneThroughputOwnEvaluate(benchmark::State& state) {
  const Setup* s = setup();
  if (!s) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  throughput(state, *s->zones, true);
}

BENCHMARK(BM_ScoreRoadmap)
    ->ArgNames({"nodes", "threads"})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RingThroughput)->ArgName("batch")->Arg(1)->Arg(1024)->UseRealTime();
BENCHMARK(BM_ZoneThroughput)->ArgName("batch")->Arg(1)->Arg(1024)->UseRealTime();
BENCHMARK(BM_RingThroughputOwnEvaluate)->ArgName("batch")->Arg(1)->Arg(1024)->UseRealTime();
BENCHMARK(BM_ZoneThroughputOwnEvaluate)->ArgName("batch")->Arg(1)->Arg(1024)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
