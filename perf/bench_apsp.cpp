// All-pairs travel costs over batch roadmaps of the reference house: the
// engine against Boost Graph (Johnson, and one Dijkstra per source).
#include <benchmark/benchmark.h>
#ifdef __linux__
#include <sched.h>
#endif
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

// GCC 12 warns inside Boost Graph's edge iterators as Johnson inlines them
// (-Wmaybe-uninitialized on Boost's optional storage); not this file's code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/johnson_all_pairs_shortest.hpp>
#pragma GCC diagnostic pop
#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <thread>

#include "PerfSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/LargeArray.h"
#include "taws/map/MapIO.h"
#include "taws/paths/TravelCosts.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace {

using namespace taws;
using BoostGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                         boost::property<boost::edge_weight_t, float>>;

// The roadmaps the anchors were measured on: k = 10 nearest, like OMPL's PRM.
const Roadmap* roadmap(std::size_t nodes) {
  static std::map<std::size_t, std::unique_ptr<Roadmap>> cache;
  auto& slot = cache[nodes];
  if (!slot) {
    const auto path = perf::house_map_path();
    if (path.empty()) return nullptr;
    const RosMap map = load_ros_map(path);
    GridCollisionChecker checker(map.grid);
    BatchParams p;
    p.nodes = nodes;
    p.k = 10;
    slot = std::make_unique<Roadmap>(build_batch_roadmap(checker, perf::kHouseStart, p));
  }
  return slot.get();
}

BoostGraph to_boost(const Roadmap& r) {
  BoostGraph g(r.size());
  for (const Edge& e : r.edges()) boost::add_edge(e.a, e.b, e.weight, g);
  return g;
}

// Boost's n x Dijkstra: one dijkstra_shortest_paths per source into row s of
// `matrix` (n x n), the sources split over the threads.
void boost_all_sources(const BoostGraph& g, float* matrix) {
  const std::size_t n = boost::num_vertices(g);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t s = range.begin(); s < range.end(); ++s)
      boost::dijkstra_shortest_paths(g, boost::vertex(s, g), boost::distance_map(matrix + s * n));
  });
}

void set_counters(benchmark::State& state, const Roadmap& r) {
  state.counters["nodes"] = double(r.size());
  state.counters["edges"] = double(r.edge_count());
}

void BM_TawsAllPairs(benchmark::State& state) {
  const Roadmap* r = roadmap(std::size_t(state.range(0)));
  if (!r) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  TravelCostOptions o;
  o.method = ApspMethod::dijkstra;
  for (auto _ : state) {
    TravelCosts costs(*r, o);
    benchmark::DoNotOptimize(costs.cost(0, NodeId(r->size() - 1)));
  }
  set_counters(state, *r);
}

void BM_TawsFloydWarshall(benchmark::State& state) {
  const Roadmap* r = roadmap(std::size_t(state.range(0)));
  if (!r) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  TravelCostOptions o;
  o.method = ApspMethod::floyd_warshall;
  for (auto _ : state) {
    TravelCosts costs(*r, o);
    benchmark::DoNotOptimize(costs.cost(0, NodeId(r->size() - 1)));
  }
  set_counters(state, *r);
}

void BM_BoostDijkstraAllSources(benchmark::State& state) {
  const Roadmap* r = roadmap(std::size_t(state.range(0)));
  if (!r) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  const BoostGraph g = to_boost(*r);
  const std::size_t n = r->size();
  std::vector<float> matrix(n * n);
  for (auto _ : state) {
    boost_all_sources(g, matrix.data());
    benchmark::DoNotOptimize(matrix.data());
  }
  set_counters(state, *r);
}

// A 1 -> 2 thread speed-up measured in pairs: every iteration runs the same
// computation on 1 thread and then on 2, one right after the other, so that
// both see the same state of the machine (the cases of a thread sweep run
// seconds apart, and a VM's speed changes from one stretch of seconds to the
// next).
//
// The two cores of a VM need not be equally fast (another guest may share
// one), and a 1-thread run is then faster on one than on the other. So the
// 1-thread run is made on each of the first two cores in turn, pinned, and
// the speed-up is taken over the faster: the median 1-thread time on the
// faster core over the median 2-thread time. The two 1-thread times also give
// the most any computation could gain from the second core in this run
// (ceiling = 1 + faster / slower, with no overhead at all), and the share of
// it the 2-thread run reached (efficiency). The 2-thread run itself is not
// pinned: on a machine with more than two cores its threads may run on
// others than the two measured, and the ceiling is then only a guide.
//
// Each run starts as it would in a sweep of back-to-back iterations: the
// 1-thread runs with the second thread asleep (a short pause first), the
// 2-thread run with both threads already in the region. The second thread's
// wake-up from sleep is a cost of the machine, reported on its own
// (BM_SecondThreadJoin).
//
// `compute` returns what it computed (the costs), and the clock stops before
// that is released: a caller keeps its costs. Released at once, the matrix's
// unmapping would also wait, after a 2-thread run only, on the TLB flush of
// the second thread, still spinning on its core for more work.
constexpr int kSettleMs = 10;
template <class Compute>
void paired_thread_steps(benchmark::State& state, Compute&& compute) {
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
  };
  std::vector<int> cores;  // the first two this process may run on; none where pinning is not possible
