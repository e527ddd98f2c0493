#include "taws/core/Checksum.h"

#include <zlib.h>

#include <algorithm>
#include <limits>

namespace taws {

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t seed) {
  auto crc = static_cast<uLong>(seed);
  const auto* bytes = static_cast<const Bytef*>(data);
  while (size > 0) {
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(size, std::numeric_limits<uInt>::max()));
    crc = ::crc32(crc, bytes, chunk);
    bytes += chunk;
    size -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace taws
