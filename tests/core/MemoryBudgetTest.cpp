// Up-front size checks: work that cannot fit is refused with a message naming
// what and how much, before anything is allocated.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "taws/core/MemoryBudget.h"

namespace taws {
namespace {

TEST(MemoryBudget, TheMachineHasSomeMemory) {
  EXPECT_GT(machine_memory_bytes(), std::uint64_t(64) << 20);
}

TEST(MemoryBudget, WhatFitsPassesAndWhatDoesNotIsNamedWithBothSizes) {
  EXPECT_EQ(memory_shortfall(1024.0, "a kilobyte"), "");
  const double huge = double(machine_memory_bytes()) * 4.0;
  const std::string why = memory_shortfall(huge, "the 9-node all-pairs matrix");
  EXPECT_EQ(why.rfind("the 9-node all-pairs matrix needs about ", 0), 0u) << why;
  EXPECT_NE(why.find(" GiB, more than this machine's "), std::string::npos) << why;
}

TEST(MemoryBudget, RoadmapEstimatesGrowWithNodesDimensionAndDegree) {
  const double base = roadmap_build_bytes(10000, 2, 10);
  EXPECT_GT(base, 10000.0 * 2 * 8);  // at least the coordinates
  EXPECT_GT(roadmap_build_bytes(20000, 2, 10), base);
  EXPECT_GT(roadmap_build_bytes(10000, 6, 10), base);
  EXPECT_GT(roadmap_build_bytes(10000, 2, 20), base);
  // A node cannot have more neighbours than there are nodes.
  EXPECT_EQ(roadmap_build_bytes(5, 2, 1000), roadmap_build_bytes(5, 2, 5));
}

TEST(MemoryBudget, RoadmapsAreRefusedPastThe32BitIdsOrTheMachinesMemory) {
  EXPECT_EQ(roadmap_size_problem(100000, 2, 12), "");
  const std::string ids = roadmap_size_problem(std::uint64_t(1) << 33, 2, 12);
  EXPECT_EQ(ids.rfind("expected at most 4294967294 nodes, got 8589934592", 0), 0u) << ids;
  // Below the id limit but far beyond any memory.
  const std::string mem = roadmap_size_problem(std::uint64_t(3) << 30, 7, 32);
  EXPECT_EQ(mem.rfind("a roadmap of 3221225472 nodes needs about ", 0), 0u) << mem;
}

}  // namespace
}  // namespace taws
