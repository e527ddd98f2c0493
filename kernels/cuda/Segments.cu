// Batched segment validity on the GPU: one thread per segment walks the exact
// grid traversal of GridWalk.h (the CPU twin's code) over the resident mask,
// read through the read-only data cache.
#include "cuda/CudaSupport.cuh"

namespace taws::kernels {

namespace {

constexpr unsigned kThreads = 256;

__global__ void segments_kernel(const std::uint8_t* __restrict__ mask, std::uint32_t width, std::uint32_t height,
                                const double* __restrict__ segments, std::size_t count, bool exempt_end_cell,
                                std::uint8_t* __restrict__ out) {
  const std::size_t i = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= count) return;
  const double2 from = reinterpret_cast<const double2*>(segments)[2 * i];
  const double2 to = reinterpret_cast<const double2*>(segments)[2 * i + 1];
  out[i] = walk::segment_clear(width, height, from.x, from.y, to.x, to.y, exempt_end_cell,
                               [mask](std::uint64_t c) { return __ldg(mask + c) != 0; });
}

}  // namespace

bool segments_clear_cuda(const CudaGrid& grid, const double* segments, std::size_t count, std::uint8_t* out,
                         bool exempt_end_cell, std::string* error, CudaTiming* timing) {
  if (count == 0) return true;
  if (!grid.valid()) {
    if (error) *error = "segments_clear_cuda: the grid is not on the device";
    return false;
  }
  cuda::CallTimer timer(timing);
  CudaGrid::Impl& g = *grid.impl();
  std::lock_guard lock(g.mutex);
  if (!g.segments.upload(segments, 4 * count, error) || !g.out.reserve(count, error)) return false;
  timer.kernels_begin();
  segments_kernel<<<cuda::blocks_for(count, kThreads), kThreads>>>(
      g.mask.get(), grid.width(), grid.height(), g.segments.get(), count, exempt_end_cell, g.out.get());
  timer.kernels_end();
  if (!cuda::launched("segments_kernel", error) || !g.out.download(out, count, error)) return false;
  timer.finish();
  return true;
}

}  // namespace taws::kernels
