// Batched multi-source shortest paths on the GPU: one thread block per
// source relaxes a frontier (Bellman–Ford restricted to the nodes lowered in
// the previous round) until no distance changes. The row and the two
// frontier flag arrays sit in shared memory when they fit, else in global
// memory. Distances are non-negative floats, whose bit patterns order like
// integers, so atomicMin on the bits is a float minimum.
//
// Exactness: rounding is monotone and adding a non-negative weight never
// lowers a sum, so the fixed point reached here and Dijkstra's result are
// both the least left-to-right float sum over all paths: the rows equal
// dijkstra() bit for bit, whatever the order of the relaxations.
#include <algorithm>

#include "cuda/CudaSupport.cuh"

namespace taws::kernels {

namespace {

constexpr unsigned kThreads = 512;
// Rows of one launch are bounded by this much device memory (all of them are written at once).
constexpr std::size_t kBatchBytes = std::size_t(1) << 30;

template <bool kShared>
__global__ void __launch_bounds__(kThreads)
    frontier_kernel(const std::uint64_t* __restrict__ offsets, const std::uint32_t* __restrict__ targets,
                    const float* __restrict__ weights, std::uint32_t n, const std::uint32_t* __restrict__ sources,
                    float* rows, std::uint8_t* global_flags) {
  extern __shared__ __align__(16) unsigned char shared[];
  const std::uint32_t source = sources[blockIdx.x];
  float* row = rows + std::size_t(blockIdx.x) * n;
  float* dist;
  std::uint8_t* current;
  std::uint8_t* next;
  if constexpr (kShared) {
    dist = reinterpret_cast<float*>(shared);
    current = shared + std::size_t(n) * sizeof(float);
  } else {
    dist = row;
    current = global_flags + std::size_t(blockIdx.x) * 2 * n;
  }
  next = current + n;
  for (std::uint32_t v = threadIdx.x; v < n; v += blockDim.x) {
    dist[v] = INFINITY;
    current[v] = 0;
    next[v] = 0;
  }
  __syncthreads();
  if (threadIdx.x == 0) {
    dist[source] = 0.0f;
    current[source] = 1;
  }
  __syncthreads();
  // Other threads lower entries while this one reads them: read through volatile.
  volatile float* seen = dist;
  volatile std::uint8_t* cur = current;
  volatile std::uint8_t* nxt = next;
  while (true) {
    int changed = 0;
    for (std::uint32_t u = threadIdx.x; u < n; u += blockDim.x) {
      if (!cur[u]) continue;
      cur[u] = 0;
      const float du = seen[u];
      const std::uint64_t end = offsets[u + 1];
      for (std::uint64_t k = offsets[u]; k < end; ++k) {
        const std::uint32_t v = targets[k];
        const float nd = du + weights[k];
        if (nd < seen[v]) {
          const int bits = __float_as_int(nd);
          if (bits < atomicMin(reinterpret_cast<int*>(dist) + v, bits)) {
            nxt[v] = 1;
            changed = 1;
          }
        }
      }
    }
    if (!__syncthreads_or(changed)) break;
    volatile std::uint8_t* t = cur;
    cur = nxt;
    nxt = t;
  }
  if constexpr (kShared) {
    for (std::uint32_t v = threadIdx.x; v < n; v += blockDim.x) row[v] = dist[v];
  }
}

}  // namespace

bool multi_source_shortest_paths_cuda(const CsrView& g, const std::uint32_t* sources, std::size_t count, float* rows,
                                      std::size_t ld, std::string* error, CudaTiming* timing) {
  if (count == 0 || g.nodes == 0) return true;
  if (!cuda::device_ready(error)) return false;
  if (g.nodes > std::size_t(UINT32_MAX)) {
    if (error) *error = "multi_source_shortest_paths_cuda: more than 2^32 nodes";
    return false;
  }
  cuda::CallTimer timer(timing);
  const std::size_t n = g.nodes;
  const std::size_t edges = g.offsets[n];
  cuda::DeviceArray<std::uint64_t> offsets;
  cuda::DeviceArray<std::uint32_t> targets;
  cuda::DeviceArray<float> weights;
  cuda::DeviceArray<std::uint32_t> batch_sources;
  cuda::DeviceArray<float> batch_rows;
  cuda::DeviceArray<std::uint8_t> flags;
  if (!offsets.upload(g.offsets, n + 1, error) || !targets.upload(g.targets, edges, error) ||
      !weights.upload(g.weights, edges, error)) {
    return false;
  }
  int optin = 0;
  if (!cuda::ok(cudaDeviceGetAttribute(&optin, cudaDevAttrMaxSharedMemoryPerBlockOptin, 0), "cudaDeviceGetAttribute",
                error)) {
    return false;
  }
  const std::size_t shared_bytes = n * (sizeof(float) + 2);
  const bool in_shared = shared_bytes <= std::size_t(optin);
  if (in_shared && !cuda::ok(cudaFuncSetAttribute(frontier_kernel<true>, cudaFuncAttributeMaxDynamicSharedMemorySize,
                                                  int(shared_bytes)),
                             "cudaFuncSetAttribute", error)) {
    return false;
  }
  const std::size_t batch = std::max<std::size_t>(1, std::min(count, kBatchBytes / (n * sizeof(float))));
  const std::size_t launch_limit = std::size_t(INT32_MAX);
  if (!batch_rows.reserve(batch * n, error) || !batch_sources.reserve(batch, error)) return false;
  if (!in_shared && !flags.reserve(batch * 2 * n, error)) return false;
  timer.kernels_begin();
  double kernel_ms = 0.0;
  for (std::size_t first = 0; first < count; first += batch) {
    const std::size_t m = std::min(std::min(batch, count - first), launch_limit);
    if (!cuda::ok(cudaMemcpy(batch_sources.get(), sources + first, m * sizeof(std::uint32_t), cudaMemcpyHostToDevice),
                  "cudaMemcpy to device", error)) {
      return false;
    }
    cudaEvent_t begin, end;
    cudaEventCreate(&begin);
    cudaEventCreate(&end);
    cudaEventRecord(begin);
    if (in_shared) {
      frontier_kernel<true><<<unsigned(m), kThreads, shared_bytes>>>(offsets.get(), targets.get(), weights.get(),
                                                                     std::uint32_t(n), batch_sources.get(),
                                                                     batch_rows.get(), nullptr);
    } else {
      frontier_kernel<false><<<unsigned(m), kThreads>>>(offsets.get(), targets.get(), weights.get(), std::uint32_t(n),
                                                        batch_sources.get(), batch_rows.get(), flags.get());
    }
    cudaEventRecord(end);
    const bool launched = cuda::launched("frontier_kernel", error);
    const bool copied =
        launched && cuda::ok(cudaMemcpy2D(rows + first * ld, ld * sizeof(float), batch_rows.get(), n * sizeof(float),
                                          n * sizeof(float), m, cudaMemcpyDeviceToHost),
                             "multi_source_shortest_paths", error);
    float ms = 0.0f;
    if (copied) cudaEventElapsedTime(&ms, begin, end);
    kernel_ms += ms;
    cudaEventDestroy(begin);
    cudaEventDestroy(end);
    if (!copied) return false;
  }
  timer.kernels_end();
  timer.finish();
  // Batches interleave kernels and copies: the kernel time is the sum of the launches.
  if (timing) timing->kernel_ms = kernel_ms;
  return true;
}

}  // namespace taws::kernels
