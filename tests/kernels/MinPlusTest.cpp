// Min-plus kernels and Floyd–Warshall: every SIMD unit the CPU has must equal
// the scalar reference bit for bit, and Floyd–Warshall must be a correct
// all-pairs shortest-path solver (triple loop, repeated Dijkstra).
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "taws/kernels/MinPlus.h"
#include "taws/kernels/ShortestPaths.h"

namespace taws::kernels {

// Test names and failure messages show the ISA by name.
void PrintTo(Isa isa, std::ostream* os) {
  *os << to_string(isa);
}

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Written around every matrix to catch stores outside the region an operation may touch.
constexpr float kSentinel = -12345.0f;
// Shapes around the micro-kernel tiles (8 x 48, 6 x 16), the cache blocks (128 rows, 256 deep) and the vector chunk.
const std::size_t kSizes[] = {1, 7, 31, 33, 100, 257};
const std::size_t kDepths[] = {1, 7, 33, 257};
// Share of +0 and of -0 entries: ties between signed zeros expose min operand order.
constexpr double kZeroShare = 0.01;
// Leading dimensions exceed the width by this much, so rows are never contiguous or aligned.
constexpr std::size_t kLdPad = 5;

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// First index where two buffers differ in bits, for a readable failure message.
std::string first_difference(const std::vector<float>& got, const std::vector<float>& want) {
  for (std::size_t i = 0; i < got.size(); ++i)
    if (std::memcmp(&got[i], &want[i], sizeof(float)) != 0)
      return "index " + std::to_string(i) + ": got " + std::to_string(got[i]) + ", want " + std::to_string(want[i]);
  return "none";
}

// A rows x cols matrix inside an ld-wide buffer whose padding holds the sentinel.
// Entries are +inf with probability inf_share; a few are signed zeros to test ties.
std::vector<float> random_matrix(std::mt19937& rng, std::size_t rows, std::size_t cols, std::size_t ld,
                                 double inf_share) {
  std::uniform_real_distribution<float> value(0.0f, 100.0f);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<float> m(rows * ld + kLdPad, kSentinel);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) {
      const double r = u(rng);
      if (r < inf_share)
        m[i * ld + j] = kInf;
      else if (r < inf_share + kZeroShare)
        m[i * ld + j] = 0.0f;
      else if (r < inf_share + 2 * kZeroShare)
        m[i * ld + j] = -0.0f;
      else
        m[i * ld + j] = value(rng);
    }
  return m;
}

std::vector<Isa> simd_isas() {
  return {Isa::avx2, Isa::avx512};
}

class SimdIsa : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override {
    if (!isa_supported(GetParam())) GTEST_SKIP() << to_string(GetParam()) << " not supported by this CPU";
  }
};

TEST(MinPlusIsa, ScalarIsAlwaysSupportedAndTheBestIsaIsSupported) {
  EXPECT_TRUE(isa_supported(Isa::scalar));
  EXPECT_TRUE(isa_supported(best_isa()));
  EXPECT_STREQ(to_string(Isa::avx512), "avx512");
}

TEST(MinPlusUpdate, ScalarReferenceComputesTheMinPlusProduct) {
  std::mt19937 rng(11);
  const std::size_t m = 9, n = 13, depth = 17;
  const auto A = random_matrix(rng, m, depth, depth, 0.2);
  const auto B = random_matrix(rng, depth, n, n, 0.2);
  auto C = random_matrix(rng, m, n, n, 0.1);
  const auto C0 = C;
  minplus_update(C.data(), n, A.data(), depth, B.data(), n, m, n, depth, Isa::scalar);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      float want = C0[i * n + j];
      for (std::size_t k = 0; k < depth; ++k) want = std::min(want, A[i * depth + k] + B[k * n + j]);
      EXPECT_EQ(C[i * n + j], want) << i << "," << j;
    }
}

TEST_P(SimdIsa, MinPlusUpdateEqualsScalarBitForBitOnAwkwardShapesWithInfinities) {
  std::mt19937 rng(2024);
  for (std::size_t m : kSizes)
    for (std::size_t n : kSizes)
      for (std::size_t depth : kDepths) {
        SCOPED_TRACE(testing::Message() << to_string(GetParam()) << " m=" << m << " n=" << n << " depth=" << depth);
        const std::size_t lda = depth + kLdPad, ldb = n + kLdPad, ldc = n + 2 * kLdPad;
        const auto A = random_matrix(rng, m, depth, lda, 0.15);
        const auto B = random_matrix(rng, depth, n, ldb, 0.15);
        const auto C0 = random_matrix(rng, m, n, ldc, 0.3);
        auto want = C0, got = C0;
        minplus_update(want.data(), ldc, A.data(), lda, B.data(), ldb, m, n, depth, Isa::scalar);
        minplus_update(got.data(), ldc, A.data(), lda, B.data(), ldb, m, n, depth, GetParam());
        ASSERT_TRUE(same_bits(got, want)) << first_difference(got, want);  // padding included
      }
}

