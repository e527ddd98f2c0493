// avx512 build of the min-plus kernels (compiled with this ISA's flags only).
// Register-blocked like a GEMM micro-kernel: an 8 x 48 tile of C lives in 24
// zmm accumulators; per k it loads three B vectors, broadcasts A[i][k] and
// does one add and one min per accumulator. Edges use masked loads/stores.
// Packing and cache blocking: detail::BlockedMinPlus in MinPlusImpl.h.

// GCC 12 warns inside its own _mm512_min_ps (PR 105593, _mm512_undefined_ps); not our code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include <cstddef>

#include "cpu/MinPlusImpl.h"

namespace taws::kernels::avx512 {

namespace {

constexpr std::size_t kLanes = 16;
constexpr std::size_t kTileRows = 8;
constexpr std::size_t kTileVecs = 3;
// minplus_vector keeps this many vectors of y in registers while it streams M.
constexpr std::size_t kVectorVecs = 8;

__mmask16 lane_mask(std::size_t count) {
  return count >= kLanes ? __mmask16(0xFFFF) : __mmask16((1u << count) - 1u);
}

// min(c, a + b) exactly as the reference std::min(c, a + b): _mm512_min_ps(x, y)
// returns y unless x < y, so the candidate goes first and ties keep c.
inline __m512 relax(__m512 c, __m512 a, __m512 b) {
  return _mm512_min_ps(_mm512_add_ps(a, b), c);
}

template <std::size_t Rows, std::size_t Vecs>
void tile_kernel(std::size_t depth, const float* Ap, const float* Bp, float* C, std::size_t ldc, __mmask16 last) {
  constexpr std::size_t kNr = kTileVecs * kLanes;
  __m512 acc[Rows][Vecs];
#pragma GCC unroll 8
  for (std::size_t i = 0; i < Rows; ++i)
#pragma GCC unroll 4
    for (std::size_t v = 0; v < Vecs; ++v)
      acc[i][v] = v + 1 < Vecs ? _mm512_loadu_ps(C + i * ldc + v * kLanes)
                               : _mm512_maskz_loadu_ps(last, C + i * ldc + v * kLanes);
  for (std::size_t k = 0; k < depth; ++k) {
    const float* a = Ap + k * kTileRows;
    const float* b = Bp + k * kNr;
    __m512 bv[Vecs];
#pragma GCC unroll 4
    for (std::size_t v = 0; v < Vecs; ++v) bv[v] = _mm512_load_ps(b + v * kLanes);
#pragma GCC unroll 8
    for (std::size_t i = 0; i < Rows; ++i) {
      const __m512 ai = _mm512_set1_ps(a[i]);
#pragma GCC unroll 4
      for (std::size_t v = 0; v < Vecs; ++v) acc[i][v] = relax(acc[i][v], ai, bv[v]);
    }
  }
#pragma GCC unroll 8
  for (std::size_t i = 0; i < Rows; ++i)
#pragma GCC unroll 4
    for (std::size_t v = 0; v < Vecs; ++v) {
      if (v + 1 < Vecs)
        _mm512_storeu_ps(C + i * ldc + v * kLanes, acc[i][v]);
      else
        _mm512_mask_storeu_ps(C + i * ldc + v * kLanes, last, acc[i][v]);
    }
}

using TileFn = void (*)(std::size_t, const float*, const float*, float*, std::size_t, __mmask16);

template <std::size_t Rows>
struct TileRow {
  static constexpr TileFn fns[kTileVecs] = {&tile_kernel<Rows, 1>, &tile_kernel<Rows, 2>, &tile_kernel<Rows, 3>};
};

// [rows - 1][vectors - 1]
constexpr const TileFn* kTiles[kTileRows] = {TileRow<1>::fns, TileRow<2>::fns, TileRow<3>::fns, TileRow<4>::fns,
                                             TileRow<5>::fns, TileRow<6>::fns, TileRow<7>::fns, TileRow<8>::fns};

struct Kernel {
  static constexpr std::size_t kMr = kTileRows;
  static constexpr std::size_t kNr = kTileVecs * kLanes;
  // Packed per pass: A block kMc x kKc (L2), B micro-panel kKc x kNr (L1/L2), reused by
  // every tile of the block; measured best on Zen 5 at 2048^3 (128/192/256/384 deep tried).
  static constexpr std::size_t kKc = 256;
  static constexpr std::size_t kMc = 128;

