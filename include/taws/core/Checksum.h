#pragma once
#include <cstddef>
#include <cstdint>

namespace taws {

// CRC-32 (zlib's polynomial); `seed` chains calls over several buffers.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t seed = 0);

}  // namespace taws
