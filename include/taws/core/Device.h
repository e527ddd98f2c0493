#pragma once
// The compute back end of a run (--device, the scenario's `device:`), chosen
// once when the engine is created: the CPU, or the CUDA kernels with the CPU
// as fallback when no GPU is present.
#include <string>

#include "taws/kernels/Device.h"

namespace taws {

using kernels::DeviceKind;

// Resolves "cpu", "cuda" or "auto". Throws Error naming `field` for an unknown
// value or for cuda without a usable GPU; auto without one logs a one-line
// note and gives the CPU.
DeviceKind resolve_device(const std::string& request, const std::string& field = "device");

}  // namespace taws
