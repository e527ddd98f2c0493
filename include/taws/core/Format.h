#pragma once
#include <charconv>
#include <string>

namespace taws {

// Shortest text that reads back as the same double.
inline std::string format_double(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace taws
