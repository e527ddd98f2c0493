#pragma once
// The TAWS anytime loop (SPEC §7): sample k waypoints by combined score, call
// the planner under a per-call limit, grow k after a plan or an "unsolvable",
// shrink it after a timeout, and keep the best plan. Every solution is time
// stamped from the workspace's start (so the roadmap build is included).
#include <atomic>
#include <functional>
#include <vector>

#include "taws/planners/Planner.h"
#include "taws/pipeline/Workspace.h"

namespace taws {

struct Solution {
  double seconds = 0.0;         // since the workspace started
  Plan plan;
  std::vector<NodeId> nodes;    // the model's waypoints (index 0 = start)
  std::size_t call = 0;         // which planner call found it
  bool optimal = false;         // optimal for its sample
  // Baselines (Baselines.h) plan over waypoints that are not DPRM nodes: their
  // `nodes` stay empty and this holds each waypoint's configuration
  // (configuration-major, index 0 = start). Empty for TAWS.
  std::vector<double> configs;
  // With `configs`: the configurations of each goto step's route (both ends
  // included, configuration-major), in step order; consecutive points are joined
  // by valid straight motions. Empty: the routes are roadmap shortest paths.
  std::vector<std::vector<double>> routes;
};

struct PlannerCall {
  double seconds = 0.0;  // when it ended
  std::size_t requested = 0;
  std::size_t waypoints = 0;  // drawn + start
  PlanStatus status = PlanStatus::error;
  double call_seconds = 0.0;
};

struct AnytimeResult {
  PlanStatus status = PlanStatus::error;
  std::string message;
  std::vector<Solution> solutions;  // in the order found
  std::vector<PlannerCall> calls;
  std::ptrdiff_t best = -1;         // index into solutions
  bool proven_optimal = false;      // the loop's best was optimal for the whole roadmap
  bool refined = false;             // the best is that plan refined off the roadmap (Refinement.h)
  std::string stop_reason;          // "time limit" | "optimal" | "interrupted" | "infeasible" | "error"
  const Solution* best_solution() const { return best >= 0 ? &solutions[std::size_t(best)] : nullptr; }
};

// The SPEC §7 order: with preferences lowest penalty first (ties by duration), else shortest.
bool better_solution(const Plan& a, const Plan& b, bool preferences);

struct AnytimeOptions {
  AnytimeSettings settings;
  SamplerSettings sampler;
  // Called after every improvement (e.g. to keep the best plan on disk).
  std::function<void(const AnytimeResult&)> on_improvement;
  // Set by a signal handler to stop early.
  const std::atomic<bool>* interrupt = nullptr;
};

AnytimeResult run_anytime(Workspace& workspace, Planner& planner, const AnytimeOptions& options);

// The SPEC §7 size rule, shared by TAWS and PPRM: the sample size after a
// planner call that ended with `status` (grow after a plan or "unsolvable",
// shrink after a timeout, never below 1).
std::size_t next_sample_size(std::size_t k, PlanStatus status, const AnytimeSettings& settings);

// Appends a solution, updates the best (better_solution) and calls
// options.on_improvement when it improved.
void record_solution(AnytimeResult& result, Solution solution, bool preferences, const AnytimeOptions& options);

// Solves the task over every candidate node of the roadmap at once (the
// optimality-gap yardstick, SPEC §8). `interrupt`, when set, stops the planner early.
AnytimeResult run_reference(Workspace& workspace, Planner& planner, double time_limit,
                            const std::atomic<bool>* interrupt = nullptr);

}  // namespace taws
