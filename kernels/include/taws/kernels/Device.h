#pragma once
// Where the batch kernels run: the CPU (always there) or a CUDA GPU (when the
// back end is compiled in and a device is present), chosen once when the
// engine is created. Every GPU entry point `*_cuda` has the shape of a CPU
// twin (declared here, or in MinPlus.h / ShortestPaths.h) that computes the
// same contract, so callers switch on DeviceKind and tests compare the two.
//
// GPU entry points take host memory, copy it in and the results out, and
// return false with a one-line reason in *error on any failure (no device,
// out of memory, a launch error); they never throw. Without the CUDA back end
// they exist too and always fail with "built without CUDA".
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "taws/kernels/GridWalk.h"
#include "taws/kernels/ScorePrimitives.h"
#include "taws/kernels/ShortestPaths.h"
#include "taws/kernels/StopCheck.h"

namespace taws::kernels {

enum class DeviceKind { cpu, cuda };
const char* to_string(DeviceKind kind);

// True when the CUDA back end was compiled in (TAWS_CUDA).
bool cuda_compiled();
// Usable CUDA devices: 0 without the back end, a driver or a GPU. Cached after the first call.
int cuda_device_count();
// "NVIDIA H100 80GB HBM3, sm_90, 132 SMs, 79.1 GiB" for device 0, or why there is none.
std::string cuda_device_description();

// Resolves a request "cpu", "cuda" or "auto". auto gives cuda when compiled in
// and a device is present, else cpu with a one-line *note saying why. An
// unknown request, or "cuda" without a usable device, returns cpu and sets
// *error (the engine turns it into taws::Error).
DeviceKind select_device(const std::string& request, std::string* note, std::string* error = nullptr);

// Optional timings of one GPU call: the kernels alone (device-resident data)
// and the whole call with transfers and allocation.
struct CudaTiming {
  double kernel_ms = 0.0;
  double total_ms = 0.0;
};

// ------------------------------------------------------ all-pairs costs -- //

// GPU twin of floyd_warshall(D, n, ld) (MinPlus.h): blocked min-plus
// Floyd–Warshall with shared-memory tiles and register blocking, exact float
// operations min(a + b, c). Sums may associate differently from the CPU's
// blocking, so entries agree to rounding (about 1e-6 relative), not bit for bit.
// Stops between rounds once `stop` says so, returning false with *error "stopped".
bool floyd_warshall_cuda(float* D, std::size_t n, std::size_t ld, std::string* error = nullptr,
                         CudaTiming* timing = nullptr, StopCheck stop = {});

// Integer (fixed-point) costs: the representation Hopper's DPX instructions
// (__viaddmin_s32: min(a + b, c) in one instruction) work on. Entries are
// costs scaled by the caller, kFixedInfinity for no edge; sums of two entries
// never overflow and results stay <= kFixedInfinity. Exact, so the CPU and GPU
// agree bit for bit. Earlier GPUs run the same code with DPX emulated.
inline constexpr std::int32_t kFixedInfinity = 0x3fffffff;
void floyd_warshall_fixed(std::int32_t* D, std::size_t n, std::size_t ld);
bool floyd_warshall_fixed_cuda(std::int32_t* D, std::size_t n, std::size_t ld, std::string* error = nullptr,
                               CudaTiming* timing = nullptr, StopCheck stop = {});

// rows[k * ld + v] = shortest-path cost from sources[k] to v (+inf when
// unreachable): the same values as dijkstra() from each source (both compute
// the least left-to-right float sum over all paths, so they agree bit for bit).
// CPU: one Dijkstra per source, in parallel. GPU: one thread block per source
// relaxing a frontier (Bellman–Ford) in shared memory when the row fits.
void multi_source_shortest_paths(const CsrView& graph, const std::uint32_t* sources, std::size_t count, float* rows,
                                 std::size_t ld);
bool multi_source_shortest_paths_cuda(const CsrView& graph, const std::uint32_t* sources, std::size_t count,
                                      float* rows, std::size_t ld, std::string* error = nullptr,
                                      CudaTiming* timing = nullptr);

// ------------------------------------------------------- segment checks -- //

// out[i] = 1 when segment i, (x0, y0, x1, y1) = segments[4i .. 4i+3] in
// continuous grid coordinates, crosses no blocked cell (segment_clear() in
// GridWalk.h; leaving the grid counts as blocked), else 0.
void segments_clear(const GridMask& grid, const double* segments, std::size_t count, std::uint8_t* out,
                    bool exempt_end_cell = false);

// A mask copied to the GPU once and kept there for many batches (the inflated
// grid of a collision scene). Thread-safe: concurrent batches take turns.
class CudaGrid {
 public:
  // valid() is false, and *error says why, when the upload fails.
  explicit CudaGrid(const GridMask& mask, std::string* error = nullptr);
  ~CudaGrid();
  CudaGrid(const CudaGrid&) = delete;
  CudaGrid& operator=(const CudaGrid&) = delete;
  bool valid() const { return impl_ != nullptr; }
  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }

  struct Impl;
  Impl* impl() const { return impl_.get(); }

 private:
  std::unique_ptr<Impl> impl_;
  std::uint32_t width_ = 0, height_ = 0;
};

// GPU twin of segments_clear: one thread per segment, the mask read through the read-only cache.
bool segments_clear_cuda(const CudaGrid& grid, const double* segments, std::size_t count, std::uint8_t* out,
                         bool exempt_end_cell = false, std::string* error = nullptr, CudaTiming* timing = nullptr);

// ------------------------------------------------------------- scoring -- //

// Host-evaluated score primitives (ScorePrimitives.h; what plugins declare
// through plugin.h's taws_score_primitives), for any plugin that declares them.

// The occupied cells (they block the sight) and the world-to-grid map.
struct SightGrid {
  GridMask occupied;
  GridFrame frame;
};

// Line of sight as the CPU evaluation asks for it, one segment at a time
// (world coordinates): true when nothing blocks it; with exempt_target_cell
// the cell holding (x1, y1) does not count.
class SightTest {
 public:
  virtual ~SightTest() = default;
  virtual bool clear(double x0, double y0, double x1, double y1, bool exempt_target_cell) const = 0;
};
// The exact traversal over a SightGrid: what the GPU kernel computes.
class GridSight final : public SightTest {
 public:
  explicit GridSight(const SightGrid& grid) : grid_(grid) {}
  bool clear(double x0, double y0, double x1, double y1, bool exempt_target_cell) const override;

 private:
  SightGrid grid_;
};

// out[j * stride + i] = function first + j of `program` at configuration
// (x[i], y[i]), i < n, j < count: the rules of ScorePrimitives.h in loops over
// blocks of configurations, on the calling thread. `sight` answers the
// line-of-sight gates (required when the program has any).
void score_primitives(const ScoreProgram& program, std::size_t first, std::size_t count, const double* x,
                      const double* y, std::size_t n, float* out, std::size_t stride, const SightTest* sight);
// GPU twin, every function: one thread per (configuration, function); the
// gates walk `sight` (required when the program has any). Equal to the CPU
// with a GridSight over the same grid, except that the profiles with exp may
// differ by one float ulp in rare cases (CUDA's exp is not glibc's).
bool score_primitives_cuda(const ScoreProgram& program, const double* x, const double* y, std::size_t n, float* out,
                           std::size_t stride, const SightGrid* sight, std::string* error = nullptr,
                           CudaTiming* timing = nullptr);

// Two fixed families as programs, for benchmarks and the kernels' tests:
// rings (the ROB-IS doughnut, reference profile): omega = 1 where
// radius - 2σ < d < radius + 2σ and, with line_of_sight, the segment from the
// configuration to the centre crosses no occupied cell other than the
// centre's own; else 0.
struct RingSet {
  const double* cx = nullptr;
  const double* cy = nullptr;
  const double* radius = nullptr;
  const double* std_dev = nullptr;
  std::size_t count = 0;
  bool line_of_sight = false;
};

// Zones (ROB-IS preference records): hard -> 0 where
// radius - 2σ < d < radius + 2σ, else 1; soft -> clip(1 - N(d; radius, σ), 0, 1)
// in that ring, else 1.
struct ZoneSet {
  const double* cx = nullptr;
  const double* cy = nullptr;
  const double* radius = nullptr;
  const double* std_dev = nullptr;
  const std::uint8_t* hard = nullptr;  // nonzero: hard
  std::size_t count = 0;
};

// out[j * stride + i] = value of function j at configuration (x[i], y[i]), i < n,
// in parallel blocks. `sight` is required when rings.line_of_sight is set.
void score_rings(const double* x, const double* y, std::size_t n, const RingSet& rings, const SightGrid* sight,
                 float* out, std::size_t stride);
void score_zones(const double* x, const double* y, std::size_t n, const ZoneSet& zones, float* out, std::size_t stride);
// GPU twins (score_primitives_cuda).
bool score_rings_cuda(const double* x, const double* y, std::size_t n, const RingSet& rings, const SightGrid* sight,
                      float* out, std::size_t stride, std::string* error = nullptr, CudaTiming* timing = nullptr);
bool score_zones_cuda(const double* x, const double* y, std::size_t n, const ZoneSet& zones, float* out,
                      std::size_t stride, std::string* error = nullptr, CudaTiming* timing = nullptr);

// ------------------------------------------------------ for benchmarks -- //

// The GPU's min-plus register peak, measured: a kernel of independent
// add + min chains on registers only, enough of them to fill every SM.
// `fixed` measures the int32 DPX form (__viaddmin_s32) instead of float.
bool cuda_minplus_peak(double* minplus_per_s, bool fixed, std::string* error = nullptr);

}  // namespace taws::kernels