TEST_P(SimdIsa, MinPlusUpdateOfAnEmptyProblemTouchesNothing) {
  std::mt19937 rng(3);
  const auto A = random_matrix(rng, 8, 8, 8, 0.0);
  const auto C0 = random_matrix(rng, 8, 8, 8, 0.0);
  for (auto [m, n, depth] : {std::array<std::size_t, 3>{0, 8, 8}, {8, 0, 8}, {8, 8, 0}}) {
    auto C = C0;
    minplus_update(C.data(), 8, A.data(), 8, A.data(), 8, m, n, depth, GetParam());
    EXPECT_TRUE(same_bits(C, C0)) << m << "x" << n << "x" << depth;
  }
}

TEST_P(SimdIsa, MinPlusUpdateEqualsScalarOnALargeSquareProduct) {
  std::mt19937 rng(77);
  const std::size_t n = 600, ld = 613;  // several row, depth and column blocks
  const auto A = random_matrix(rng, n, n, ld, 0.05);
  const auto B = random_matrix(rng, n, n, ld, 0.05);
  const auto C0 = random_matrix(rng, n, n, ld, 0.5);
  auto want = C0, got = C0;
  minplus_update(want.data(), ld, A.data(), ld, B.data(), ld, n, n, n, Isa::scalar);
  minplus_update(got.data(), ld, A.data(), ld, B.data(), ld, n, n, n, GetParam());
  EXPECT_TRUE(same_bits(got, want)) << first_difference(got, want);
}

TEST_P(SimdIsa, MinPlusVectorEqualsScalarBitForBitOnAwkwardShapes) {
  std::mt19937 rng(99);
  for (std::size_t rows : kSizes)
    for (std::size_t cols :
         {std::size_t(1), std::size_t(7), std::size_t(33), std::size_t(129), std::size_t(257), std::size_t(1000)}) {
      SCOPED_TRACE(testing::Message() << to_string(GetParam()) << " rows=" << rows << " cols=" << cols);
      const std::size_t ldm = cols + kLdPad;
      const auto M = random_matrix(rng, rows, cols, ldm, 0.2);
      const auto x = random_matrix(rng, 1, rows, rows, 0.3);
      const auto y0 = random_matrix(rng, 1, cols, cols, 0.4);  // sentinel tail catches overruns
      auto want = y0, got = y0;
      minplus_vector(want.data(), x.data(), M.data(), ldm, rows, cols, Isa::scalar);
      minplus_vector(got.data(), x.data(), M.data(), ldm, rows, cols, GetParam());
      ASSERT_TRUE(same_bits(got, want)) << first_difference(got, want);
    }
}

INSTANTIATE_TEST_SUITE_P(EverySimdUnit, SimdIsa, ::testing::ValuesIn(simd_isas()),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

// --- Floyd–Warshall ---------------------------------------------------------

// A random sparse directed graph as an n x n cost matrix (ld wide): 0 on the diagonal,
// about `degree` out-edges per node, +inf elsewhere. Integer weights keep every path
// sum exact in float, so any correct solver gives identical bits.
std::vector<float> random_graph(std::size_t n, std::size_t ld, double degree, bool integer_weights, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> iw(1, 100);
  std::uniform_real_distribution<float> rw(0.5f, 100.0f);
  std::vector<float> D(n * ld, kSentinel);
  const double p = n > 1 ? degree / double(n - 1) : 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      D[i * ld + j] = i == j ? 0.0f : u(rng) < p ? (integer_weights ? float(iw(rng)) : rw(rng)) : kInf;
  return D;
}

void triple_loop(std::vector<float>& D, std::size_t n, std::size_t ld) {
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) D[i * ld + j] = std::min(D[i * ld + j], D[i * ld + k] + D[k * ld + j]);
}

struct Csr {
  std::vector<std::uint64_t> offsets;
  std::vector<std::uint32_t> targets;
  std::vector<float> weights;
  CsrView view(std::size_t n) const { return {n, offsets.data(), targets.data(), weights.data()}; }
};

Csr to_csr(const std::vector<float>& D, std::size_t n, std::size_t ld) {
  Csr g;
  g.offsets.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && D[i * ld + j] != kInf) {
        g.targets.push_back(static_cast<std::uint32_t>(j));
        g.weights.push_back(D[i * ld + j]);
      }
    g.offsets.push_back(g.targets.size());
  }
  return g;
}

