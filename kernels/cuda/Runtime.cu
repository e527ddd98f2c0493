// The CUDA back end's runtime side: device discovery, the resident grid, and
// the measured min-plus register peak the benchmarks compare against.
#include <cstdio>
#include <type_traits>

#include "cuda/CudaSupport.cuh"

namespace taws::kernels {

using cuda::ok;

bool cuda_compiled() {
  return true;
}

int cuda_device_count() {
  static const int count = [] {
    int n = 0;
    if (cudaGetDeviceCount(&n) != cudaSuccess) {
      cudaGetLastError();
      return 0;
    }
    return n;
  }();
  return count;
}

std::string cuda_device_description() {
  int n = 0;
  const cudaError_t status = cudaGetDeviceCount(&n);
  if (status != cudaSuccess) {
    cudaGetLastError();
    return cudaGetErrorString(status);
  }
  if (n == 0) return "no CUDA device";
  cudaDeviceProp p{};
  if (cudaGetDeviceProperties(&p, 0) != cudaSuccess) {
    cudaGetLastError();
    return "device 0: properties unavailable";
  }
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  // The name is bounded (cudaDeviceProp::name holds 256 bytes), so the text always fits.
  char text[512];
  std::snprintf(text, sizeof text, "%.255s, sm_%d%d, %d SMs, %.1f GiB", p.name, p.major, p.minor, p.multiProcessorCount,
                double(p.totalGlobalMem) / kGiB);
  return text;
}

CudaGrid::CudaGrid(const GridMask& mask, std::string* error) : width_(mask.width), height_(mask.height) {
  if (!cuda::device_ready(error)) return;
  auto impl = std::make_unique<Impl>();
  const std::size_t cells = std::size_t(mask.width) * mask.height;
  if (!impl->mask.upload(mask.blocked, cells, error)) return;
  impl_ = std::move(impl);
}

CudaGrid::~CudaGrid() = default;

namespace {

// Independent accumulators per thread: many more than the add + min latency
// times the issue rate, so the loop runs at the throughput limit.
constexpr int kPeakRows = 4, kPeakCols = 4;
constexpr long kPeakTrips = 1L << 16;
constexpr unsigned kPeakThreads = 256;
constexpr unsigned kPeakBlocksPerSm = 8;

// c_ij = min(a_i + b_j, c_ij) on registers. The empty asm makes every b opaque
// on every trip, so nothing is hoisted or folded; the final store keeps the
// accumulators alive (never taken: `sink_flag` is 0).
template <bool Fixed>
__global__ void peak_kernel(long trips, int sink_flag, float* sink_f, int* sink_i) {
  using T = std::conditional_t<Fixed, int, float>;
  T a[kPeakRows], b[kPeakCols], c[kPeakRows][kPeakCols];
  for (int r = 0; r < kPeakRows; ++r) a[r] = T(threadIdx.x + r);
  for (int k = 0; k < kPeakCols; ++k) b[k] = T(blockIdx.x + k);
  for (int r = 0; r < kPeakRows; ++r)
    for (int k = 0; k < kPeakCols; ++k) c[r][k] = T(1 << 29);
  for (long t = 0; t < trips; ++t) {
#pragma unroll
    for (int k = 0; k < kPeakCols; ++k) {
      if constexpr (Fixed) {
        asm volatile("" : "+r"(b[k]));
      } else {
        asm volatile("" : "+f"(b[k]));
      }
    }
#pragma unroll
    for (int r = 0; r < kPeakRows; ++r)
#pragma unroll
      for (int k = 0; k < kPeakCols; ++k) {
        if constexpr (Fixed) {
          c[r][k] = __viaddmin_s32(a[r], b[k], c[r][k]);
        } else {
          c[r][k] = fminf(a[r] + b[k], c[r][k]);
        }
      }
  }
  if (sink_flag) {
    T s = c[0][0];
    for (int r = 0; r < kPeakRows; ++r)
      for (int k = 0; k < kPeakCols; ++k) s = s < c[r][k] ? s : c[r][k];
    if constexpr (Fixed) {
      sink_i[threadIdx.x] = s;
    } else {
      sink_f[threadIdx.x] = s;
    }
  }
}

}  // namespace

bool cuda_minplus_peak(double* minplus_per_s, bool fixed, std::string* error) {
  if (!cuda::device_ready(error)) return false;
  int sms = 0;
  if (!ok(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, 0), "cudaDeviceGetAttribute", error)) {
    return false;
  }
  const unsigned blocks = unsigned(sms) * kPeakBlocksPerSm;
  cudaEvent_t begin, end;
  cudaEventCreate(&begin);
  cudaEventCreate(&end);
  float best_ms = 0.0f;
  // The first run warms the clocks up; the best of the rest counts.
  constexpr int kRuns = 4;
  for (int run = 0; run < kRuns; ++run) {
    cudaEventRecord(begin);
    if (fixed) {
      peak_kernel<true><<<blocks, kPeakThreads>>>(kPeakTrips, 0, nullptr, nullptr);
    } else {
      peak_kernel<false><<<blocks, kPeakThreads>>>(kPeakTrips, 0, nullptr, nullptr);
    }
    cudaEventRecord(end);
    if (!cuda::launched("peak_kernel", error) || !ok(cudaEventSynchronize(end), "peak_kernel", error)) {
      cudaEventDestroy(begin);
      cudaEventDestroy(end);
      return false;
    }
    float ms = 0.0f;
    cudaEventElapsedTime(&ms, begin, end);
    if (run > 0 && (best_ms == 0.0f || ms < best_ms)) best_ms = ms;
  }
  cudaEventDestroy(begin);
  cudaEventDestroy(end);
  const double ops = double(blocks) * kPeakThreads * double(kPeakTrips) * kPeakRows * kPeakCols;
  *minplus_per_s = ops / (double(best_ms) * 1e-3);
  return true;
}

}  // namespace taws::kernels
