#include "core/LargeArray.h"

#include <sys/mman.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/Error.h"

namespace taws::detail {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
}

void* map_large(std::size_t bytes, std::size_t* mapped) {
  *mapped = 0;
  if (bytes == 0) return nullptr;
  // Room to align the start to a huge page; the slack on both sides is unmapped again.
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  const std::size_t request = bytes >= kHugePage ? rounded + kHugePage : bytes;
  void* raw = ::mmap(nullptr, request, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) {
    throw Error("memory: cannot map " + std::to_string(bytes) + " bytes (" + std::strerror(errno) + ")");
  }
  if (bytes < kHugePage) {
    *mapped = request;
    return raw;
  }
  const auto base = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (base + kHugePage - 1) / kHugePage * kHugePage;
  if (aligned > base) ::munmap(raw, aligned - base);
  const std::uintptr_t end = base + request, used_end = aligned + rounded;
  if (end > used_end) ::munmap(reinterpret_cast<void*>(used_end), end - used_end);
#ifdef MADV_HUGEPAGE
  // Advice only: where huge pages are off this stays an ordinary mapping.
  ::madvise(reinterpret_cast<void*>(aligned), rounded, MADV_HUGEPAGE);
#endif
  *mapped = rounded;
  return reinterpret_cast<void*>(aligned);
}

void populate_large(void* data, std::size_t mapped) {
  if (!data || mapped == 0) return;
  const std::size_t page = std::size_t(::sysconf(_SC_PAGESIZE) > 0 ? ::sysconf(_SC_PAGESIZE) : 4096);
  auto* bytes = static_cast<volatile unsigned char*>(data);
  const std::size_t chunks = (mapped + kHugePage - 1) / kHugePage;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, chunks, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t c = r.begin(); c < r.end(); ++c) {
          const std::size_t end = std::min(mapped, (c + 1) * kHugePage);
          for (std::size_t at = c * kHugePage; at < end; at += page) bytes[at] = 0;
        }
      },
      tbb::simple_partitioner());
}

void unmap_large(void* data, std::size_t mapped) noexcept {
  if (data) ::munmap(data, mapped);
}

}  // namespace taws::detail