// Distances from repeated Dijkstra, one row per source.
std::vector<float> all_dijkstra(const std::vector<float>& D, std::size_t n, std::size_t ld) {
  const Csr g = to_csr(D, n, ld);
  DijkstraWorkspace ws;
  std::vector<float> out(n * n);
  for (std::size_t s = 0; s < n; ++s) dijkstra(g.view(n), static_cast<std::uint32_t>(s), out.data() + s * n, ws);
  return out;
}

std::vector<Isa> supported_isas() {
  std::vector<Isa> isas;
  for (Isa isa : {Isa::scalar, Isa::avx2, Isa::avx512})
    if (isa_supported(isa)) isas.push_back(isa);
  return isas;
}

// Sizes below, at and across the 128 block and the 4-block task chunk.
const std::size_t kGraphSizes[] = {1, 2, 7, 100, 127, 128, 129, 257, 600};

TEST(FloydWarshall, EqualsTheTripleLoopExactlyOnIntegerWeightsForEveryIsa) {
  for (std::size_t n : kGraphSizes) {
    const std::size_t ld = n + 3;
    const auto D0 = random_graph(n, ld, 4.0, true, 100 + static_cast<unsigned>(n));
    auto want = D0;
    triple_loop(want, n, ld);
    for (Isa isa : supported_isas()) {
      SCOPED_TRACE(testing::Message() << to_string(isa) << " n=" << n);
      auto got = D0;
      floyd_warshall(got.data(), n, ld, isa);
      ASSERT_TRUE(same_bits(got, want)) << first_difference(got, want);  // padding untouched too
    }
  }
}

TEST(FloydWarshall, EverySupportedIsaEqualsScalarBitForBitOnRealWeights) {
  for (std::size_t n : kGraphSizes) {
    const auto D0 = random_graph(n, n, 6.0, false, 200 + static_cast<unsigned>(n));
    auto want = D0;
    floyd_warshall(want.data(), n, n, Isa::scalar);
    for (Isa isa : supported_isas()) {
      SCOPED_TRACE(testing::Message() << to_string(isa) << " n=" << n);
      auto got = D0;
      floyd_warshall(got.data(), n, n, isa);
      ASSERT_TRUE(same_bits(got, want)) << first_difference(got, want);
    }
  }
}

TEST(FloydWarshall, MatchesRepeatedDijkstraWithinRelativeTolerance) {
  constexpr double kRelTol = 1e-5;
  for (std::size_t n : {std::size_t(33), std::size_t(129), std::size_t(300), std::size_t(600)}) {
    const auto D0 = random_graph(n, n, 3.0, false, 300 + static_cast<unsigned>(n));
    const auto want = all_dijkstra(D0, n, n);
    auto got = D0;
    floyd_warshall(got.data(), n, n);
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < n * n; ++i) {
      const bool both_inf = std::isinf(got[i]) && std::isinf(want[i]);
      if (!both_inf && !(std::abs(double(got[i]) - want[i]) <= kRelTol * std::abs(double(want[i])))) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0u) << "n=" << n;
  }
}

TEST(FloydWarshall, KeepsDisconnectedComponentsAtInfinity) {
  // Two components interleaved by node parity, so every block holds both.
  const std::size_t n = 300;
  auto D = random_graph(n, n, 8.0, false, 7);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if ((i ^ j) & 1) D[i * n + j] = kInf;
  const auto dijkstra_rows = all_dijkstra(D, n, n);
  for (Isa isa : supported_isas()) {
    SCOPED_TRACE(to_string(isa));
    auto got = D;
    floyd_warshall(got.data(), n, n, isa);
    std::size_t cross_finite = 0, reach_mismatch = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        if (((i ^ j) & 1) && got[i * n + j] != kInf) ++cross_finite;
        if (std::isinf(got[i * n + j]) != std::isinf(dijkstra_rows[i * n + j])) ++reach_mismatch;
      }
    EXPECT_EQ(cross_finite, 0u);
    EXPECT_EQ(reach_mismatch, 0u);
  }
}

TEST(FloydWarshall, ResultDoesNotDependOnTheThreadCount) {
  const std::size_t n = 600;
  const auto D0 = random_graph(n, n, 5.0, false, 42);
  auto serial = D0, parallel = D0;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    floyd_warshall(serial.data(), n, n);
  }
  {
    tbb::global_control all(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(tbb::info::default_concurrency()));
    floyd_warshall(parallel.data(), n, n);
  }
  EXPECT_TRUE(same_bits(serial, parallel)) << first_difference(parallel, serial);
}

}  // namespace
}  // namespace taws::kernels