  static void tile(std::size_t rows, std::size_t cols, std::size_t depth, const float* Ap, const float* Bp, float* C,
                   std::size_t ldc) {
    if (rows == kMr && cols == kNr) return tile_kernel<kTileRows, kTileVecs>(depth, Ap, Bp, C, ldc, lane_mask(kLanes));
    const std::size_t vecs = (cols + kLanes - 1) / kLanes;
    kTiles[rows - 1][vecs - 1](depth, Ap, Bp, C, ldc, lane_mask(cols - (vecs - 1) * kLanes));
  }

  static void row_update(float* dst, float a, const float* src, std::size_t cols) {
    const __m512 av = _mm512_set1_ps(a);
    std::size_t j = 0;
    for (; j + kLanes <= cols; j += kLanes)
      _mm512_storeu_ps(dst + j, relax(_mm512_loadu_ps(dst + j), av, _mm512_loadu_ps(src + j)));
    if (j < cols) {
      const __mmask16 m = lane_mask(cols - j);
      const __m512 d = _mm512_maskz_loadu_ps(m, dst + j), b = _mm512_maskz_loadu_ps(m, src + j);
      _mm512_mask_storeu_ps(dst + j, m, relax(d, av, b));
    }
  }
};

using Blocked = detail::BlockedMinPlus<Kernel>;

// y[0 .. Vecs*16) (last vector masked) held in registers while all rows of M stream past.
template <std::size_t Vecs>
void vector_chunk(float* y, const float* x, const float* M, std::size_t ldm, std::size_t rows, __mmask16 last) {
  __m512 acc[Vecs];
#pragma GCC unroll 8
  for (std::size_t v = 0; v < Vecs; ++v)
    acc[v] = v + 1 < Vecs ? _mm512_loadu_ps(y + v * kLanes) : _mm512_maskz_loadu_ps(last, y + v * kLanes);
  for (std::size_t i = 0; i < rows; ++i) {
    // +inf + anything is +inf and never lowers y: skipping the row is exact.
    if (x[i] == Blocked::kInf) continue;
    const __m512 a = _mm512_set1_ps(x[i]);
    const float* m = M + i * ldm;
#pragma GCC unroll 8
    for (std::size_t v = 0; v < Vecs; ++v) {
      const __m512 b = v + 1 < Vecs ? _mm512_loadu_ps(m + v * kLanes) : _mm512_maskz_loadu_ps(last, m + v * kLanes);
      acc[v] = relax(acc[v], a, b);
    }
  }
#pragma GCC unroll 8
  for (std::size_t v = 0; v < Vecs; ++v) {
    if (v + 1 < Vecs)
      _mm512_storeu_ps(y + v * kLanes, acc[v]);
    else
      _mm512_mask_storeu_ps(y + v * kLanes, last, acc[v]);
  }
}

using VectorFn = void (*)(float*, const float*, const float*, std::size_t, std::size_t, __mmask16);
constexpr VectorFn kVectorChunks[kVectorVecs] = {&vector_chunk<1>, &vector_chunk<2>, &vector_chunk<3>,
                                                 &vector_chunk<4>, &vector_chunk<5>, &vector_chunk<6>,
                                                 &vector_chunk<7>, &vector_chunk<8>};

}  // namespace

void minplus_update(float* C, std::size_t ldc, const float* A, std::size_t lda, const float* B, std::size_t ldb,
                    std::size_t m, std::size_t n, std::size_t depth) {
  Blocked::update(C, ldc, A, lda, B, ldb, m, n, depth);
}

void minplus_vector(float* y, const float* x, const float* M, std::size_t ldm, std::size_t rows, std::size_t cols) {
  constexpr std::size_t kChunk = kVectorVecs * kLanes;
  for (std::size_t j = 0; j < cols; j += kChunk) {
    const std::size_t width = cols - j < kChunk ? cols - j : kChunk;
    const std::size_t vecs = (width + kLanes - 1) / kLanes;
    kVectorChunks[vecs - 1](y + j, x, M + j, ldm, rows, lane_mask(width - (vecs - 1) * kLanes));
  }
}

void block_closure(float* D, std::size_t ld, std::size_t n) {
  Blocked::block_closure(D, ld, n);
}

}  // namespace taws::kernels::avx512

#pragma GCC diagnostic pop
