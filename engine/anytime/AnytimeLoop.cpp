#include "taws/anytime/AnytimeLoop.h"

#include <algorithm>
#include <cmath>

#include "taws/anytime/Refinement.h"
#include "taws/core/EnumNames.h"
#include "taws/core/Log.h"

namespace taws {

namespace {
// Penalties closer than this count as equal when ordering solutions.
constexpr double kPenaltyTie = 1e-9;
// Planner errors in a row (crash, rejected plan) that end the loop.
constexpr std::size_t kMaxErrorsInARow = 3;
// Distinct plans refined off the roadmap at the end of the loop.
constexpr std::size_t kRefinedPlans = 4;

constexpr EnumName<StopReason> kStopReasons[] = {
    {StopReason::time_limit, "time limit"},
    {StopReason::optimal, "optimal"},
    {StopReason::interrupted, "interrupted"},
    {StopReason::infeasible, "infeasible"},
    {StopReason::error, "error"},
    {StopReason::fixed_waypoints, "fixed waypoints"},
    {StopReason::call_limit, "call limit"},
    {StopReason::unsolvable_everywhere, "unsolvable on every candidate"},
    {StopReason::planner_errors, "planner errors"},
    {StopReason::stagnated, "stagnated"},
    {StopReason::one_call, "one call"},
    {StopReason::unsolvable, "unsolvable"},
    {StopReason::timeout, "timeout"},
};

// The infeasible result: nothing to sample or plan.
AnytimeResult infeasible(std::string why) {
  AnytimeResult result;
  result.status = PlanStatus::unsolvable;
  result.message = std::move(why);
  result.stop_reason = StopReason::infeasible;
  return result;
}

// Fixed waypoints only (scenario waypoints.mode: only): nothing to sample, so
// one planner call over the start and the fixed waypoints with all the time left.
AnytimeResult run_fixed_only(const TaskSpace& space, Planner& planner, const AnytimeOptions& set, const StopToken& stop,
                             const AnytimeHooks& hooks) {
  AnytimeResult result;
  const Stopwatch& clock = space.clock();
  Stopwatch phase;
  const std::vector<NodeId> nodes = space.with_fixed_nodes({});
  const TaskModel model = space.build_model(nodes);
  result.phases.sampling += phase.seconds();
  phase.restart();
  PlannerResult r = planner.solve(model, stop.with_timeout(std::max(0.0, set.time_limit - clock.seconds())));
  result.phases.planning += phase.seconds();
  stop.count_call();
  result.calls.push_back({clock.seconds(), nodes.size() - 1, nodes.size(), r.status, r.seconds});
  if (hooks.on_call) hooks.on_call(result.calls.back(), result);
  result.status = r.status;
  result.message = r.message;
  result.stop_reason = StopReason::fixed_waypoints;
  if (r.status == PlanStatus::solved) {
    Solution s;
    s.seconds = clock.seconds();
    s.plan = std::move(r.plan);
    s.nodes = nodes;
    s.optimal = r.optimal;
    record_solution(result, std::move(s), space.has_preferences(), hooks);
  }
  return result;
}

// The best few distinct plans found, refined in turn (a plan with another
// order or other stops can come out shorter once off the roadmap), best first,
// while time is left.
void refine_best(const TaskSpace& space, const AnytimeOptions& set, std::uint64_t seed, const StopToken& stop,
                 const AnytimeHooks& hooks, AnytimeResult& result) {
  const bool preferences = space.has_preferences();
  const Stopwatch& clock = space.clock();
  std::vector<std::size_t> order(result.solutions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return better_solution(result.solutions[a].plan, result.solutions[b].plan, preferences);
  });
  std::vector<const Solution*> starts;
  for (std::size_t i : order) {
    if (starts.size() >= kRefinedPlans) break;
    const Solution& s = result.solutions[i];
    const bool seen = std::any_of(starts.begin(), starts.end(), [&](const Solution* t) {
      return std::abs(t->plan.duration - s.plan.duration) <= 1e-9 * std::max(1.0, s.plan.duration) &&
             std::abs(t->plan.penalty - s.plan.penalty) <= 1e-9 * std::max(1.0, s.plan.penalty);
    });
    if (!seen) starts.push_back(&s);
  }
  std::vector<Solution> refined;
  Stopwatch phase;
  // Refining is not a planner call: the call budget does not stop it.
  const StopToken refine_stop = stop.without_call_limit();
  for (const Solution* s : starts) {
    const double left = set.time_limit - clock.seconds();
    if (left <= 0.0 || stop.interrupted()) break;
    RefineOptions ro;
    ro.seed = seed;
    if (std::optional<Solution> r = refine_solution(space, *s, ro, refine_stop.with_timeout(left))) {
      r->seconds = clock.seconds();
      refined.push_back(std::move(*r));
    }
  }
  result.phases.planning += phase.seconds();
  for (Solution& r : refined) {
    record_solution(result, std::move(r), preferences, hooks);
    if (result.best == std::ptrdiff_t(result.solutions.size() - 1)) result.refined = true;
  }
}

}  // namespace