#ifdef __linux__
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0)
    for (int c = 0; c < CPU_SETSIZE && cores.size() < 2; ++c)
      if (CPU_ISSET(c, &allowed)) cores.push_back(c);
  if (cores.size() < 2) cores.clear();
  const auto run_on = [&](const cpu_set_t& set) { return sched_setaffinity(0, sizeof set, &set) == 0; };
#endif
  tbb::task_arena one(1), two(2);
  std::vector<double> t1[2], t2;
  for (auto _ : state) {
    std::this_thread::sleep_for(std::chrono::milliseconds(kSettleMs));
    double spent = 0.0;
    for (std::size_t c = 0; c < std::max<std::size_t>(1, cores.size()); ++c) {
#ifdef __linux__
      if (!cores.empty()) {
        cpu_set_t only;
        CPU_ZERO(&only);
        CPU_SET(cores[c], &only);
        if (!run_on(only)) return state.SkipWithError("cannot pin the benchmark thread to a core");
      }
#endif
      one.execute([&] {
        const auto t0 = Clock::now();
        [[maybe_unused]] const auto kept = compute();
        t1[c].push_back(seconds(t0));
      });
      spent += t1[c].back();
    }
#ifdef __linux__
    if (!cores.empty() && !run_on(allowed)) return state.SkipWithError("cannot unpin the benchmark thread");
#endif
    two.execute([&] {
      // Both threads in a region once (up to 50 ms), then the timed run.
      std::atomic<int> in{0};
      const auto since = Clock::now();
      tbb::parallel_for(
          0, 2,
          [&](int) {
            in.fetch_add(1);
            while (in.load() < 2 && seconds(since) < 0.05) std::this_thread::yield();
          },
          tbb::static_partitioner());
      const auto t0 = Clock::now();
      [[maybe_unused]] const auto kept = compute();
      t2.push_back(seconds(t0));
    });
    state.SetIterationTime(spent + t2.back());
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t h = v.size() / 2;
    return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
  };
  if (t2.empty()) return;
  const double two_threads = median(t2);
  double faster = median(t1[0]), slower = faster;
  if (!t1[1].empty()) {
    const double other = median(t1[1]);
    state.counters["core_a_ms"] = 1e3 * faster;
    state.counters["core_b_ms"] = 1e3 * other;
    faster = std::min(faster, other);
    slower = std::max(slower, other);
    // The 2-thread time if the cores' speeds simply added up.
    const double ideal = faster * slower / (faster + slower);
    state.counters["ceiling"] = 1.0 + faster / slower;
    state.counters["efficiency"] = ideal / two_threads;
  }
  state.counters["one_thread_ms"] = 1e3 * faster;
  state.counters["two_threads_ms"] = 1e3 * two_threads;
  state.counters["speedup"] = faster / two_threads;
}

void BM_TawsAllPairsThreadPairs(benchmark::State& state) {
  const Roadmap* r = roadmap(std::size_t(state.range(0)));
  if (!r) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  TravelCostOptions o;
  o.method = ApspMethod::dijkstra;
  paired_thread_steps(state, [&] {
    auto costs = std::make_unique<TravelCosts>(*r, o);
    benchmark::DoNotOptimize(costs->cost(0, NodeId(r->size() - 1)));
    return costs;
  });
  set_counters(state, *r);
}

void BM_BoostDijkstraThreadPairs(benchmark::State& state) {
  const Roadmap* r = roadmap(std::size_t(state.range(0)));
  if (!r) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  const BoostGraph g = to_boost(*r);
  const std::size_t n = r->size();
  std::vector<float> matrix(n * n);
  paired_thread_steps(state, [&] {
    boost_all_sources(g, matrix.data());
    benchmark::DoNotOptimize(matrix.data());
    return matrix.data();  // the matrix lives outside, as in BM_BoostDijkstraAllSources
  });
  set_counters(state, *r);
}

