#pragma once
// The built-in ring and zone families scored by the batch kernels of
// kernels/Device.h (whole roadmap at once, on the GPU) instead of through the
// plugin boundary. Only instances the kernels reproduce exactly are taken:
// `ring` with the reference profile, `zone` with ROB-IS records only; every
// other plugin keeps its own evaluate.
#include <span>
#include <string>

#include "taws/kernels/Device.h"
#include "taws/plugins/PluginHost.h"

namespace taws {

class DeviceScoring {
 public:
  // `host` must outlive this object (its sight mask and map are read).
  DeviceScoring(kernels::DeviceKind device, const PluginHost& host) : device_(device), host_(host) {}

  kernels::DeviceKind device() const { return device_; }
  // True when `plugin` is a built-in instance the kernels evaluate.
  bool covers(const ScoringPlugin& plugin) const;
  // Every function of `plugin` at the n 2-D configurations `coords` (x, y per
  // configuration): out[j * n + i]. False, with *error, when the device fails.
  bool evaluate(const ScoringPlugin& plugin, std::span<const double> coords, float* out, std::string* error) const;

 private:
  kernels::DeviceKind device_;
  const PluginHost& host_;
};

}  // namespace taws