const char* to_string(StopReason reason) {
  return enum_text<StopReason>(kStopReasons, reason);
}
std::optional<StopReason> parse_stop_reason(std::string_view text) {
  return enum_parse<StopReason>(kStopReasons, text);
}

bool better_solution(const Plan& a, const Plan& b, bool preferences) {
  if (preferences) {
    const double scale = std::max({1.0, std::abs(a.penalty), std::abs(b.penalty)});
    if (a.penalty < b.penalty - kPenaltyTie * scale) return true;
    if (b.penalty < a.penalty - kPenaltyTie * scale) return false;
  }
  return a.duration < b.duration;
}

void record_solution(AnytimeResult& result, Solution s, bool preferences, const AnytimeHooks& hooks) {
  result.solutions.push_back(std::move(s));
  const auto idx = static_cast<std::ptrdiff_t>(result.solutions.size() - 1);
  if (result.best < 0 || better_solution(result.solutions.back().plan, result.best_solution()->plan, preferences)) {
    result.best = idx;
    if (hooks.on_improvement) hooks.on_improvement(result);
  }
}

std::size_t next_sample_size(std::size_t k, PlanStatus status, const AnytimeOptions& set) {
  switch (status) {
    case PlanStatus::solved:
    case PlanStatus::unsolvable:
      return k + set.step;
    case PlanStatus::timeout:
      return k > set.step ? k - set.step : 1;
    case PlanStatus::error:
      return k;
  }
  return k;
}

