#pragma once
// Up-front size checks: work whose arrays cannot fit in this machine's memory
// is refused with a message naming the option, before anything is allocated,
// instead of dying of memory exhaustion half-way through a run.
#include <cstddef>
#include <cstdint>
#include <string>

namespace taws {

// Physical memory in bytes, or the cgroup (container) limit when lower.
std::uint64_t machine_memory_bytes();

// "" when `bytes` fit in the machine's memory, else "WHAT needs about X GiB,
// more than this machine's Y GiB".
std::string memory_shortfall(double bytes, const std::string& what);

// Edges per node assumed for radius connections and the expansion strategy,
// whose degree is not known in advance.
inline constexpr std::uint64_t kRadiusDegreeEstimate = 32;

// Peak bytes of building a roadmap: coordinates, adjacency both ways, the
// candidate edges and their batched motion checks.
double roadmap_build_bytes(std::uint64_t nodes, std::size_t dimension, std::uint64_t neighbours);

// "" when a roadmap of `nodes` nodes can be built, else why not (node ids
// are 32-bit; the estimate above against the machine's memory).
std::string roadmap_size_problem(std::uint64_t nodes, std::size_t dimension, std::uint64_t neighbours);

}  // namespace taws
