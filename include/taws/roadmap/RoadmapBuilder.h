#pragma once
// The two roadmap builders. Both take any CollisionChecker, any dimension, and
// give the same roadmap for the same seed whatever the thread count.
#include <cstdint>
#include <span>
#include <string>

#include "taws/collision/CollisionChecker.h"
#include "taws/roadmap/Roadmap.h"

namespace taws {

// The paper's expansion strategy (SPEC §3); defaults are the ROB-IS values.
struct ExpansionParams {
  std::size_t nodes = 1000;
  double casting_distance = 1.6;
  double min_separation = 0.8;
  double connect_radius = 2.0;
  std::uint64_t attempts = 200000;
  std::uint64_t seed = 1;
};

enum class SampleSequence { uniform, halton };
enum class ConnectRule { k_nearest, radius };

struct BatchParams {
  std::size_t nodes = 1000;  // including the start
  SampleSequence sampler = SampleSequence::uniform;
  ConnectRule connect = ConnectRule::k_nearest;
  std::size_t k = 10;
  double radius = 2.0;
  std::uint64_t seed = 1;
  // Candidates drawn per requested node before giving up on free space.
  std::uint64_t max_draws_per_node = 1000;
};

// Throws Error when a parameter is out of range or the start is invalid.
Roadmap build_expansion_roadmap(const CollisionChecker& checker, std::span<const double> start,
                                const ExpansionParams& params);
Roadmap build_batch_roadmap(const CollisionChecker& checker, std::span<const double> start, const BatchParams& params);

std::string describe(const ExpansionParams& params);
std::string describe(const BatchParams& params);
const char* to_string(SampleSequence s);
const char* to_string(ConnectRule c);

}  // namespace taws
