#pragma once
// The compute back end of a run (--device, the scenario's `device:`), chosen
// once when the engine is created: the CPU, or the CUDA kernels with the CPU
// as fallback when no GPU is present.
#include <optional>
#include <string>
#include <string_view>

#include "taws/kernels/Device.h"

namespace taws {

using kernels::DeviceKind;

// What a run asks for: the CPU, a GPU, or a GPU when one is there.
enum class DeviceRequest { cpu, cuda, automatic };
const char* to_string(DeviceRequest request);  // "cpu" | "cuda" | "auto"
std::optional<DeviceRequest> parse_device_request(std::string_view text);

// As below, for a typed request.
DeviceKind resolve_device(DeviceRequest request, const std::string& field = "device");

// Resolves "cpu", "cuda" or "auto". Throws Error naming `field` for an unknown
// value or for cuda without a usable GPU; auto without one logs a one-line
// note and gives the CPU.
DeviceKind resolve_device(const std::string& request, const std::string& field = "device");

}  // namespace taws
