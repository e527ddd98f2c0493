// Min-plus kernels against the core's own ceiling, measured in the same run:
//   RegisterPeak/<isa>     independent add+min on registers only: what one core can do at best
//   MinPlusUpdate/<isa>    C = min(C, A (x) B) for 2048 x 2048 x 2048, single-threaded,
//                          with the fraction of that ISA's register peak it reaches
//   FloydWarshall/<isa>/<threads>  all-pairs shortest paths on a 2048-node sparse graph
// One min-plus is one add and one min on one float lane. Counters (JSON too):
// Gminplus_per_s, and peak_fraction for MinPlusUpdate. Single-threaded rates are on
// thread CPU time, Floyd–Warshall's on wall time.
#include <benchmark/benchmark.h>
// GCC 12 warns inside its own _mm512_min_ps (PR 105593, _mm512_undefined_ps); not our code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <ctime>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "taws/kernels/MinPlus.h"

namespace {

using taws::kernels::Isa;

constexpr std::size_t kMatrixSize = 2048;
constexpr std::size_t kGraphNodes = 2048;
constexpr double kGraphDegree = 8.0;  // mean out-edges per node of the Floyd–Warshall input
// Trips of the register loop per benchmark iteration. Its 16 (AVX2: 8) independent
// accumulators are far more than the min latency times its issue rate.
constexpr long kPeakTrips = 1L << 20;

// The register loop: c_ij = min(b_j + a_i, c_ij) with every c_ij its own variable (an
// array may stay in memory below -O3). The empty asm makes each b opaque on every trip,
// so nothing can be hoisted or folded; the final asm keeps the accumulators alive.
// Returns the min-plus count.
#define TAWS_PEAK_STEP(c, a, b, min, add) c = min(add(b, a), c)

__attribute__((target("avx512f"))) double register_loop_avx512(long trips) {
  __m512 a0 = _mm512_set1_ps(1.0f), a1 = _mm512_set1_ps(2.0f), a2 = _mm512_set1_ps(3.0f), a3 = _mm512_set1_ps(4.0f);
  asm volatile("" : "+v"(a0), "+v"(a1), "+v"(a2), "+v"(a3));
  __m512 b0 = _mm512_set1_ps(5.0f), b1 = _mm512_set1_ps(6.0f), b2 = _mm512_set1_ps(7.0f), b3 = _mm512_set1_ps(8.0f);
  __m512 c00, c01, c02, c03, c10, c11, c12, c13, c20, c21, c22, c23, c30, c31, c32, c33;
  c00 = c01 = c02 = c03 = c10 = c11 = c12 = c13 = c20 = c21 = c22 = c23 = c30 = c31 = c32 = c33 = _mm512_set1_ps(1e30f);
  for (long t = 0; t < trips; ++t) {
    asm volatile("" : "+v"(b0), "+v"(b1), "+v"(b2), "+v"(b3));
#define S(c, a, b) TAWS_PEAK_STEP(c, a, b, _mm512_min_ps, _mm512_add_ps)
    S(c00, a0, b0);
    S(c01, a0, b1);
    S(c02, a0, b2);
    S(c03, a0, b3);
    S(c10, a1, b0);
    S(c11, a1, b1);
    S(c12, a1, b2);
    S(c13, a1, b3);
    S(c20, a2, b0);
    S(c21, a2, b1);
    S(c22, a2, b2);
    S(c23, a2, b3);
    S(c30, a3, b0);
    S(c31, a3, b1);
    S(c32, a3, b2);
    S(c33, a3, b3);
#undef S
  }
  asm volatile("" : : "v"(c00), "v"(c01), "v"(c02), "v"(c03), "v"(c10), "v"(c11), "v"(c12), "v"(c13));
  asm volatile("" : : "v"(c20), "v"(c21), "v"(c22), "v"(c23), "v"(c30), "v"(c31), "v"(c32), "v"(c33));
  constexpr int kAccumulators = 16, kLanes = 16;
  return double(trips) * kAccumulators * kLanes;
}

// 8 accumulators + 6 operands: AVX2 has 16 registers.
__attribute__((target("avx2"))) double register_loop_avx2(long trips) {
  __m256 a0 = _mm256_set1_ps(1.0f), a1 = _mm256_set1_ps(2.0f), a2 = _mm256_set1_ps(3.0f), a3 = _mm256_set1_ps(4.0f);
  asm volatile("" : "+x"(a0), "+x"(a1), "+x"(a2), "+x"(a3));
  __m256 b0 = _mm256_set1_ps(5.0f), b1 = _mm256_set1_ps(6.0f);
  __m256 c00, c01, c10, c11, c20, c21, c30, c31;
  c00 = c01 = c10 = c11 = c20 = c21 = c30 = c31 = _mm256_set1_ps(1e30f);
  for (long t = 0; t < trips; ++t) {
    asm volatile("" : "+x"(b0), "+x"(b1));
#define S(c, a, b) TAWS_PEAK_STEP(c, a, b, _mm256_min_ps, _mm256_add_ps)
    S(c00, a0, b0);
    S(c01, a0, b1);
    S(c10, a1, b0);
    S(c11, a1, b1);
    S(c20, a2, b0);
    S(c21, a2, b1);
    S(c30, a3, b0);
    S(c31, a3, b1);
#undef S
  }
  asm volatile("" : : "x"(c00), "x"(c01), "x"(c10), "x"(c11), "x"(c20), "x"(c21), "x"(c30), "x"(c31));
  constexpr int kAccumulators = 8, kLanes = 8;
  return double(trips) * kAccumulators * kLanes;
}

#undef TAWS_PEAK_STEP

double register_loop(Isa isa, long trips) {
  return isa == Isa::avx512 ? register_loop_avx512(trips) : register_loop_avx2(trips);
}

// CPU time of the calling thread: the single-threaded rates use it, so other work on a
// shared machine (descheduling) does not deflate them. Floyd–Warshall uses wall time.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Register peak per ISA in G min-plus/s, as the RegisterPeak benchmark last measured it
// (measured here, best of a few short runs, when that benchmark was filtered out).
double g_peak[3] = {0, 0, 0};

double peak_gps(Isa isa) {
  double& peak = g_peak[static_cast<int>(isa)];
  if (peak == 0) {
    for (int rep = 0; rep < 5; ++rep) {
      const double t0 = thread_seconds();
      const double ops = register_loop(isa, kPeakTrips * 8);
      peak = std::max(peak, ops / (thread_seconds() - t0) / 1e9);
    }
  }
  return peak;
}

bool skip_unsupported(benchmark::State& state, Isa isa) {
  if (taws::kernels::isa_supported(isa)) return false;
  state.SkipWithError("ISA not supported by this CPU");
  return true;
}

void BM_RegisterPeak(benchmark::State& state, Isa isa) {
  if (skip_unsupported(state, isa)) return;
  double ops = 0, best = 0;
  const double start = thread_seconds();
  for (auto _ : state) {
    const double t0 = thread_seconds();
    const double done = register_loop(isa, kPeakTrips);
    best = std::max(best, done / (thread_seconds() - t0) / 1e9);
    ops += done;
  }
  const double seconds = thread_seconds() - start;
  g_peak[static_cast<int>(isa)] = best;  // the kernels are compared against the best trip
  state.counters["Gminplus_per_s"] = ops / seconds / 1e9;
  state.counters["best_Gminplus_per_s"] = best;
}

std::vector<float> random_matrix(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(0.0f, 100.0f);
  std::vector<float> m(n * n);
  for (auto& x : m) x = value(rng);
  return m;
}

void BM_MinPlusUpdate(benchmark::State& state, Isa isa) {
  if (skip_unsupported(state, isa)) return;
  const std::size_t n = kMatrixSize;
  const auto A = random_matrix(n, 1), B = random_matrix(n, 2);
  std::vector<float> C(n * n, std::numeric_limits<float>::infinity());
  const double start = thread_seconds();
  for (auto _ : state) {
    taws::kernels::minplus_update(C.data(), n, A.data(), n, B.data(), n, n, n, n, isa);
    benchmark::DoNotOptimize(C.data());
    benchmark::ClobberMemory();
  }
  const double gps = double(n) * n * n * double(state.iterations()) / (thread_seconds() - start) / 1e9;
  state.counters["Gminplus_per_s"] = gps;
  if (isa != Isa::scalar) {
    state.counters["peak_Gminplus_per_s"] = peak_gps(isa);
    state.counters["peak_fraction"] = gps / peak_gps(isa);
  }
}

// 0 on the diagonal, about kGraphDegree out-edges per node with weights in [1, 100), +inf elsewhere.
std::vector<float> random_graph(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_real_distribution<float> w(1.0f, 100.0f);
  const double p = kGraphDegree / double(n - 1);
  std::vector<float> D(n * n, std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i == j)
        D[i * n + j] = 0.0f;
      else if (u(rng) < p)
        D[i * n + j] = w(rng);
  return D;
}

void BM_FloydWarshall(benchmark::State& state, Isa isa, std::size_t threads) {
  if (skip_unsupported(state, isa)) return;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const std::size_t n = kGraphNodes;
  const auto D0 = random_graph(n, 3);
  std::vector<float> D;
  double seconds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    D = D0;
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    taws::kernels::floyd_warshall(D.data(), n, n, isa);
    benchmark::DoNotOptimize(D.data());
    benchmark::ClobberMemory();
    seconds += seconds_since(t0);
  }
  state.counters["Gminplus_per_s"] = double(n) * n * n * double(state.iterations()) / seconds / 1e9;
  state.counters["tbb_threads"] = double(threads);  // "threads" is a field of the JSON already
}

}  // namespace

// Registration order is run order: the peaks come first so the kernels can be compared with them.
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const Isa simd[] = {Isa::avx2, Isa::avx512};
  for (Isa isa : simd)
    benchmark::RegisterBenchmark((std::string("RegisterPeak/") + taws::kernels::to_string(isa)).c_str(),
                                 BM_RegisterPeak, isa)
        ->Unit(benchmark::kMillisecond);
  for (Isa isa : simd)
    benchmark::RegisterBenchmark((std::string("MinPlusUpdate/") + taws::kernels::to_string(isa)).c_str(),
                                 BM_MinPlusUpdate, isa)
        ->Unit(benchmark::kMillisecond);
  // The portable reference, for scale; one pass is enough.
  benchmark::RegisterBenchmark("MinPlusUpdate/scalar", BM_MinPlusUpdate, Isa::scalar)
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  const std::size_t all = static_cast<std::size_t>(tbb::info::default_concurrency());
  for (Isa isa : simd)
    for (std::size_t threads : {std::size_t(1), all}) {
      if (threads == all && all == 1) continue;
      const std::string name =
          std::string("FloydWarshall/") + taws::kernels::to_string(isa) + "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(), BM_FloydWarshall, isa, threads)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

#pragma GCC diagnostic pop
