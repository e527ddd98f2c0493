// Whole-roadmap scoring of the built-in families on the GPU: one thread per
// (configuration, function), the rules of ScoreRules.h (the CPU twins' code),
// rings with the exact line-of-sight traversal over the occupied cells.
#include <algorithm>

#include "cuda/CudaSupport.cuh"
#include "taws/kernels/ScoreRules.h"

namespace taws::kernels {

namespace {

constexpr unsigned kThreads = 256;
// Functions per launch row of the grid (gridDim.y); more loop inside the kernel.
constexpr unsigned kMaxGridRows = 65535;

struct RingArgs {
  const double* cx;
  const double* cy;
  const double* radius;
  const double* std_dev;
  std::size_t count;
  bool line_of_sight;
  const std::uint8_t* occupied;
  std::uint32_t width, height;
  GridFrame frame;
};

__global__ void rings_kernel(const double* __restrict__ x, const double* __restrict__ y, std::size_t n, RingArgs a,
                             float* __restrict__ out) {
  const std::size_t i = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const double px = x[i], py = y[i];
  for (std::size_t j = blockIdx.y; j < a.count; j += gridDim.y) {
    const rules::RingBounds b = rules::ring_bounds(a.radius[j], a.std_dev[j]);
    const double cx = a.cx[j], cy = a.cy[j];
    bool in = rules::inside(rules::distance_sq(px, py, cx, cy), b);
    if (in && a.line_of_sight) {
      double gx, gy, gcx, gcy;
      a.frame.to_grid(px, py, gx, gy);
      a.frame.to_grid(cx, cy, gcx, gcy);
      const std::uint8_t* cells = a.occupied;
      in = walk::segment_clear(a.width, a.height, gx, gy, gcx, gcy, true,
                               [cells](std::uint64_t c) { return __ldg(cells + c) != 0; });
    }
    out[j * n + i] = in ? 1.0f : 0.0f;
  }
}

struct ZoneArgs {
  const double* cx;
  const double* cy;
  const double* radius;
  const double* std_dev;
  const std::uint8_t* hard;
  std::size_t count;
};

__global__ void zones_kernel(const double* __restrict__ x, const double* __restrict__ y, std::size_t n, ZoneArgs a,
                             float* __restrict__ out) {
  const std::size_t i = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const double px = x[i], py = y[i];
  for (std::size_t j = blockIdx.y; j < a.count; j += gridDim.y) {
    const rules::RingBounds b = rules::ring_bounds(a.radius[j], a.std_dev[j]);
    const double d_sq = rules::distance_sq(px, py, a.cx[j], a.cy[j]);
    const bool in = rules::inside(d_sq, b);
    out[j * n + i] = !in ? 1.0f : a.hard[j] ? 0.0f : rules::soft_zone_value(d_sq, a.radius[j], a.std_dev[j]);
  }
}

// Configurations and per-function parameters on the device, the output back to the host.
struct Common {
  cuda::DeviceArray<double> x, y, params;
  cuda::DeviceArray<float> out;

  // params: `arrays` host arrays of `count` doubles each, packed one after another.
  bool upload(const double* hx, const double* hy, std::size_t n, std::initializer_list<const double*> arrays,
              std::size_t count, std::string* error) {
    if (!x.upload(hx, n, error) || !y.upload(hy, n, error) || !out.reserve(n * count, error)) return false;
    if (!params.reserve(arrays.size() * count, error)) return false;
    std::size_t k = 0;
    for (const double* a : arrays) {
      if (!cuda::ok(cudaMemcpy(params.get() + k * count, a, count * sizeof(double), cudaMemcpyHostToDevice),
                    "cudaMemcpy to device", error)) {
        return false;
      }
      ++k;
    }
    return true;
  }
  const double* param(std::size_t k, std::size_t count) const { return params.get() + k * count; }
  bool download(float* host, std::size_t stride, std::size_t n, std::size_t count, std::string* error) const {
    return cuda::ok(cudaMemcpy2D(host, stride * sizeof(float), out.get(), n * sizeof(float), n * sizeof(float), count,
                                 cudaMemcpyDeviceToHost),
                    "scoring", error);
  }
};

dim3 grid_for(std::size_t n, std::size_t count) {
  return dim3(cuda::blocks_for(n, kThreads), unsigned(std::min<std::size_t>(count, kMaxGridRows)));
}

}  // namespace

bool score_rings_cuda(const double* x, const double* y, std::size_t n, const RingSet& rings, const SightGrid* sight,
                      float* out, std::size_t stride, std::string* error, CudaTiming* timing) {
  if (n == 0 || rings.count == 0) return true;
  if (!cuda::device_ready(error)) return false;
  if (rings.line_of_sight && !sight) {
    if (error) *error = "score_rings_cuda: line of sight needs the sight grid";
    return false;
  }
  cuda::CallTimer timer(timing);
  Common c;
  if (!c.upload(x, y, n, {rings.cx, rings.cy, rings.radius, rings.std_dev}, rings.count, error)) return false;
  cuda::DeviceArray<std::uint8_t> occupied;
  RingArgs a{c.param(0, rings.count), c.param(1, rings.count), c.param(2, rings.count), c.param(3, rings.count),
             rings.count, rings.line_of_sight, nullptr, 0, 0, GridFrame{}};
  if (rings.line_of_sight) {
    const GridMask& m = sight->occupied;
    if (!occupied.upload(m.blocked, std::size_t(m.width) * m.height, error)) return false;
    a.occupied = occupied.get();
    a.width = m.width;
    a.height = m.height;
    a.frame = sight->frame;
  }
  timer.kernels_begin();
  rings_kernel<<<grid_for(n, rings.count), kThreads>>>(c.x.get(), c.y.get(), n, a, c.out.get());
  timer.kernels_end();
  if (!cuda::launched("rings_kernel", error) || !c.download(out, stride, n, rings.count, error)) return false;
  timer.finish();
  return true;
}

bool score_zones_cuda(const double* x, const double* y, std::size_t n, const ZoneSet& zones, float* out,
                      std::size_t stride, std::string* error, CudaTiming* timing) {
  if (n == 0 || zones.count == 0) return true;
  if (!cuda::device_ready(error)) return false;
  cuda::CallTimer timer(timing);
  Common c;
  if (!c.upload(x, y, n, {zones.cx, zones.cy, zones.radius, zones.std_dev}, zones.count, error)) return false;
  cuda::DeviceArray<std::uint8_t> hard;
  if (!hard.upload(zones.hard, zones.count, error)) return false;
  const ZoneArgs a{c.param(0, zones.count), c.param(1, zones.count), c.param(2, zones.count),
                   c.param(3, zones.count), hard.get(),            zones.count};
  timer.kernels_begin();
  zones_kernel<<<grid_for(n, zones.count), kThreads>>>(c.x.get(), c.y.get(), n, a, c.out.get());
  timer.kernels_end();
  if (!cuda::launched("zones_kernel", error) || !c.download(out, stride, n, zones.count, error)) return false;
  timer.finish();
  return true;
}

}  // namespace taws::kernels
