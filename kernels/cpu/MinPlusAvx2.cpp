// avx2 build of the min-plus kernels (compiled with this ISA's flags only).
// Register-blocked like a GEMM micro-kernel: a 6 x 16 tile of C lives in 12
// ymm accumulators (of the 16 registers); per k it loads two B vectors,
// broadcasts A[i][k] and does one add and one min per accumulator. Partial
// column vectors at the edges use masked loads/stores. Packing and cache
// blocking: detail::BlockedMinPlus in MinPlusImpl.h.
#include <immintrin.h>

#include <cstddef>

#include "cpu/MinPlusImpl.h"

namespace taws::kernels::avx2 {

namespace {

constexpr std::size_t kLanes = 8;
constexpr std::size_t kTileRows = 6;
constexpr std::size_t kTileVecs = 2;
// minplus_vector keeps this many vectors of y in registers while it streams M.
constexpr std::size_t kVectorVecs = 8;

// All-ones in the first `count` lanes (count <= kLanes), for maskload/maskstore.
__m256i lane_mask(std::size_t count) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(count)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

// min(c, a + b) exactly as the reference std::min(c, a + b): _mm256_min_ps(x, y)
// returns y unless x < y, so the candidate goes first and ties keep c.
inline __m256 relax(__m256 c, __m256 a, __m256 b) {
  return _mm256_min_ps(_mm256_add_ps(a, b), c);
}

// Masked: the last vector of each row is partial. vmaskmovps is slow on some cores,
// so full tiles use plain loads and stores.
template <std::size_t Rows, std::size_t Vecs, bool Masked = true>
void tile_kernel(std::size_t depth, const float* Ap, const float* Bp, float* C, std::size_t ldc, __m256i last) {
  constexpr std::size_t kNr = kTileVecs * kLanes;
  __m256 acc[Rows][Vecs];
#pragma GCC unroll 8
  for (std::size_t i = 0; i < Rows; ++i)
#pragma GCC unroll 4
    for (std::size_t v = 0; v < Vecs; ++v)
      acc[i][v] = !Masked || v + 1 < Vecs ? _mm256_loadu_ps(C + i * ldc + v * kLanes)
                                          : _mm256_maskload_ps(C + i * ldc + v * kLanes, last);
  for (std::size_t k = 0; k < depth; ++k) {
    const float* a = Ap + k * kTileRows;
    const float* b = Bp + k * kNr;
    __m256 bv[Vecs];
#pragma GCC unroll 4
    for (std::size_t v = 0; v < Vecs; ++v) bv[v] = _mm256_load_ps(b + v * kLanes);
#pragma GCC unroll 8
    for (std::size_t i = 0; i < Rows; ++i) {
      const __m256 ai = _mm256_broadcast_ss(a + i);
#pragma GCC unroll 4
      for (std::size_t v = 0; v < Vecs; ++v) acc[i][v] = relax(acc[i][v], ai, bv[v]);
    }
  }
#pragma GCC unroll 8
  for (std::size_t i = 0; i < Rows; ++i)
#pragma GCC unroll 4
    for (std::size_t v = 0; v < Vecs; ++v) {
      if (!Masked || v + 1 < Vecs)
        _mm256_storeu_ps(C + i * ldc + v * kLanes, acc[i][v]);
      else
        _mm256_maskstore_ps(C + i * ldc + v * kLanes, last, acc[i][v]);
    }
}

using TileFn = void (*)(std::size_t, const float*, const float*, float*, std::size_t, __m256i);

template <std::size_t Rows>
struct TileRow {
  static constexpr TileFn fns[kTileVecs] = {&tile_kernel<Rows, 1>, &tile_kernel<Rows, 2>};
};

// [rows - 1][vectors - 1]
constexpr const TileFn* kTiles[kTileRows] = {TileRow<1>::fns, TileRow<2>::fns, TileRow<3>::fns,
                                             TileRow<4>::fns, TileRow<5>::fns, TileRow<6>::fns};

struct Kernel {
  static constexpr std::size_t kMr = kTileRows;
  static constexpr std::size_t kNr = kTileVecs * kLanes;
  // Packed per pass: A block kMc x kKc (L2), B micro-panel kKc x kNr (L1/L2), reused by
  // every tile of the block; measured best on Zen 5 at 2048^3 (128/192/256/384 deep tried).
  static constexpr std::size_t kKc = 256;
  static constexpr std::size_t kMc = 120;

  static void tile(std::size_t rows, std::size_t cols, std::size_t depth, const float* Ap, const float* Bp, float* C,
                   std::size_t ldc) {
    if (rows == kMr && cols == kNr) return tile_kernel<kTileRows, kTileVecs, false>(depth, Ap, Bp, C, ldc, __m256i{});
    const std::size_t vecs = (cols + kLanes - 1) / kLanes;
    kTiles[rows - 1][vecs - 1](depth, Ap, Bp, C, ldc, lane_mask(cols - (vecs - 1) * kLanes));
  }

  static void row_update(float* dst, float a, const float* src, std::size_t cols) {
    const __m256 av = _mm256_set1_ps(a);
    std::size_t j = 0;
    for (; j + kLanes <= cols; j += kLanes)
      _mm256_storeu_ps(dst + j, relax(_mm256_loadu_ps(dst + j), av, _mm256_loadu_ps(src + j)));
    for (; j < cols; ++j) {
      const float t = a + src[j];
      if (t < dst[j]) dst[j] = t;
    }
  }
};

using Blocked = detail::BlockedMinPlus<Kernel>;

// y[0 .. Vecs*8) (last vector masked) held in registers while all rows of M stream past.
template <std::size_t Vecs>
void vector_chunk(float* y, const float* x, const float* M, std::size_t ldm, std::size_t rows, __m256i last) {
  __m256 acc[Vecs];
#pragma GCC unroll 8
  for (std::size_t v = 0; v < Vecs; ++v)
    acc[v] = v + 1 < Vecs ? _mm256_loadu_ps(y + v * kLanes) : _mm256_maskload_ps(y + v * kLanes, last);
  for (std::size_t i = 0; i < rows; ++i) {
    // +inf + anything is +inf and never lowers y: skipping the row is exact.
    if (x[i] == Blocked::kInf) continue;
    const __m256 a = _mm256_set1_ps(x[i]);
    const float* m = M + i * ldm;
#pragma GCC unroll 8
    for (std::size_t v = 0; v < Vecs; ++v) {
      const __m256 b = v + 1 < Vecs ? _mm256_loadu_ps(m + v * kLanes) : _mm256_maskload_ps(m + v * kLanes, last);
      acc[v] = relax(acc[v], a, b);
    }
  }
#pragma GCC unroll 8
  for (std::size_t v = 0; v < Vecs; ++v) {
    if (v + 1 < Vecs)
      _mm256_storeu_ps(y + v * kLanes, acc[v]);
    else
      _mm256_maskstore_ps(y + v * kLanes, last, acc[v]);
  }
}

using VectorFn = void (*)(float*, const float*, const float*, std::size_t, std::size_t, __m256i);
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

}  // namespace taws::kernels::avx2
