// Run-time ISA selection and the blocked Floyd–Warshall driver.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "cpu/MinPlusImpl.h"
#include "taws/kernels/MinPlus.h"

namespace taws::kernels {

namespace {

// Block edge of the blocked Floyd–Warshall (floats); 128 x 128 x 4 B = 64 KiB per block.
constexpr std::size_t kFloydBlock = 128;
// Block columns one phase-3 task covers: amortises packing its A block, keeps tasks for balance.
constexpr std::size_t kFloydChunkBlocks = 4;

void block_closure(float* D, std::size_t ld, std::size_t n, Isa isa) {
  switch (isa) {
    case Isa::avx512:
      return avx512::block_closure(D, ld, n);
    case Isa::avx2:
      return avx2::block_closure(D, ld, n);
    case Isa::scalar:
      return scalar::block_closure(D, ld, n);
  }
}

Isa detect() {
  Isa best = Isa::scalar;
  if (isa_supported(Isa::avx2)) best = Isa::avx2;
  if (isa_supported(Isa::avx512)) best = Isa::avx512;
  if (const char* forced = std::getenv("TAWS_ISA")) {
    for (Isa isa : {Isa::scalar, Isa::avx2, Isa::avx512}) {
      if (std::strcmp(forced, to_string(isa)) == 0 && isa_supported(isa)) return isa;
    }
  }
  return best;
}

}  // namespace

bool isa_supported(Isa isa) {
  __builtin_cpu_init();
  switch (isa) {
    case Isa::scalar:
      return true;
    case Isa::avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case Isa::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  }
  return false;
}

Isa best_isa() {
  static const Isa isa = detect();
  return isa;
}

const char* to_string(Isa isa) {
  switch (isa) {
    case Isa::scalar:
      return "scalar";
    case Isa::avx2:
      return "avx2";
    case Isa::avx512:
      return "avx512";
  }
  return "?";
}

void minplus_update(float* C, std::size_t ldc, const float* A, std::size_t lda, const float* B, std::size_t ldb,
                    std::size_t m, std::size_t n, std::size_t depth, Isa isa) {
  switch (isa) {
    case Isa::avx512:
      return avx512::minplus_update(C, ldc, A, lda, B, ldb, m, n, depth);
    case Isa::avx2:
      return avx2::minplus_update(C, ldc, A, lda, B, ldb, m, n, depth);
    case Isa::scalar:
      return scalar::minplus_update(C, ldc, A, lda, B, ldb, m, n, depth);
  }
}

void minplus_vector(float* y, const float* x, const float* M, std::size_t ldm, std::size_t rows, std::size_t cols,
                    Isa isa) {
  switch (isa) {
    case Isa::avx512:
      return avx512::minplus_vector(y, x, M, ldm, rows, cols);
    case Isa::avx2:
      return avx2::minplus_vector(y, x, M, ldm, rows, cols);
    case Isa::scalar:
      return scalar::minplus_vector(y, x, M, ldm, rows, cols);
  }
}

void floyd_warshall(float* D, std::size_t n, std::size_t ld, Isa isa) {
  floyd_warshall(D, n, ld, isa, StopCheck{});
}

bool floyd_warshall(float* D, std::size_t n, std::size_t ld, Isa isa, StopCheck stop) {
  const auto stopped = [stop] { return stop(); };
  const std::size_t B = kFloydBlock;
  const std::size_t nb = (n + B - 1) / B;
  const std::size_t chunks = (nb + kFloydChunkBlocks - 1) / kFloydChunkBlocks;
  const auto extent = [&](std::size_t b) { return std::min(B, n - b * B); };
  // Calls fn(first, last) for the element ranges of blocks [b0, b1) of chunk c, the diagonal block kb left out.
  const auto off_diagonal = [&](std::size_t c, std::size_t kb, auto&& fn) {
    const std::size_t b0 = c * kFloydChunkBlocks, b1 = std::min(nb, b0 + kFloydChunkBlocks);
    if (kb < b0 || kb >= b1) return fn(b0 * B, std::min(n, b1 * B));
    if (kb > b0) fn(b0 * B, kb * B);
    if (kb + 1 < b1) fn((kb + 1) * B, std::min(n, b1 * B));
  };
  // Copies of the panels as phase 2 found them: its products read the old panel while
  // rewriting it, and min-plus operands must not alias the result. One allocation per call.
  const std::size_t scratch = nb > 1 ? B * n : 0;
  std::vector<float> row_old(scratch), col_old(scratch);
  for (std::size_t kb = 0; kb < nb; ++kb) {
    if (stopped()) return false;
    const std::size_t k0 = kb * B, kn = extent(kb);
    float* Dkk = D + k0 * ld + k0;
    // Phase 1: the diagonal block on its own, sequential in k.
    block_closure(Dkk, ld, kn, isa);
    // Phase 2: the row and column panels through the closed diagonal block, as min-plus
    // products rather than k-sequential sweeps: a shortest path from k in block kb to j
    // through blocks <= kb is a path inside block kb (Dkk, now closed) to its last vertex
    // k' there, then one through blocks < kb (the old panel). So row panel
    // P = min(P, Dkk (x) P_old), column panel P = min(P, P_old (x) Dkk).
    tbb::parallel_for(std::size_t(0), 2 * chunks, [&](std::size_t t) {
      off_diagonal(t / 2, kb, [&](std::size_t first, std::size_t last) {
        const std::size_t count = last - first;
        if (t % 2 == 0) {
          float* P = D + k0 * ld + first;
          float* old = row_old.data() + first;
          for (std::size_t r = 0; r < kn; ++r) std::memcpy(old + r * n, P + r * ld, count * sizeof(float));
          minplus_update(P, ld, Dkk, ld, old, n, kn, count, kn, isa);
        } else {
          float* P = D + first * ld + k0;
          float* old = col_old.data() + first * B;
          for (std::size_t r = 0; r < count; ++r) std::memcpy(old + r * B, P + r * ld, kn * sizeof(float));
          minplus_update(P, ld, old, B, Dkk, ld, count, kn, kn, isa);
        }
      });
    });
    // Phase 3: every other block, a min-plus product of its column and row panels. One task
    // is a block row times a chunk of block columns, so A is packed once per chunk.
    tbb::parallel_for(std::size_t(0), nb * chunks, [&](std::size_t t) {
      const std::size_t ib = t / chunks;
      if (ib == kb || stopped()) return;  // a stop leaves D partly updated; the caller discards it
      float* row = D + ib * B * ld;
      off_diagonal(t % chunks, kb, [&](std::size_t first, std::size_t last) {
        minplus_update(row + first, ld, row + k0, ld, D + k0 * ld + first, ld, extent(ib), last - first, kn, isa);
      });
    });
  }
  return !stopped();
}

}  // namespace taws::kernels
