#include "taws/anytime/AnytimeLoop.h"

#include <algorithm>
#include <cmath>

#include "taws/anytime/Refinement.h"
#include "taws/core/Log.h"
#include "taws/sampling/WaypointSampler.h"

namespace taws {

namespace {
// Penalties closer than this count as equal when ordering solutions.
constexpr double kPenaltyTie = 1e-9;
// Planner errors in a row (crash, rejected plan) that end the loop.
constexpr std::size_t kMaxErrorsInARow = 3;
// Distinct plans refined off the roadmap at the end of the loop.
constexpr std::size_t kRefinedPlans = 4;
}  // namespace

bool better_solution(const Plan& a, const Plan& b, bool preferences) {
  if (preferences) {
    const double scale = std::max({1.0, std::abs(a.penalty), std::abs(b.penalty)});
    if (a.penalty < b.penalty - kPenaltyTie * scale) return true;
    if (b.penalty < a.penalty - kPenaltyTie * scale) return false;
  }
  return a.duration < b.duration;
}

void record_solution(AnytimeResult& result, Solution s, bool preferences, const AnytimeOptions& options) {
  result.solutions.push_back(std::move(s));
  const auto idx = static_cast<std::ptrdiff_t>(result.solutions.size() - 1);
  if (result.best < 0 || better_solution(result.solutions.back().plan, result.best_solution()->plan, preferences)) {
    result.best = idx;
    if (options.on_improvement) options.on_improvement(result);
  }
}

std::size_t next_sample_size(std::size_t k, PlanStatus status, const AnytimeSettings& set) {
  switch (status) {
    case PlanStatus::solved:
    case PlanStatus::unsolvable: return k + set.step;
    case PlanStatus::timeout: return k > set.step ? k - set.step : 1;
    case PlanStatus::error: return k;
  }
  return k;
}

AnytimeResult run_anytime(Workspace& ws, Planner& planner, const AnytimeOptions& options) {
  AnytimeResult result;
  const AnytimeSettings& set = options.settings;
  const Stopwatch& clock = ws.clock();
  if (const std::string why = ws.infeasibility(); !why.empty()) {
    result.status = PlanStatus::unsolvable;
    result.message = why;
    result.stop_reason = "infeasible";
    return result;
  }
  if (ws.fixed_only()) {
    // Fixed waypoints only (scenario waypoints.mode: only): nothing to sample, so one
    // planner call over the start and the fixed waypoints with all the time left.
    const std::vector<NodeId> nodes = ws.with_fixed_nodes({});
    const TaskModel model = ws.build_model(nodes);
    PlannerResult r =
        planner.solve(model, Deadline::after(std::max(0.0, set.time_limit - clock.seconds()))
                                 .with_interrupt(options.interrupt));
    result.calls.push_back({clock.seconds(), nodes.size() - 1, nodes.size(), r.status, r.seconds});
    result.status = r.status;
    result.message = r.message;
    result.stop_reason = "fixed waypoints";
    if (r.status == PlanStatus::solved) {
      Solution s;
      s.seconds = clock.seconds();
      s.plan = std::move(r.plan);
      s.nodes = nodes;
      s.optimal = r.optimal;
      record_solution(result, std::move(s), ws.has_preferences(), options);
    }
    return result;
  }
  Stopwatch phase;
  SamplerOptions so;
  so.separation_radius = options.sampler.separation_radius;
  so.suppression = options.sampler.suppression;
  so.uniform_fallback = options.sampler.uniform_fallback;
  WaypointSampler sampler(ws.roadmap(), ws.combined_score(), so);
  ws.phases().sampling += phase.seconds();
  if (sampler.positive_count() == 0) {
    result.status = PlanStatus::unsolvable;
    result.message = "no roadmap node has a positive combined score (every node is forbidden or enables no task "
                     "activity); set sampler.uniform_fallback to sample uniformly anyway";
    result.stop_reason = "infeasible";
    return result;
  }
  // With no suppression radius, a draw of every positive node is the whole candidate set.
  const bool full_draw_possible = options.sampler.separation_radius == 0.0 || options.sampler.suppression > 0.0;
  const bool preferences = ws.has_preferences();
  Rng rng(options.sampler.seed);
  // The last refine_share of the time is kept for the refinement when the loop runs to the limit.
  const double loop_limit = set.refine ? set.time_limit * (1.0 - set.refine_share) : set.time_limit;
  std::size_t k = set.initial_size;
  std::size_t unsolvable_at_full = 0;
  std::size_t since_improvement = 0;
  std::size_t errors_in_a_row = 0;
  result.stop_reason = "time limit";
  while (true) {
    const double now = clock.seconds();
    const double left = loop_limit - now;
    if (left <= 0.0) break;
    if (options.interrupt && options.interrupt->load()) {
      result.stop_reason = "interrupted";
      break;
    }
    if (set.max_calls > 0 && result.calls.size() >= set.max_calls) {
      result.stop_reason = "call limit";
      break;
    }
    phase.restart();
    const std::vector<NodeId> drawn = sampler.draw(k, rng);
    // Fixed waypoints (scenario `waypoints:`) join every sample; the size rules
    // below look at the draw.
    const std::vector<NodeId> nodes = ws.with_fixed_nodes(drawn);
    const TaskModel model = ws.build_model(nodes);
    ws.phases().sampling += phase.seconds();
    phase.restart();
    const double limit = std::min(set.call_limit, left);
    PlannerResult r = planner.solve(model, Deadline::after(limit).with_interrupt(options.interrupt));
    ws.phases().planning += phase.seconds();
    const bool covers_all = full_draw_possible && drawn.size() == sampler.positive_count() + 1;
    const bool exhausted = drawn.size() < k + 1;  // the draw ran out of drawable nodes
    const std::ptrdiff_t best_before = result.best;
    result.calls.push_back({clock.seconds(), k, nodes.size(), r.status, r.seconds});
    if (r.status == PlanStatus::solved) {
      record_solution(result, Solution{clock.seconds(), std::move(r.plan), nodes, result.calls.size() - 1, r.optimal, {}, {}},
                      preferences, options);
      if (set.stop_when_optimal && covers_all && r.optimal) {
        result.proven_optimal = true;
        result.stop_reason = "optimal";
        break;
      }
    } else if (r.status == PlanStatus::timeout) {
      if (options.interrupt && options.interrupt->load()) {
        result.stop_reason = "interrupted";
        break;
      }
    } else if (r.status == PlanStatus::unsolvable) {
      // Unsolvable on every candidate at once cannot happen after the
      // feasibility check unless the planner disagrees; stop rather than spin.
      if (covers_all && ++unsolvable_at_full >= 2) {
        result.stop_reason = "unsolvable on every candidate";
        break;
      }
    } else {
      // A planner that crashed or printed a plan the validator rejected: one
      // bad call does not end the run; several in a row do, keeping the best plan.
      log_warning("planner call " + std::to_string(result.calls.size()) + ": " + r.message);
      if (++errors_in_a_row >= kMaxErrorsInARow) {
        result.message = r.message;
        result.stop_reason = "planner errors";
        if (result.best < 0) {
          result.status = PlanStatus::error;
          return result;
        }
        break;
      }
    }
    if (r.status != PlanStatus::error) errors_in_a_row = 0;
    // k beyond the roadmap: every draw is already the whole candidate set.
    k = std::min(next_sample_size(k, r.status, set), std::max<std::size_t>(1, sampler.positive_count()));
    // The start and the fixed waypoints join every draw; the model must fit the memory budget.
    const std::size_t others = 1 + ws.fixed_nodes().size();
    k = std::min(k, ws.max_model_waypoints() > others + 1 ? ws.max_model_waypoints() - others : std::size_t(1));
    since_improvement = result.best != best_before ? 0 : since_improvement + 1;
    if (set.stagnation_calls > 0 && exhausted && result.best >= 0 && since_improvement >= set.stagnation_calls) {
      result.stop_reason = "stagnated";
      break;
    }
  }
  if (set.refine && result.best >= 0 && !(options.interrupt && options.interrupt->load())) {
    // The best few distinct plans found are refined in turn (a plan with
    // another order or other stops can come out shorter once off the roadmap),
    // best first, while time is left.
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
    phase.restart();
    for (const Solution* s : starts) {
      const double left = set.time_limit - clock.seconds();
      if (left <= 0.0 || (options.interrupt && options.interrupt->load())) break;
      RefineOptions ro;
      ro.seed = options.sampler.seed;
      if (std::optional<Solution> r = refine_solution(ws, *s, ro, Deadline::after(left).with_interrupt(options.interrupt))) {
        r->seconds = clock.seconds();
        refined.push_back(std::move(*r));
      }
    }
    ws.phases().planning += phase.seconds();
    for (Solution& r : refined) {
      record_solution(result, std::move(r), preferences, options);
      if (result.best == std::ptrdiff_t(result.solutions.size() - 1)) result.refined = true;
    }
  }
  if (result.best >= 0) {
    result.status = PlanStatus::solved;
  } else {
    result.status = PlanStatus::timeout;
    result.message = "no plan found within " + std::to_string(set.time_limit) + " s (" +
                     std::to_string(result.calls.size()) + " planner calls)";
  }
  return result;
}

AnytimeResult run_reference(Workspace& ws, Planner& planner, double time_limit, const std::atomic<bool>* interrupt) {
  AnytimeResult result;
  if (const std::string why = ws.infeasibility(); !why.empty()) {
    result.status = PlanStatus::unsolvable;
    result.message = why;
    result.stop_reason = "infeasible";
    return result;
  }
  Stopwatch phase;
  const std::vector<NodeId> nodes = ws.candidate_nodes();
  const TaskModel model = ws.build_model(nodes);
  ws.phases().sampling += phase.seconds();
  phase.restart();
  const double left = std::max(0.0, time_limit - ws.clock().seconds());
  PlannerResult r = planner.solve(model, Deadline::after(left).with_interrupt(interrupt));
  ws.phases().planning += phase.seconds();
  result.calls.push_back({ws.clock().seconds(), nodes.size() - 1, nodes.size(), r.status, r.seconds});
  result.status = r.status;
  result.message = r.message;
  if (r.status == PlanStatus::solved) {
    result.solutions.push_back({ws.clock().seconds(), std::move(r.plan), nodes, 0, r.optimal, {}, {}});
    result.best = 0;
    result.proven_optimal = r.optimal;
    result.stop_reason = r.optimal ? "optimal" : "time limit";
  } else {
    result.stop_reason = to_string(r.status);
  }
  if (interrupt && interrupt->load() && !result.proven_optimal) result.stop_reason = "interrupted";
  return result;
}

}  // namespace taws
