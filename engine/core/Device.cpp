#include "taws/core/Device.h"

#include "taws/core/EnumNames.h"
#include "taws/core/Error.h"
#include "taws/core/Log.h"

namespace taws {

namespace {
constexpr EnumName<DeviceRequest> kRequests[] = {
    {DeviceRequest::cpu, "cpu"}, {DeviceRequest::cuda, "cuda"}, {DeviceRequest::automatic, "auto"}};
}  // namespace

const char* to_string(DeviceRequest r) {
  return enum_text<DeviceRequest>(kRequests, r);
}
std::optional<DeviceRequest> parse_device_request(std::string_view t) {
  return enum_parse<DeviceRequest>(kRequests, t);
}

DeviceKind resolve_device(DeviceRequest request, const std::string& field) {
  return resolve_device(to_string(request), field);
}

DeviceKind resolve_device(const std::string& request, const std::string& field) {
  std::string note, error;
  const DeviceKind kind = kernels::select_device(request, &note, &error);
  // The kernels name the field "device"; callers name theirs (--device, FILE: device).
  constexpr std::string_view kPrefix = "device: ";
  if (!error.empty()) {
    throw Error(field + ": " + (error.rfind(kPrefix, 0) == 0 ? error.substr(kPrefix.size()) : error));
  }
  if (!note.empty()) log_info(note);
  if (kind == DeviceKind::cuda) log_info("device: cuda (" + kernels::cuda_device_description() + ")");
  return kind;
}

}  // namespace taws
