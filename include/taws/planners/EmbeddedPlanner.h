#pragma once
// The embedded default planner (SPEC §6): a generalised TSP with overlapping
// clusters, at-least-k goal groups, precedence and an optional preference
// penalty. Three stages:
//  1. reachability analysis — proves unsolvability in O(model) and names the group;
//  2. exact dynamic programming over subsets of the relevant activities x
//     waypoints (min-plus vector kernels for the travel step) when it fits the
//     state budget — the result is then proven optimal;
//  3. otherwise an anytime large-neighbourhood search over visit sequences
//     (cheapest insertion, destroy/repair, 2-opt, or-opt, visit relocation,
//     member swaps), deterministic for a seed.
#include <cstdint>
#include <string>

#include "taws/planners/Planner.h"

namespace taws {

struct EmbeddedPlannerOptions {
  // Largest exact search, in DP states (2^R subsets of the relevant activities
  // x candidate waypoints); ~13 bytes each. 0 disables the exact search.
  static constexpr std::uint64_t kDefaultExactStateBudget = std::uint64_t(1) << 23;
  std::uint64_t exact_state_budget = kDefaultExactStateBudget;
  // Seed of the local search's random choices; same seed, same model -> same plan
  // (when it stops by stagnation or iterations, not by the deadline).
  std::uint64_t seed = 1;
  // The local search stops after this many consecutive iterations without a
  // better plan; 0 = only the deadline (or max_iterations) stops it.
  std::uint64_t stagnation_iterations = 4000;
  // Hard cap on local-search iterations; 0 = unbounded.
  std::uint64_t max_iterations = 0;
};

class EmbeddedPlanner final : public Planner {
 public:
  explicit EmbeddedPlanner(EmbeddedPlannerOptions options = {}) : options_(options) {}

  std::string name() const override { return "embedded"; }
  // An inconsistent model is reported as status error (validate_model's message).
  PlannerResult solve(const TaskModel& model, const StopToken& stop) override;

  const EmbeddedPlannerOptions& options() const { return options_; }

 private:
  EmbeddedPlannerOptions options_;
};

}  // namespace taws