void BM_BoostJohnson(benchmark::State& state) {
  const Roadmap* r = roadmap(std::size_t(state.range(0)));
  if (!r) return state.SkipWithError("reference dataset absent: ../shared/data/robis not found");
  const BoostGraph g = to_boost(*r);
  const std::size_t n = r->size();
  std::vector<std::vector<float>> d(n, std::vector<float>(n));
  for (auto _ : state) {
    boost::johnson_all_pairs_shortest_paths(g, d);
    benchmark::DoNotOptimize(d.data());
  }
  set_counters(state, *r);
}

// How late the second thread joins a fresh parallel region (two slots of 2 ms
// of spinning), right after the previous region or after `idle_ms` asleep. A
// fixed cost of every parallel call that bounds its speed-up from 1 to 2
// threads when the call takes a few milliseconds (all-pairs costs of 1 000
// nodes: about 6 ms on 2 threads); on a VM it includes waking the idle vCPU.
void BM_SecondThreadJoin(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    if (state.range(0) > 0) std::this_thread::sleep_for(std::chrono::milliseconds(state.range(0)));
    const auto caller = std::this_thread::get_id();
    const auto t0 = Clock::now();
    std::atomic<double> joined{-1.0};
    tbb::parallel_for(
        0, 2,
        [&](int) {
          const auto begin = Clock::now();
          if (std::this_thread::get_id() != caller) joined = std::chrono::duration<double>(begin - t0).count();
          while (Clock::now() - begin < std::chrono::milliseconds(2)) {
          }
        },
        tbb::static_partitioner());
    // Never joined: the caller ran both slots, the second after the first.
    state.SetIterationTime(joined >= 0.0 ? joined.load() : 2e-3);
  }
}

// The memory floor of an all-pairs matrix: a fresh n x n mapping, every row
// written once by the threads (page faults, zeroing and first writes), and
// unmapped, as TravelCosts does around its sources. What does not shrink
// here from 1 to 2 threads bounds the speed-up of the whole computation.
void BM_MatrixFirstWrite(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0));
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  for (auto _ : state) {
    LargeArray<float> m(n * n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4), [&](const tbb::blocked_range<std::size_t>& rows) {
      std::fill(m.data() + rows.begin() * n, m.data() + rows.end() * n, 1.0f);
    });
    benchmark::DoNotOptimize(m.data());
  }
}

// How long one cache line takes to travel from one thread to the other and
// back (two threads bouncing a counter). Every line one thread writes and the
// other reads (finished rows, source states) pays half of it.
void BM_CacheLineRoundTrip(benchmark::State& state) {
  constexpr int kTrips = 100000;
  alignas(64) std::atomic<int> ball{0};
  std::atomic<bool> done{false};
  std::thread partner([&] {
    int seen = 0;
    while (!done.load(std::memory_order_relaxed)) {
      const int v = ball.load(std::memory_order_acquire);
      if (v != seen && v % 2 == 1) {
        ball.store(v + 1, std::memory_order_release);
        seen = v + 1;
      }
    }
  });
  int v = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kTrips; ++i) {
      ball.store(++v, std::memory_order_release);
      while (ball.load(std::memory_order_acquire) != v + 1) {
      }
      ++v;
    }
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / kTrips);
  }
  done = true;
  partner.join();
}

// The ratios against Boost read five short repetitions, of which perf_report
// takes the median, so that a burst of other work on the VM in one window
// does not decide a ratio; the 1 -> 2 thread ratios read the pairs.
BENCHMARK(BM_TawsAllPairs)
    ->ArgNames({"nodes", "threads"})
    ->Args({1000, 1})
    ->Args({5000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_TawsAllPairsThreadPairs)
    ->ArgName("nodes")
    ->Arg(1000)
    ->Iterations(40)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_TawsAllPairsThreadPairs)
    ->ArgName("nodes")
    ->Arg(5000)
    ->Iterations(7)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_BoostDijkstraThreadPairs)
    ->ArgName("nodes")
    ->Arg(1000)
    ->Iterations(9)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();
BENCHMARK(BM_TawsFloydWarshall)
    ->ArgNames({"nodes", "threads"})
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_BoostDijkstraAllSources)
    ->ArgNames({"nodes", "threads"})
    ->Args({1000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_BoostDijkstraAllSources)
    ->ArgNames({"nodes", "threads"})
    ->Args({5000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_BoostJohnson)->ArgNames({"nodes"})->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MatrixFirstWrite)
    ->ArgNames({"nodes", "threads"})
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Args({5000, 1})
    ->Args({5000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_CacheLineRoundTrip)->Iterations(20)->Unit(benchmark::kNanosecond)->UseManualTime();
BENCHMARK(BM_SecondThreadJoin)
    ->ArgName("idle_ms")
    ->Arg(0)
    ->Arg(20)
    ->Iterations(100)
    ->Unit(benchmark::kMicrosecond)
    ->UseManualTime();

}  // namespace

BENCHMARK_MAIN();
