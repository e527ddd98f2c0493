// Device selection and the CPU twins of the GPU entry points (Device.h).
#include "taws/kernels/Device.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace taws::kernels {

namespace {

// Segments or configurations per task: enough to amortise scheduling.
constexpr std::size_t kItemGrain = 1024;

}  // namespace

const char* to_string(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::cpu:
      return "cpu";
    case DeviceKind::cuda:
      return "cuda";
  }
  return "?";
}

DeviceKind select_device(const std::string& request, std::string* note, std::string* error) {
  const auto say = [](std::string* out, std::string text) {
    if (out) *out = std::move(text);
  };
  if (request == "cpu") return DeviceKind::cpu;
  if (request != "cuda" && request != "auto") {
    say(error, "device: expected cpu, cuda or auto, got '" + request + "'");
    return DeviceKind::cpu;
  }
  if (cuda_compiled() && cuda_device_count() > 0) return DeviceKind::cuda;
  const std::string why = cuda_compiled() ? "no usable CUDA device (" + cuda_device_description() + ")"
                                          : std::string("this build has no CUDA back end");
  if (request == "cuda") {
    say(error, "device: cuda requested but " + why);
  } else {
    say(note, "device auto: " + why + "; running on the CPU");
  }
  return DeviceKind::cpu;
}

void floyd_warshall_fixed(std::int32_t* D, std::size_t n, std::size_t ld) {
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t* dk = D + k * ld;
    // Row k cannot improve through k itself (D[k][k] >= 0), so it is read-only in this step.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        if (i == k) continue;
        std::int32_t* di = D + i * ld;
        const std::int32_t a = di[k];
        if (a >= kFixedInfinity) continue;
        for (std::size_t j = 0; j < n; ++j) di[j] = std::min(di[j], a + dk[j]);
      }
    });
  }
}

void multi_source_shortest_paths(const CsrView& graph, const std::uint32_t* sources, std::size_t count, float* rows,
                                 std::size_t ld) {
  tbb::enumerable_thread_specific<DijkstraWorkspace> workspaces;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    auto& ws = workspaces.local();
    for (std::size_t k = r.begin(); k < r.end(); ++k) dijkstra(graph, sources[k], rows + k * ld, ws);
  });
}

void segments_clear(const GridMask& grid, const double* segments, std::size_t count, std::uint8_t* out,
                    bool exempt_end_cell) {
  const auto blocked = [&](std::uint64_t i) { return grid.blocked[i] != 0; };
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, count, kItemGrain), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          const double* s = segments + 4 * i;
          out[i] = walk::segment_clear(grid.width, grid.height, s[0], s[1], s[2], s[3], exempt_end_cell, blocked);
        }
      });
}

}  // namespace taws::kernels