namespace {

// The loop's stopping rules keep count across calls.
struct LoopCounters {
  std::size_t unsolvable_at_full = 0;
  std::size_t since_improvement = 0;
  std::size_t errors_in_a_row = 0;
};

// Why the loop stops before its next call, if it does: a stop cause or the call count.
std::optional<StopReason> stop_before_call(const StopToken& stop, const AnytimeOptions& set,
                                           const AnytimeResult& result) {
  if (const StopCause cause = stop.cause(); cause != StopCause::none) {
    return cause == StopCause::requested    ? StopReason::interrupted
           : cause == StopCause::call_limit ? StopReason::call_limit
                                            : StopReason::time_limit;
  }
  if (set.max_calls > 0 && result.calls.size() >= set.max_calls) return StopReason::call_limit;
  return std::nullopt;
}

enum class CallVerdict {
  next,  // go on sampling
  stop,  // end the loop (result.stop_reason says why)
  fail,  // return at once: planner errors in a row and no plan
};

// One planner call's outcome: a solution recorded, the counters of the stopping rules advanced.
CallVerdict take_outcome(const TaskSpace& space, PlannerResult& r, const std::vector<NodeId>& nodes, bool covers_all,
                         const AnytimeOptions& set, const StopToken& stop, const AnytimeHooks& hooks,
                         LoopCounters& counters, AnytimeResult& result) {
  const Stopwatch& clock = space.clock();
  if (r.status == PlanStatus::solved) {
    record_solution(result,
                    Solution{clock.seconds(), std::move(r.plan), nodes, result.calls.size() - 1, r.optimal, {}, {}},
                    space.has_preferences(), hooks);
    if (set.stop_when_optimal && covers_all && r.optimal) {
      result.proven_optimal = true;
      result.stop_reason = StopReason::optimal;
      return CallVerdict::stop;
    }
  } else if (r.status == PlanStatus::timeout) {
    if (stop.interrupted()) {
      result.stop_reason = StopReason::interrupted;
      return CallVerdict::stop;
    }
  } else if (r.status == PlanStatus::unsolvable) {
    // Unsolvable on every candidate at once cannot happen after the
    // feasibility check unless the planner disagrees; stop rather than spin.
    if (covers_all && ++counters.unsolvable_at_full >= 2) {
      result.stop_reason = StopReason::unsolvable_everywhere;
      return CallVerdict::stop;
    }
  } else {
    // A planner that crashed or printed a plan the validator rejected: one
    // bad call does not end the run; several in a row do, keeping the best plan.
    log_warning("planner call " + std::to_string(result.calls.size()) + ": " + r.message);
    if (++counters.errors_in_a_row >= kMaxErrorsInARow) {
      result.message = r.message;
      result.stop_reason = StopReason::planner_errors;
      if (result.best < 0) {
        result.status = PlanStatus::error;
        return CallVerdict::fail;
      }
      return CallVerdict::stop;
    }
  }
  if (r.status != PlanStatus::error) counters.errors_in_a_row = 0;
  return CallVerdict::next;
}

// The next draw's size after an outcome, within the positive nodes and the memory budget.
std::size_t bounded_sample_size(std::size_t k, PlanStatus status, const AnytimeOptions& set, const TaskSpace& space,
                                std::size_t positive) {
  // k beyond the roadmap: every draw is already the whole candidate set.
  k = std::min(next_sample_size(k, status, set), std::max<std::size_t>(1, positive));
  // The start and the fixed waypoints join every draw; the model must fit the memory budget.
  const std::size_t others = 1 + space.fixed_nodes().size();
  return std::min(k, space.max_model_waypoints() > others + 1 ? space.max_model_waypoints() - others : std::size_t(1));
}

}  // namespace

