#pragma once
// The TAWS anytime loop (SPEC §7): sample k waypoints by combined score, call
// the planner under a per-call limit, grow k after a plan or an "unsolvable",
// shrink it after a timeout, and keep the best plan. Every solution is time
// stamped from the task space's clock (so the roadmap build is included).
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "taws/anytime/TaskSpace.h"
#include "taws/core/StopToken.h"
#include "taws/planners/Planner.h"
#include "taws/sampling/WaypointSampler.h"

namespace taws {

// The loop's own options (scenario `anytime:`).
struct AnytimeOptions {
  std::size_t initial_size = 1;  // k0
  std::size_t step = 4;          // s
  double call_limit = 10.0;      // seconds per planner call
  double time_limit = 600.0;     // seconds in total, from the task space's clock (roadmap build included)
  bool stop_when_optimal = true;
  // Once draws cannot grow (every drawable node is drawn), stop after this many
  // planner calls without a better plan; 0 = run to the time limit.
  std::size_t stagnation_calls = 200;
  // Stop after this many planner calls (0 = no limit): a stop that does not
  // depend on the machine's speed, for reproducible runs.
  std::size_t max_calls = 0;
  // Refine the best plan off the roadmap at the end (anytime/Refinement.h):
  // when the loop stops early, in the time left; when it runs to the limit, in
  // the last refine_share of it.
  bool refine = true;
  double refine_share = 0.05;
};

// Why a run stopped. The text forms are what reports and results databases hold.
enum class StopReason {
  time_limit,             // "time limit": the total limit ran out
  optimal,                // "optimal": a plan proven optimal on a sample holding every candidate
  interrupted,            // "interrupted": the stop token was tripped from outside
  infeasible,             // "infeasible": the task cannot be done on this roadmap (checked up front)
  error,                  // "error": a planner error ended a baseline
  fixed_waypoints,        // "fixed waypoints": one call over the start and the fixed waypoints
  call_limit,             // "call limit": anytime.max_calls planner calls were made
  unsolvable_everywhere,  // "unsolvable on every candidate": the planner disagrees with the feasibility check
  planner_errors,         // "planner errors": several planner errors in a row
  stagnated,              // "stagnated": anytime.stagnation_calls calls without a better plan
  one_call,               // "one call": FWPG's single planner call
  unsolvable,             // "unsolvable": the reference call proved the task unsolvable
  timeout,                // "timeout": the reference call ran out of time
};
const char* to_string(StopReason reason);
std::optional<StopReason> parse_stop_reason(std::string_view text);

// Seconds a run spent in each phase. The workspace fills the build phases
// (roadmap, apsp, scoring); a run's result fills sampling and planning.
struct PhaseTimes {
  double roadmap = 0.0;
  double apsp = 0.0;
  double scoring = 0.0;
  double sampling = 0.0;
  double planning = 0.0;
};

struct Solution {
  double seconds = 0.0;  // since the task space's clock started
  Plan plan;
  std::vector<NodeId> nodes;  // the model's waypoints (index 0 = start)
  std::size_t call = 0;       // which planner call found it
  bool optimal = false;       // optimal for its sample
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
  std::ptrdiff_t best = -1;     // index into solutions
  bool proven_optimal = false;  // the loop's best was optimal for the whole roadmap
  bool refined = false;         // the best is that plan refined off the roadmap (Refinement.h)
  StopReason stop_reason = StopReason::time_limit;
  PhaseTimes phases;  // sampling and planning of this run
  const Solution* best_solution() const { return best >= 0 ? &solutions[std::size_t(best)] : nullptr; }
};

// The SPEC §7 order: with preferences lowest penalty first (ties by duration), else shortest.
bool better_solution(const Plan& a, const Plan& b, bool preferences);

// Callbacks of a run, on the calling thread.
struct AnytimeHooks {
  // After every improvement (e.g. to keep the best plan on disk).
  std::function<void(const AnytimeResult&)> on_improvement;
  // After every planner call (progress): the call just made, the result so far.
  std::function<void(const PlannerCall&, const AnytimeResult&)> on_call;
};

// The TAWS loop over `space`, sampling with `sampler` options. `stop` ends it
// early (an external request is reported as "interrupted", with the best plan
// so far); its deadline and call budget, when set, act like the time limit
// and max_calls.
AnytimeResult run_anytime(const TaskSpace& space, Planner& planner, const AnytimeOptions& options,
                          const SamplerOptions& sampler, const StopToken& stop = {}, const AnytimeHooks& hooks = {});

// The SPEC §7 size rule, shared by TAWS and PPRM: the sample size after a
// planner call that ended with `status` (grow after a plan or "unsolvable",
// shrink after a timeout, never below 1).
std::size_t next_sample_size(std::size_t k, PlanStatus status, const AnytimeOptions& options);

// Appends a solution, updates the best (better_solution) and calls
// hooks.on_improvement when it improved.
void record_solution(AnytimeResult& result, Solution solution, bool preferences, const AnytimeHooks& hooks);

// Solves the task over every candidate node of the roadmap at once (the
// optimality-gap yardstick, SPEC §8), within `time_limit` of the clock.
AnytimeResult run_reference(const TaskSpace& space, Planner& planner, double time_limit, const StopToken& stop = {});

}  // namespace taws
