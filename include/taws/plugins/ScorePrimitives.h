#pragma once
// The host side of the optional score-primitive capability of the plugin SDK
// (plugin.h, taws_score_primitives): an instance's declaration read and checked
// once, kept as a program of the batch kernels (taws/kernels/ScorePrimitives.h),
// and evaluated by the host on the CPU or the GPU. Any plugin may declare it;
// the host knows no plugin by name.
#include <span>
#include <string>
#include <vector>

#include "taws/kernels/Device.h"
#include "taws/kernels/ScorePrimitives.h"
#include "taws/plugin.h"

namespace taws {

class PluginHost;

class ScorePrimitives {
 public:
  // Reads `table` for an instance whose functions have the ids `ids`
  // (activities when `activity`, else preferences; `hard[j]` for a hard
  // preference, whose values must be 0 or 1) in the scene of `host`, which
  // must outlive this object. A malformed table throws Error
  // "<context>: score_primitives: ..." naming the function and the primitive.
  ScorePrimitives(const taws_score_primitives& table, std::span<const std::string> ids, bool activity,
                  const PluginHost& host, const std::string& context, std::vector<bool> hard = {});

  std::size_t function_count() const { return data_.functions.size(); }
  kernels::ScoreProgram program() const { return data_.view(); }

  // out[j * stride + i] = function first + j at configuration (x[i], y[i]),
  // i < n, on the CPU (line of sight through the host's own test).
  void evaluate(const double* x, const double* y, std::size_t n, std::size_t first, std::size_t count, float* out,
                std::size_t stride) const;
  // Every function at once on the GPU; false with *error when it fails
  // (the caller falls back to evaluate()).
  bool evaluate_cuda(const double* x, const double* y, std::size_t n, float* out, std::size_t stride,
                     std::string* error, kernels::CudaTiming* timing = nullptr) const;

 private:
  kernels::ScoreProgramData data_;
  const PluginHost* host_;
};

}  // namespace taws
