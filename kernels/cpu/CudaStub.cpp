// The GPU entry points of a build without the CUDA back end: they exist so
// that callers link either way, and always fail with the same reason.
#include "taws/kernels/Device.h"

namespace taws::kernels {

namespace {

constexpr const char* kNoCuda = "built without CUDA (configure with nvcc on PATH or -DTAWS_CUDA=ON)";

bool no_cuda(std::string* error) {
  if (error) *error = kNoCuda;
  return false;
}

}  // namespace

struct CudaGrid::Impl {};

bool cuda_compiled() {
  return false;
}
int cuda_device_count() {
  return 0;
}
std::string cuda_device_description() {
  return kNoCuda;
}

CudaGrid::CudaGrid(const GridMask& mask, std::string* error) : width_(mask.width), height_(mask.height) {
  no_cuda(error);
}
CudaGrid::~CudaGrid() = default;

bool floyd_warshall_cuda(float*, std::size_t, std::size_t, std::string* error, CudaTiming*, StopCheck) {
  return no_cuda(error);
}
bool floyd_warshall_fixed_cuda(std::int32_t*, std::size_t, std::size_t, std::string* error, CudaTiming*, StopCheck) {
  return no_cuda(error);
}
bool multi_source_shortest_paths_cuda(const CsrView&, const std::uint32_t*, std::size_t, float*, std::size_t,
                                      std::string* error, CudaTiming*) {
  return no_cuda(error);
}
bool segments_clear_cuda(const CudaGrid&, const double*, std::size_t, std::uint8_t*, bool, std::string* error,
                         CudaTiming*) {
  return no_cuda(error);
}
bool score_primitives_cuda(const ScoreProgram&, const double*, const double*, std::size_t, float*, std::size_t,
                           const SightGrid*, std::string* error, CudaTiming*) {
  return no_cuda(error);
}
bool cuda_minplus_peak(double*, bool, std::string* error) {
  return no_cuda(error);
}

}  // namespace taws::kernels
