// Host-evaluated score primitives on the GPU: one thread per (configuration,
// function), the rules of ScorePrimitives.h (the CPU loops' code), line-of-sight
// gates with the exact grid traversal over the occupied cells.
#include <algorithm>

#include "cuda/CudaSupport.cuh"
#include "taws/kernels/ScorePrimitives.h"

namespace taws::kernels {

namespace {

constexpr unsigned kThreads = 256;
// Functions per launch row of the grid (gridDim.y); more loop inside the kernel.
constexpr unsigned kMaxGridRows = 65535;

struct SightArgs {
  const std::uint8_t* occupied = nullptr;
  std::uint32_t width = 0, height = 0;
  GridFrame frame;
};

__global__ void primitives_kernel(const double* __restrict__ x, const double* __restrict__ y, std::size_t n,
                                  ScoreProgram p, SightArgs sight, float* __restrict__ out) {
  const std::size_t i = std::size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const double px = x[i], py = y[i];
  for (std::size_t j = blockIdx.y; j < p.function_count; j += gridDim.y) {
    const ScoreFunction& f = p.functions[j];
    float v = rules::function_value(p, f, px, py);
    for (std::uint32_t k = 0; k < f.gate_count; ++k) {
      const ScoreGate& g = p.gates[f.first_gate + k];
      if (v == g.blocked) continue;
      double gx, gy, tx, ty;
      sight.frame.to_grid(px, py, gx, gy);
      sight.frame.to_grid(g.tx, g.ty, tx, ty);
      const std::uint8_t* cells = sight.occupied;
      if (!walk::segment_clear(sight.width, sight.height, gx, gy, tx, ty, g.exempt_target_cell != 0,
                               [cells](std::uint64_t c) { return __ldg(cells + c) != 0; })) {
        v = g.blocked;
      }
    }
    out[j * n + i] = v;
  }
}

// Copies one array of the program to the device (nothing when it is empty).
template <class T>
bool upload_part(cuda::DeviceArray<T>& to, const T* from, std::size_t count, std::string* error) {
  return count == 0 || to.upload(from, count, error);
}

}  // namespace

bool score_primitives_cuda(const ScoreProgram& program, const double* x, const double* y, std::size_t n, float* out,
                           std::size_t stride, const SightGrid* sight, std::string* error, CudaTiming* timing) {
  const std::size_t count = program.function_count;
  if (n == 0 || count == 0) return true;
  if (!cuda::device_ready(error)) return false;
  if (program.has_gates() && !sight) {
    if (error) *error = "score_primitives_cuda: line of sight needs the sight grid";
    return false;
  }
  cuda::CallTimer timer(timing);
  cuda::DeviceArray<double> dx, dy;
  cuda::DeviceArray<float> dout;
  cuda::DeviceArray<ScoreFunction> functions;
  cuda::DeviceArray<ScoreRegion> regions;
  cuda::DeviceArray<ScoreEdge> edges;
  cuda::DeviceArray<ScoreGate> gates;
  cuda::DeviceArray<std::uint8_t> occupied;
  if (!dx.upload(x, n, error) || !dy.upload(y, n, error) || !dout.reserve(n * count, error) ||
      !upload_part(functions, program.functions, count, error) ||
      !upload_part(regions, program.regions, program.region_count, error) ||
      !upload_part(edges, program.edges, program.edge_count, error) ||
      !upload_part(gates, program.gates, program.gate_count, error)) {
    return false;
  }
  const ScoreProgram on_device{functions.get(),    count,       regions.get(),     program.region_count, edges.get(),
                               program.edge_count, gates.get(), program.gate_count};
  SightArgs s;
  if (program.has_gates()) {
    const GridMask& m = sight->occupied;
    if (!occupied.upload(m.blocked, std::size_t(m.width) * m.height, error)) return false;
    s.occupied = occupied.get();
    s.width = m.width;
    s.height = m.height;
    s.frame = sight->frame;
  }
  timer.kernels_begin();
  const dim3 grid(cuda::blocks_for(n, kThreads), unsigned(std::min<std::size_t>(count, kMaxGridRows)));
  primitives_kernel<<<grid, kThreads>>>(dx.get(), dy.get(), n, on_device, s, dout.get());
  timer.kernels_end();
  if (!cuda::launched("primitives_kernel", error)) return false;
  if (!cuda::ok(cudaMemcpy2D(out, stride * sizeof(float), dout.get(), n * sizeof(float), n * sizeof(float), count,
                             cudaMemcpyDeviceToHost),
                "scoring", error)) {
    return false;
  }
  timer.finish();
  return true;
}

}  // namespace taws::kernels
