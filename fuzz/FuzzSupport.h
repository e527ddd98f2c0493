#pragma once
// Shared by the fuzz targets. A reader refusing bad input with taws::Error is
// the expected outcome; any other exception (it escapes and aborts), a crash,
// a sanitizer report, a timeout or an allocation over libFuzzer's limit is a
// finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "taws/core/Error.h"

namespace taws::fuzz {

inline std::string bytes(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Splits the input at NUL bytes into at most `parts` pieces (the last one keeps
// any further NULs), so that one input can carry several files.
inline std::vector<std::string> split_parts(const std::uint8_t* data, std::size_t size, std::size_t parts) {
  std::vector<std::string> out;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  while (out.size() + 1 < parts) {
    const std::size_t nul = rest.find('\0');
    if (nul == std::string_view::npos) break;
    out.emplace_back(rest.substr(0, nul));
    rest.remove_prefix(nul + 1);
  }
  out.emplace_back(rest);
  out.resize(parts);
  return out;
}

// Runs `read`, treating taws::Error as the reader doing its job.
template <class Read>
void expect_clean(Read&& read) {
  try {
    read();
  } catch (const Error&) {
  }
}

}  // namespace taws::fuzz
