#include "taws/core/LargeArray.h"

#include <sys/mman.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

#include "taws/core/Error.h"

namespace taws::detail {

namespace {
constexpr std::size_t kHugePage = std::size_t(2) << 20;
// Faulting pages in is bound by the memory system, not the core: threads
// gain on big mappings but only get in each other's way over a few huge
// pages, so a mapping up to this size is faulted in by one call.
constexpr std::size_t kPopulateChunk = std::size_t(16) << 20;
}  // namespace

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

bool populate_large(void* data, std::size_t mapped, bool parallel) {
  if (!data || mapped == 0) return true;
#ifdef MADV_POPULATE_WRITE
  auto* bytes = static_cast<unsigned char*>(data);
  const std::size_t chunks = (mapped + kPopulateChunk - 1) / kPopulateChunk;
  std::atomic<bool> ok{true};
  const auto fault_in = [&](std::size_t c) {
    const std::size_t begin = c * kPopulateChunk, end = std::min(mapped, begin + kPopulateChunk);
    if (::madvise(bytes + begin, end - begin, MADV_POPULATE_WRITE) != 0) ok.store(false, std::memory_order_relaxed);
  };
  if (!parallel || chunks == 1) {
    for (std::size_t c = 0; c < chunks; ++c) fault_in(c);
  } else {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t c = r.begin(); c < r.end(); ++c) fault_in(c);
        },
        tbb::simple_partitioner());
  }
  return ok.load();
#else
  return false;
#endif
}

void unmap_large(void* data, std::size_t mapped) noexcept {
  if (data) ::munmap(data, mapped);
}

}  // namespace taws::detail
