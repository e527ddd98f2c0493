#include "taws/core/MemoryBudget.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "taws/core/Format.h"

namespace taws {

namespace {
constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
// Ids are 32-bit and one value is kept free as "no node".
constexpr std::uint64_t kMaxRoadmapNodes = std::numeric_limits<std::uint32_t>::max() - 1;
// Nearest-neighbour index and per-node bookkeeping of the builders.
constexpr double kIndexBytesPerNode = 32.0;

std::string gib(double bytes) {
  return format_double(std::round(bytes / kGiB * 10.0) / 10.0) + " GiB";
}

std::uint64_t cgroup_limit() {
  // cgroup v2 first, then v1; "max" or a huge v1 value means none.
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(path);
    std::uint64_t v = 0;
    if (in >> v && v > 0) return v;
  }
  return std::numeric_limits<std::uint64_t>::max();
}
}  // namespace

std::uint64_t machine_memory_bytes() {
  static const std::uint64_t bytes = [] {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    const std::uint64_t phys =
        pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : std::numeric_limits<std::uint64_t>::max();
    return std::min(phys, cgroup_limit());
  }();
  return bytes;
}

std::string memory_shortfall(double bytes, const std::string& what) {
  const double have = double(machine_memory_bytes());
  if (bytes <= have) return "";
  return what + " needs about " + gib(bytes) + ", more than this machine's " + gib(have);
}

double roadmap_build_bytes(std::uint64_t nodes, std::size_t dimension, std::uint64_t neighbours) {
  const double n = double(nodes), dim = double(dimension), k = double(std::min<std::uint64_t>(neighbours, nodes));
  const double coords = n * dim * 8.0;
  const double adjacency = n * 8.0 + 2.0 * n * k * (4.0 + 4.0);     // offsets; targets and weights both ways
  const double candidates = n * k * (8.0 + 1.0 + 2.0 * dim * 8.0);  // pairs, answers, segment endpoints
  return coords + adjacency + candidates + n * kIndexBytesPerNode;
}

std::string roadmap_size_problem(std::uint64_t nodes, std::size_t dimension, std::uint64_t neighbours) {
  if (nodes > kMaxRoadmapNodes)
    return "expected at most " + std::to_string(kMaxRoadmapNodes) + " nodes, got " + std::to_string(nodes);
  return memory_shortfall(roadmap_build_bytes(nodes, dimension, neighbours),
                          "a roadmap of " + std::to_string(nodes) + " nodes");
}

}  // namespace taws
