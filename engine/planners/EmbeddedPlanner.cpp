#include "taws/planners/EmbeddedPlanner.h"

#include <utility>
#include <vector>

#include "planners/EmbeddedInstance.h"
#include "planners/SubsetDp.h"
#include "planners/VisitSearch.h"
#include "taws/core/Error.h"

namespace taws {

namespace {

// Go (when elsewhere) then act, for each (activity, waypoint) in order; timed by the model.
Plan make_plan(const TaskModel& model, const embedded::Sequence& sequence) {
  std::vector<PlanStep> steps;
  WaypointId here = 0;
  for (const embedded::Step& s : sequence) {
    if (s.waypoint != here) {
      PlanStep go;
      go.kind = PlanStep::Kind::go;
      go.from = here;
      go.to = s.waypoint;
      steps.push_back(go);
      here = s.waypoint;
    }
    PlanStep act;
    act.kind = PlanStep::Kind::act;
    act.from = act.to = s.waypoint;
    act.activity = s.activity;
    steps.push_back(act);
  }
  return evaluate_plan(model, std::move(steps));
}

embedded::Cost cost_of(const Plan& plan) {
  return {plan.penalty, plan.duration};
}

}  // namespace

PlannerResult EmbeddedPlanner::solve(const TaskModel& model, const StopToken& stop) {
  Stopwatch clock;
  PlannerResult result;
  const auto done = [&](PlanStatus status, std::string message = {}) {
    return result.finish(status, std::move(message), clock.seconds());
  };
  try {
    validate_model(model);
  } catch (const Error& e) {
    return done(PlanStatus::error, e.what());
  }

  embedded::Instance instance(model);
  if (std::string why = instance.analyse(); !why.empty()) return done(PlanStatus::unsolvable, why);
  if (instance.groups.empty()) {
    // Nothing is required: staying put is the (optimal) plan.
    result.plan = evaluate_plan(model, {});
    result.optimal = true;
    return done(PlanStatus::solved);
  }

  embedded::SubsetDp dp(instance);
  const bool exact = options_.exact_state_budget > 0 && dp.states() <= options_.exact_state_budget;
  embedded::VisitSearch search(instance, options_.seed);
  // Even when the exact search runs, a quick tour gives it a bound to prune with
  // and a fallback if the deadline stops it.
  const bool have_tour = search.construct(stop);

  if (exact) {
    const embedded::Cost bound = search.best_cost();
    const embedded::DpResult exact_result = dp.run(have_tour ? &bound : nullptr, stop);
    result.expanded = exact_result.expanded + search.iterations();
    if (!exact_result.finished) {
      if (!have_tour) return done(PlanStatus::timeout, "the exact search did not finish by the deadline");
      result.plan = make_plan(model, search.best_sequence());
      return done(PlanStatus::solved, "deadline reached during the exact search; heuristic plan");
    }
    if (!exact_result.found && !have_tour)
      return done(PlanStatus::unsolvable, "no order of the activities reaches the goal (exhaustive search)");
    result.plan = make_plan(model, have_tour ? search.best_sequence() : exact_result.sequence);
    if (exact_result.found && have_tour) {
      // The search only reports strictly better plans; re-timed in double, keep the better one.
      Plan found = make_plan(model, exact_result.sequence);
      if (!instance.order.less(cost_of(result.plan), cost_of(found))) result.plan = std::move(found);
    }
    result.optimal = true;
    return done(PlanStatus::solved);
  }

  if (have_tour) search.search(stop, options_.stagnation_iterations, options_.max_iterations);
  result.expanded = search.iterations();
  if (!search.has_tour()) return done(PlanStatus::timeout, "no plan found by the deadline");
  result.plan = make_plan(model, search.best_sequence());
  return done(PlanStatus::solved);
}

}  // namespace taws
