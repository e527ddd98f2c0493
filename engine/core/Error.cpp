#include "taws/core/Error.h"

namespace taws {

std::string format_location(std::string_view file, std::string_view field, std::string_view message) {
  std::string out;
  if (!file.empty()) {
    out.append(file);
    out.append(": ");
  }
  if (!field.empty()) {
    out.append(field);
    out.append(": ");
  }
  out.append(message);
  // Keep messages on one line whatever the caller passed.
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

void fail(std::string_view file, std::string_view field, std::string_view message) {
  throw Error(format_location(file, field, message));
}

}  // namespace taws
