// Blocked min-plus Floyd–Warshall on the GPU, the classic three phases per
// block step kb with 64 x 64 tiles in shared memory:
//   1. the diagonal tile closed on its own (one thread block),
//   2. the row and column panels through it (one thread block per tile),
//   3. every other tile C = min(C, A (x) B) from its column and row panel
//      tiles: 16 x 16 threads, each holding a 4 x 4 block of C in registers
//      and reading A and B from shared memory as 4-wide vectors.
// The float form uses fminf(a + b, c); the int32 form uses Hopper's DPX
// __viaddmin_s32 (one instruction; emulated before sm_90).
//
// The matrix lives on the device padded to a multiple of the tile edge: the
// padding nodes have no edges (+inf, 0 on their diagonal), so no kernel needs
// edge handling and every shortest path among real nodes is unchanged.
#include <cmath>

#include "cuda/CudaSupport.cuh"

namespace taws::kernels {

namespace {

constexpr int kTile = 64;
constexpr int kThreadsX = 16, kThreadsY = 16;
constexpr int kPer = kTile / kThreadsX;  // 4 x 4 outputs per thread
// Shared rows padded so that column reads (phases 1, 2) and transposed stores (phase 3) spread over banks;
// 68 floats keep 16-byte alignment for the vector reads.
constexpr int kPad = 4;
constexpr int kStride = kTile + kPad;

struct FloatCost {
  using T = float;
  using T4 = float4;
  static __device__ T infinity() { return INFINITY; }
  static __device__ __forceinline__ T relax(T c, T a, T b) { return fminf(a + b, c); }
};

struct FixedCost {
  using T = int;
  using T4 = int4;
  static __device__ T infinity() { return kFixedInfinity; }
  static __device__ __forceinline__ T relax(T c, T a, T b) { return __viaddmin_s32(a, b, c); }
};

template <class Cost>
__global__ void fill_kernel(typename Cost::T* D, std::size_t padded) {
  const std::size_t i = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= padded * padded) return;
  D[i] = (i / padded == i % padded) ? typename Cost::T(0) : Cost::infinity();
}

// Phase 1: the diagonal tile, sequential in k. Row k and column k do not
// change in step k (D[k][k] >= 0), so reading them while others write is safe.
template <class Cost>
__global__ void diagonal_kernel(typename Cost::T* D, std::size_t ld, int kb) {
  using T = typename Cost::T;
  __shared__ T s[kTile][kStride];
  const int tx = threadIdx.x, ty = threadIdx.y;
  T* tile = D + std::size_t(kb) * kTile * ld + std::size_t(kb) * kTile;
  for (int r = ty; r < kTile; r += kThreadsY)
    for (int c = tx; c < kTile; c += kThreadsX) s[r][c] = tile[std::size_t(r) * ld + c];
  __syncthreads();
  for (int k = 0; k < kTile; ++k) {
    for (int r = ty; r < kTile; r += kThreadsY) {
      const T a = s[r][k];
      for (int c = tx; c < kTile; c += kThreadsX) s[r][c] = Cost::relax(s[r][c], a, s[k][c]);
    }
    __syncthreads();
  }
  for (int r = ty; r < kTile; r += kThreadsY)
    for (int c = tx; c < kTile; c += kThreadsX) tile[std::size_t(r) * ld + c] = s[r][c];
}

// Phase 2: blockIdx.y == 0 the row panel tile (kb, t), 1 the column panel tile (t, kb).
template <class Cost>
__global__ void panel_kernel(typename Cost::T* D, std::size_t ld, int kb) {
  using T = typename Cost::T;
  const int t = blockIdx.x;
  if (t == kb) return;
  __shared__ T diag[kTile][kStride];
  __shared__ T own[kTile][kStride];
  const int tx = threadIdx.x, ty = threadIdx.y;
  const bool row_panel = blockIdx.y == 0;
  const T* dkk = D + std::size_t(kb) * kTile * ld + std::size_t(kb) * kTile;
  T* tile = row_panel ? D + std::size_t(kb) * kTile * ld + std::size_t(t) * kTile
                      : D + std::size_t(t) * kTile * ld + std::size_t(kb) * kTile;
  for (int r = ty; r < kTile; r += kThreadsY)
    for (int c = tx; c < kTile; c += kThreadsX) {
      diag[r][c] = dkk[std::size_t(r) * ld + c];
      own[r][c] = tile[std::size_t(r) * ld + c];
    }
  __syncthreads();
  for (int k = 0; k < kTile; ++k) {
    for (int r = ty; r < kTile; r += kThreadsY)
      for (int c = tx; c < kTile; c += kThreadsX) {
        // Row panel: paths i -> k inside the diagonal block, then k -> j as known.
        // Column panel: i -> k as known, then k -> j inside the diagonal block.
        own[r][c] =
            row_panel ? Cost::relax(own[r][c], diag[r][k], own[k][c]) : Cost::relax(own[r][c], own[r][k], diag[k][c]);
      }
    __syncthreads();
  }
  for (int r = ty; r < kTile; r += kThreadsY)
    for (int c = tx; c < kTile; c += kThreadsX) tile[std::size_t(r) * ld + c] = own[r][c];
}

// Phase 3: C(ib, jb) = min(C, A(ib, kb) (x) B(kb, jb)), register-blocked 4 x 4 per thread.
template <class Cost>
__global__ void __launch_bounds__(kThreadsX* kThreadsY) outer_kernel(typename Cost::T* D, std::size_t ld, int kb) {
  using T = typename Cost::T;
  using T4 = typename Cost::T4;
  const int ib = blockIdx.y, jb = blockIdx.x;
  if (ib == kb || jb == kb) return;
  __shared__ __align__(16) T a_t[kTile][kStride];  // A transposed: a_t[k][i]
  __shared__ __align__(16) T b[kTile][kStride];
  const int tx = threadIdx.x, ty = threadIdx.y;
  const int linear = ty * kThreadsX + tx;
  const T* A = D + std::size_t(ib) * kTile * ld + std::size_t(kb) * kTile;
  const T* B = D + std::size_t(kb) * kTile * ld + std::size_t(jb) * kTile;
  T* C = D + std::size_t(ib) * kTile * ld + std::size_t(jb) * kTile;
  // 4096 entries per tile, 256 threads: 16 each, as coalesced 4-wide loads.
  constexpr int kVecsPerRow = kTile / 4;
  for (int v = linear; v < kTile * kVecsPerRow; v += kThreadsX * kThreadsY) {
    const int r = v / kVecsPerRow, c = (v % kVecsPerRow) * 4;
    const T4 av = *reinterpret_cast<const T4*>(A + std::size_t(r) * ld + c);
    a_t[c + 0][r] = av.x;
    a_t[c + 1][r] = av.y;
    a_t[c + 2][r] = av.z;
    a_t[c + 3][r] = av.w;
    *reinterpret_cast<T4*>(&b[r][c]) = *reinterpret_cast<const T4*>(B + std::size_t(r) * ld + c);
  }
  T acc[kPer][kPer];
  const int r0 = ty * kPer, c0 = tx * kPer;
#pragma unroll
  for (int i = 0; i < kPer; ++i) {
    const T4 cv = *reinterpret_cast<const T4*>(C + std::size_t(r0 + i) * ld + c0);
    acc[i][0] = cv.x;
    acc[i][1] = cv.y;
    acc[i][2] = cv.z;
    acc[i][3] = cv.w;
  }
  __syncthreads();
#pragma unroll 8
  for (int k = 0; k < kTile; ++k) {
    const T4 av = *reinterpret_cast<const T4*>(&a_t[k][r0]);
    const T4 bv = *reinterpret_cast<const T4*>(&b[k][c0]);
    const T ar[kPer] = {av.x, av.y, av.z, av.w};
    const T bc[kPer] = {bv.x, bv.y, bv.z, bv.w};
#pragma unroll
    for (int i = 0; i < kPer; ++i)
#pragma unroll
      for (int j = 0; j < kPer; ++j) acc[i][j] = Cost::relax(acc[i][j], ar[i], bc[j]);
  }
#pragma unroll
  for (int i = 0; i < kPer; ++i) {
    T4 cv;
    cv.x = acc[i][0];
    cv.y = acc[i][1];
    cv.z = acc[i][2];
    cv.w = acc[i][3];
    *reinterpret_cast<T4*>(C + std::size_t(r0 + i) * ld + c0) = cv;
  }
}

// Rounds (diagonal blocks) between two looks at the stop check.
constexpr std::size_t kStopCheckRounds = 16;

template <class Cost>
bool floyd_warshall_device(typename Cost::T* D, std::size_t n, std::size_t ld, std::string* error, CudaTiming* timing,
                           StopCheck stop) {
  using T = typename Cost::T;
  if (n == 0) return true;
  if (!cuda::device_ready(error)) return false;
  cuda::CallTimer timer(timing);
  const std::size_t nb = (n + kTile - 1) / kTile;
  const std::size_t padded = nb * kTile;
  cuda::DeviceArray<T> d;
  if (!d.reserve(padded * padded, error)) return false;
  constexpr unsigned kFillThreads = 256;
  fill_kernel<Cost><<<cuda::blocks_for(padded * padded, kFillThreads), kFillThreads>>>(d.get(), padded);
  if (!cuda::launched("fill_kernel", error)) return false;
  if (!cuda::ok(cudaMemcpy2D(d.get(), padded * sizeof(T), D, ld * sizeof(T), n * sizeof(T), n, cudaMemcpyHostToDevice),
                "cudaMemcpy2D to device", error)) {
    return false;
  }
  const dim3 threads(kThreadsX, kThreadsY);
  timer.kernels_begin();
  for (std::size_t kb = 0; kb < nb; ++kb) {
    // Launches run ahead of the GPU: wait for the queue every few rounds so that
    // a stop request is honoured within those rounds, not after the whole run.
    if (stop.fn && kb % kStopCheckRounds == 0 && kb > 0) {
      if (!cuda::ok(cudaDeviceSynchronize(), "floyd_warshall kernels", error)) return false;
      if (stop()) {
        if (error) *error = "stopped";
        return false;
      }
    }
    diagonal_kernel<Cost><<<1, threads>>>(d.get(), padded, int(kb));
    if (nb > 1) {
      panel_kernel<Cost><<<dim3(unsigned(nb), 2), threads>>>(d.get(), padded, int(kb));
      outer_kernel<Cost><<<dim3(unsigned(nb), unsigned(nb)), threads>>>(d.get(), padded, int(kb));
    }
  }
  timer.kernels_end();
  if (!cuda::launched("floyd_warshall kernels", error)) return false;
  if (!cuda::ok(cudaMemcpy2D(D, ld * sizeof(T), d.get(), padded * sizeof(T), n * sizeof(T), n, cudaMemcpyDeviceToHost),
                "floyd_warshall", error)) {
    return false;
  }
  timer.finish();
  return true;
}

}  // namespace

bool floyd_warshall_cuda(float* D, std::size_t n, std::size_t ld, std::string* error, CudaTiming* timing,
                         StopCheck stop) {
  return floyd_warshall_device<FloatCost>(D, n, ld, error, timing, stop);
}

bool floyd_warshall_fixed_cuda(std::int32_t* D, std::size_t n, std::size_t ld, std::string* error, CudaTiming* timing,
                               StopCheck stop) {
  static_assert(sizeof(int) == sizeof(std::int32_t));
  return floyd_warshall_device<FixedCost>(reinterpret_cast<int*>(D), n, ld, error, timing, stop);
}

}  // namespace taws::kernels
