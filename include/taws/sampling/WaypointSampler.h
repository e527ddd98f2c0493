#pragma once
// Draw-and-suppress sampling of waypoints by combined score (SPEC §5): the
// start is always included; nodes are drawn with probability proportional to
// their current score from a Fenwick tree (log-time draws and updates); the
// scores of nodes within the separation radius of a drawn node are multiplied
// by the suppression factor.
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "taws/core/Random.h"
#include "taws/roadmap/NearestNeighbors.h"
#include "taws/roadmap/Roadmap.h"

namespace taws {

// Prefix sums over non-negative weights with O(log n) update and draw.
class FenwickTree {
 public:
  FenwickTree() = default;
  explicit FenwickTree(const std::vector<double>& weights);
  std::size_t size() const { return weights_.size(); }
  double total() const;
  double weight(std::size_t i) const { return weights_[i]; }
  void set(std::size_t i, double w);
  // The index i whose cumulative interval [sum(< i), sum(<= i)) holds `u`,
  // 0 <= u < total(); only indices with positive weight are returned.
  std::size_t find(double u) const;

 private:
  std::vector<double> tree_;
  std::vector<double> weights_;
  std::size_t top_bit_ = 0;
};

// Which activities shape the combined score: the task's (and their
// predecessors'), or every activity the plugins provide (distractors too).
enum class ScoredActivities { task, all };
const char* to_string(ScoredActivities s);
std::optional<ScoredActivities> parse_scored_activities(std::string_view text);  // "task" | "all"

struct SamplerOptions {
  double separation_radius = 0.5;  // metres (configuration-space units)
  double suppression = 0.0;        // factor applied to neighbours of a drawn node, in [0, 1]
  bool uniform_fallback = false;   // with no positive score anywhere, draw uniformly instead of nothing
  ScoredActivities score_activities = ScoredActivities::task;
  double enable_threshold = 0.0;  // omega above this enables an activity at a waypoint, in [0, 1)
  std::uint64_t seed = 1;         // the draws' (and the refinement's) random stream
};

class WaypointSampler {
 public:
  // `scores` holds the combined score of every roadmap node (>= 0).
  WaypointSampler(const Roadmap& roadmap, std::vector<double> scores, SamplerOptions options);

  // The start node followed by up to k drawn nodes (fewer when the scores run out).
  std::vector<NodeId> draw(std::size_t k, Rng& rng) const;

  // Nodes other than the start with a positive score (what draws can reach).
  std::size_t positive_count() const { return positive_; }
  const std::vector<double>& scores() const { return scores_; }
  bool using_uniform_fallback() const { return uniform_; }

 private:
  const Roadmap& roadmap_;
  std::vector<double> scores_;
  SamplerOptions options_;
  FenwickTree pristine_;
  std::size_t positive_ = 0;
  bool uniform_ = false;
  std::unique_ptr<StaticNeighbors> neighbours_;
};

}  // namespace taws
