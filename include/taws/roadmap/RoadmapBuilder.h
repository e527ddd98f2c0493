#pragma once
// The two roadmap builders. Both take any CollisionChecker, any dimension, and
// give the same roadmap for the same seed whatever the thread count.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "taws/collision/CollisionChecker.h"
#include "taws/core/StopToken.h"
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

enum class RoadmapStrategy { expansion, batch };

// Which builder, and its parameters (the other builder's are kept, unused).
struct RoadmapOptions {
  RoadmapStrategy strategy = RoadmapStrategy::expansion;
  ExpansionParams expansion;
  BatchParams batch;
  // The node target of the chosen strategy.
  std::size_t nodes() const { return strategy == RoadmapStrategy::expansion ? expansion.nodes : batch.nodes; }
};

// Throws Error when a parameter is out of range or the start is invalid, and
// Interrupted (the roadmap then discarded) once `stop` says so: the builders
// check it between blocks of work.
Roadmap build_expansion_roadmap(const CollisionChecker& checker, std::span<const double> start,
                                const ExpansionParams& params, const StopToken& stop = {});
Roadmap build_batch_roadmap(const CollisionChecker& checker, std::span<const double> start, const BatchParams& params,
                            const StopToken& stop = {});
// The chosen strategy's builder.
Roadmap build_roadmap(const CollisionChecker& checker, std::span<const double> start, const RoadmapOptions& options,
                      const StopToken& stop = {});

std::string describe(const ExpansionParams& params);
std::string describe(const BatchParams& params);
// The chosen strategy's parameters (what a roadmap file records as its provenance).
std::string describe(const RoadmapOptions& options);

const char* to_string(SampleSequence s);
const char* to_string(ConnectRule c);
const char* to_string(RoadmapStrategy s);
// "uniform" | "halton"; "knn" | "radius"; "expansion" | "batch".
std::optional<SampleSequence> parse_sample_sequence(std::string_view text);
std::optional<ConnectRule> parse_connect_rule(std::string_view text);
std::optional<RoadmapStrategy> parse_roadmap_strategy(std::string_view text);

}  // namespace taws