AnytimeResult run_anytime(const TaskSpace& space, Planner& planner, const AnytimeOptions& set,
                          const SamplerOptions& sampler_options, const StopToken& stop, const AnytimeHooks& hooks) {
  const Stopwatch& clock = space.clock();
  if (const std::string why = space.infeasibility(); !why.empty()) return infeasible(why);
  if (space.fixed_only()) return run_fixed_only(space, planner, set, stop, hooks);
  AnytimeResult result;
  Stopwatch phase;
  WaypointSampler sampler(space.roadmap(), space.combined_score(), sampler_options);
  result.phases.sampling += phase.seconds();
  if (sampler.positive_count() == 0) {
    return infeasible(
        "no roadmap node has a positive combined score (every node is forbidden or enables no task "
        "activity); set sampler.uniform_fallback to sample uniformly anyway");
  }
  // With no suppression radius, a draw of every positive node is the whole candidate set.
  const bool full_draw_possible = sampler_options.separation_radius == 0.0 || sampler_options.suppression > 0.0;
  Rng rng(sampler_options.seed);
  // The last refine_share of the time is kept for the refinement when the loop runs to the limit.
  const double loop_limit = set.refine ? set.time_limit * (1.0 - set.refine_share) : set.time_limit;
  std::size_t k = set.initial_size;
  LoopCounters counters;
  result.stop_reason = StopReason::time_limit;
  while (true) {
    const double now = clock.seconds();
    const double left = loop_limit - now;
    if (left <= 0.0) break;
    if (const std::optional<StopReason> reason = stop_before_call(stop, set, result)) {
      result.stop_reason = *reason;
      break;
    }
    phase.restart();
    const std::vector<NodeId> drawn = sampler.draw(k, rng);
    // Fixed waypoints (scenario `waypoints:`) join every sample; the size rules
    // below look at the draw.
    const std::vector<NodeId> nodes = space.with_fixed_nodes(drawn);
    const TaskModel model = space.build_model(nodes);
    result.phases.sampling += phase.seconds();
    phase.restart();
    const double limit = std::min(set.call_limit, left);
    PlannerResult r = planner.solve(model, stop.with_timeout(limit));
    result.phases.planning += phase.seconds();
    stop.count_call();
    const bool covers_all = full_draw_possible && drawn.size() == sampler.positive_count() + 1;
    const bool exhausted = drawn.size() < k + 1;  // the draw ran out of drawable nodes
    const std::ptrdiff_t best_before = result.best;
    result.calls.push_back({clock.seconds(), k, nodes.size(), r.status, r.seconds});
    if (hooks.on_call) hooks.on_call(result.calls.back(), result);
    const CallVerdict verdict = take_outcome(space, r, nodes, covers_all, set, stop, hooks, counters, result);
    if (verdict == CallVerdict::fail) return result;
    if (verdict == CallVerdict::stop) break;
    k = bounded_sample_size(k, r.status, set, space, sampler.positive_count());
    counters.since_improvement = result.best != best_before ? 0 : counters.since_improvement + 1;
    if (set.stagnation_calls > 0 && exhausted && result.best >= 0 &&
        counters.since_improvement >= set.stagnation_calls) {
      result.stop_reason = StopReason::stagnated;
      break;
    }
  }
  if (set.refine && result.best >= 0 && !stop.interrupted())
    refine_best(space, set, sampler_options.seed, stop, hooks, result);
  if (result.best >= 0) {
    result.status = PlanStatus::solved;
  } else {
    result.status = PlanStatus::timeout;
    result.message = "no plan found within " + std::to_string(set.time_limit) + " s (" +
                     std::to_string(result.calls.size()) + " planner calls)";
  }
  return result;
}

AnytimeResult run_reference(const TaskSpace& space, Planner& planner, double time_limit, const StopToken& stop) {
  if (const std::string why = space.infeasibility(); !why.empty()) return infeasible(why);
  AnytimeResult result;
  const Stopwatch& clock = space.clock();
  Stopwatch phase;
  const std::vector<NodeId> nodes = space.candidate_nodes();
  const TaskModel model = space.build_model(nodes);
  result.phases.sampling += phase.seconds();
  phase.restart();
  const double left = std::max(0.0, time_limit - clock.seconds());
  PlannerResult r = planner.solve(model, stop.with_timeout(left));
  result.phases.planning += phase.seconds();
  stop.count_call();
  result.calls.push_back({clock.seconds(), nodes.size() - 1, nodes.size(), r.status, r.seconds});
  result.status = r.status;
  result.message = r.message;
  if (r.status == PlanStatus::solved) {
    result.solutions.push_back({clock.seconds(), std::move(r.plan), nodes, 0, r.optimal, {}, {}});
    result.best = 0;
    result.proven_optimal = r.optimal;
    result.stop_reason = r.optimal ? StopReason::optimal : StopReason::time_limit;
  } else {
    result.stop_reason = r.status == PlanStatus::unsolvable ? StopReason::unsolvable
                         : r.status == PlanStatus::timeout  ? StopReason::timeout
                                                            : StopReason::error;
  }
  if (stop.interrupted() && !result.proven_optimal) result.stop_reason = StopReason::interrupted;
  return result;
}

}  // namespace taws
