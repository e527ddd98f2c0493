#pragma once
// Per-ISA entry points behind the dispatcher in MinPlus.cpp. Each namespace
// is implemented in its own translation unit compiled with that ISA's flags.
#include <cstddef>
#include <limits>

namespace taws::kernels {

#define TAWS_MINPLUS_DECLARE(ns)                                                                                      \
  namespace ns {                                                                                                      \
  void minplus_update(float* C, std::size_t ldc, const float* A, std::size_t lda, const float* B, std::size_t ldb,    \
                      std::size_t m, std::size_t n, std::size_t depth);                                               \
  void minplus_vector(float* y, const float* x, const float* M, std::size_t ldm, std::size_t rows, std::size_t cols); \
  /* Floyd–Warshall in place on one n x n block (phase 1 of the blocked driver):        */                          \
  /* for k, for i: a = D[i][k]; D[i][j] = min(D[i][j], a + D[k][j]) for all j.          */                            \
  void block_closure(float* D, std::size_t ld, std::size_t n);                                                        \
  }

TAWS_MINPLUS_DECLARE(scalar)
TAWS_MINPLUS_DECLARE(avx2)
TAWS_MINPLUS_DECLARE(avx512)

#undef TAWS_MINPLUS_DECLARE

// Cache blocking and packing shared by the SIMD units, around a register-
// blocked micro-kernel K supplied by each unit. K must live in that unit's
// anonymous namespace: every instantiation then has internal linkage, so code
// compiled with one ISA's flags can never be picked by the linker for another.
// For the same reason nothing here calls a non-template inline helper.
//
// K provides:
//   kMr, kNr      tile of C held in registers (rows, columns)
//   kKc, kMc      depth and row block packed per pass (A block kMc x kKc stays in L2)
//   tile(rows, cols, depth, Ap, Bp, C, ldc)
//                 C[r][c] = min(C[r][c], min_k Ap[k*kMr + r] + Bp[k*kNr + c]), k ascending,
//                 for r < rows <= kMr, c < cols <= kNr
//   row_update(dst, a, src, cols)
//                 dst[j] = min(dst[j], a + src[j]); dst may equal src
//
// Every element sees exactly the operations of the scalar reference, in the
// same k order, so the results are bit-identical to it.
namespace detail {

template <class K>
struct BlockedMinPlus {
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  static std::size_t smaller(std::size_t a, std::size_t b) { return a < b ? a : b; }

  // A[0..mc) x [0..kc) into kMr-row micro-panels: panel p holds Ap[p*kMr*kc + k*kMr + r].
  // A last, partial panel keeps its stride; tile() never reads the rows it lacks.
  static void pack_a(float* Ap, const float* A, std::size_t lda, std::size_t mc, std::size_t kc) {
    for (std::size_t p = 0; p < mc; p += K::kMr) {
      const std::size_t rows = smaller(K::kMr, mc - p);
      float* dst = Ap + p * kc;
      for (std::size_t r = 0; r < rows; ++r) {
        const float* src = A + (p + r) * lda;
        for (std::size_t k = 0; k < kc; ++k) dst[k * K::kMr + r] = src[k];
      }
    }
  }

  static constexpr int kL1 = 3, kL2 = 2;  // __builtin_prefetch locality: into L1, into L2
  static constexpr std::size_t kLineFloats = 64 / sizeof(float);

  // Every cache line of row[0..count), whatever its alignment.
  template <int Write, int Locality>
  static void prefetch_row(const float* row, std::size_t count) {
    for (std::size_t j = 0; j < count; j += kLineFloats) __builtin_prefetch(row + j, Write, Locality);
    __builtin_prefetch(row + count - 1, Write, Locality);
  }

  // B[0..kc) x [0..nc) into one kNr-wide micro-panel, padded with +inf: the lanes of a
  // partial last vector are computed (never stored) on harmless values.
  // Its rows are a cache line or so each, ldb apart, which no hardware prefetcher follows:
  // the lines of the panel packed next (next_nc columns from next) are requested into L2 now.
  static void pack_b(float* Bp, const float* B, std::size_t ldb, std::size_t kc, std::size_t nc, const float* next,
                     std::size_t next_nc) {
    for (std::size_t k = 0; k < kc; ++k) {
      const float* src = B + k * ldb;
      if (next_nc > 0) prefetch_row<0, kL2>(next + k * ldb, next_nc);
      float* dst = Bp + k * K::kNr;
      for (std::size_t j = 0; j < nc; ++j) dst[j] = src[j];
      for (std::size_t j = nc; j < K::kNr; ++j) dst[j] = kInf;
    }
  }

  // The next tile of C is likely outside the caches; ask for it while this one computes.
  static void prefetch_tile(const float* C, std::size_t ldc, std::size_t rows, std::size_t cols) {
    for (std::size_t r = 0; r < rows; ++r) prefetch_row<1, kL1>(C + r * ldc, cols);
  }

  static void update(float* C, std::size_t ldc, const float* A, std::size_t lda, const float* B, std::size_t ldb,
                     std::size_t m, std::size_t n, std::size_t depth) {
    // Fixed per-thread scratch: no allocation on the hot path.
    alignas(64) static thread_local float a_pack[K::kMc * K::kKc];
    alignas(64) static thread_local float b_pack[K::kKc * K::kNr];
    for (std::size_t pc = 0; pc < depth; pc += K::kKc) {
      const std::size_t kc = smaller(K::kKc, depth - pc);
      for (std::size_t ic = 0; ic < m; ic += K::kMc) {
        const std::size_t mc = smaller(K::kMc, m - ic);
        pack_a(a_pack, A + ic * lda + pc, lda, mc, kc);
        for (std::size_t jc = 0; jc < n; jc += K::kNr) {
          const std::size_t nc = smaller(K::kNr, n - jc);
          // The next panel is to the right, or the first one again for the next row block.
          const std::size_t next_jc = jc + nc < n ? jc + nc : 0;
          const bool more = jc + nc < n || ic + mc < m;
          const std::size_t next_nc = more ? smaller(K::kNr, n - next_jc) : 0;
          pack_b(b_pack, B + pc * ldb + jc, ldb, kc, nc, B + pc * ldb + next_jc, next_nc);
          for (std::size_t ir = 0; ir < mc; ir += K::kMr) {
            float* c = C + (ic + ir) * ldc + jc;
            if (ir + K::kMr < mc) prefetch_tile(c + K::kMr * ldc, ldc, smaller(K::kMr, mc - ir - K::kMr), nc);
            K::tile(smaller(K::kMr, mc - ir), nc, kc, a_pack + ir * kc, b_pack, c, ldc);
          }
        }
      }
    }
  }

  // Sequential in k like the reference; rows whose D[i][k] is +inf cannot improve and are skipped.
  static void block_closure(float* D, std::size_t ld, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      const float* dk = D + k * ld;
      for (std::size_t i = 0; i < n; ++i) {
        const float a = D[i * ld + k];
        if (a != kInf) K::row_update(D + i * ld, a, dk, n);
      }
    }
  }
};

}  // namespace detail

}  // namespace taws::kernels
