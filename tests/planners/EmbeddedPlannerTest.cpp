#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "support/TestSupport.h"
#include "taws/core/Random.h"
#include "taws/core/Stopwatch.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/task/PlanValidator.h"
#include "taws/task/TaskModel.h"

namespace taws {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------- model builders

// Waypoints at points in the plane, travel = Euclidean distance (a metric), wp0 the start.
struct Points {
  std::vector<double> x, y;
  std::vector<int> component;  // waypoints in different components cannot reach each other
};

std::vector<float> travel_between(const Points& p) {
  const std::size_t k = p.x.size();
  std::vector<float> t(k * k, kInf);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < k; ++j) {
      if (i == j) {
        t[i * k + j] = 0.0f;
      } else if (p.component[i] == p.component[j]) {
        t[i * k + j] = float(std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]));
      }
    }
  }
  return t;
}

TaskModel empty_model(const Points& p, std::size_t activities, double duration = 1.0) {
  TaskModel m;
  const std::size_t k = p.x.size();
  m.travel = travel_between(p);
  for (std::size_t a = 0; a < activities; ++a) {
    // Appended rather than "a" + to_string(a): GCC 12 warns falsely (-Wrestrict) on the latter.
    std::string id = "a";
    id.append(std::to_string(a));
    m.activities.push_back({id, "do " + id, duration});
  }
  m.enabled.assign(k, {});
  m.may_dwell.assign(k, 1);
  m.penalty_rate.assign(k, 0.0);
  return m;
}

Points line_points(const std::vector<double>& xs) {
  Points p;
  p.x = xs;
  p.y.assign(xs.size(), 0.0);
  p.component.assign(xs.size(), 0);
  return p;
}

void enable(TaskModel& m, WaypointId w, ActivityId a) {
  auto& list = m.enabled[w];
  list.insert(std::upper_bound(list.begin(), list.end(), a), a);
}

// A small random model of every feature: components, forbidden waypoints, penalties,
// at-least-k groups, precedence (sometimes cyclic), either objective; with `one_way`,
// sometimes a one-way door (reachability then differs from waypoint to waypoint, which
// the exact search's penalty levels must handle).
TaskModel random_small_model(Rng& rng, bool one_way = false) {
  const std::size_t k = 2 + rng.below(5);  // 2..6 waypoints
  const std::size_t n = 1 + rng.below(5);  // 1..5 activities
  Points p;
  for (std::size_t w = 0; w < k; ++w) {
    p.x.push_back(rng.uniform(0.0, 10.0));
    p.y.push_back(rng.uniform(0.0, 10.0));
    p.component.push_back(w > 0 && rng.uniform() < 0.12 ? 1 : 0);
  }
  TaskModel m = empty_model(p, n);
  for (auto& a : m.activities) a.duration = rng.uniform() < 0.15 ? 0.0 : rng.uniform(0.5, 4.0);
  for (std::size_t w = 0; w < k; ++w) {
    for (ActivityId a = 0; a < n; ++a)
      if (rng.uniform() < 0.4) enable(m, WaypointId(w), a);
    m.may_dwell[w] = rng.uniform() < 0.85 ? 1 : 0;
    m.penalty_rate[w] = rng.uniform() < 0.5 ? 0.0 : rng.uniform(0.0, 1.0);
  }
  // Disjoint groups over a shuffled subset of the activities.
  std::vector<ActivityId> order(n);
  for (ActivityId a = 0; a < n; ++a) order[a] = a;
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  const std::size_t groups = 1 + rng.below(2);
  std::size_t next = 0;
  for (std::size_t g = 0; g < groups && next < n; ++g) {
    RequirementGroup group;
    group.name = "order_" + std::to_string(g);
    const std::size_t size = 1 + rng.below(n - next);
    for (std::size_t i = 0; i < size; ++i) group.activities.push_back(order[next++]);
    group.at_least = std::uint32_t(rng.below(group.activities.size() + 1));
    if (group.at_least == 0 && rng.uniform() < 0.7) group.at_least = 1;
    m.goal.push_back(group);
  }
  for (ActivityId a = 0; a < n; ++a)
    for (ActivityId b = a + 1; b < n; ++b)
      if (rng.uniform() < 0.15) m.precedence.push_back({a, b});
  if (n >= 2 && rng.uniform() < 0.05) m.precedence.push_back({ActivityId(n - 1), 0});  // may close a cycle
  m.objective = rng.uniform() < 0.5 ? Objective::duration : Objective::penalty_then_duration;
  if (one_way && rng.uniform() < 0.3) {
    // A one-way door: from the far side there is no way back (still a metric where finite).
    std::vector<char> far(k, 0);
    for (std::size_t w = 1; w < k; ++w) far[w] = rng.uniform() < 0.4 ? 1 : 0;
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < k; ++j)
        if (far[i] && !far[j]) m.travel[i * k + j] = kInf;
  }
  return m;
}

// Roadmap-like: K waypoints scattered over a square, each activity ("doughnut") doable from
// the waypoints in a ring around its centre; groups of (size, at_least), a few precedence
// pairs, some forbidden and penalised waypoints.
struct GeometricSpec {
  std::size_t waypoints = 40;
  std::vector<std::pair<std::size_t, std::uint32_t>> groups = {{6, 4}, {4, 3}};
  std::size_t precedence = 2;
  double side = 20.0;
  double ring_inner = 0.7, ring_outer = 3.0;
  Objective objective = Objective::duration;
};

TaskModel geometric_model(std::uint64_t seed, const GeometricSpec& spec) {
  Rng rng(seed);
  Points p;
  for (std::size_t w = 0; w < spec.waypoints; ++w) {
    p.x.push_back(w == 0 ? spec.side / 2 : rng.uniform(0.0, spec.side));
    p.y.push_back(w == 0 ? spec.side / 2 : rng.uniform(0.0, spec.side));
    p.component.push_back(0);
  }
  std::size_t n = 0;
  for (const auto& g : spec.groups) n += g.first;
  TaskModel m = empty_model(p, n, 5.0);
  for (std::size_t w = 1; w < spec.waypoints; ++w) {
    m.may_dwell[w] = rng.uniform() < 0.9 ? 1 : 0;
    m.penalty_rate[w] = rng.uniform() < 0.3 ? rng.uniform(0.0, 1.0) : 0.0;
  }
  for (ActivityId a = 0; a < n; ++a) {
    const double cx = rng.uniform(0.0, spec.side), cy = rng.uniform(0.0, spec.side);
    std::size_t nearest = 1;
    double nearest_d = 1e300;
    bool any = false;
    for (std::size_t w = 1; w < spec.waypoints; ++w) {
      const double d = std::hypot(p.x[w] - cx, p.y[w] - cy);
      if (d > spec.ring_inner && d < spec.ring_outer) {
        enable(m, WaypointId(w), a);
        any = any || m.may_dwell[w];
      }
      if (m.may_dwell[w] && d < nearest_d) {
        nearest_d = d;
        nearest = w;
      }
    }
    if (!any) enable(m, WaypointId(nearest), a);  // every activity doable somewhere
  }
  ActivityId next = 0;
  for (std::size_t g = 0; g < spec.groups.size(); ++g) {
    RequirementGroup group;
    group.name = "order_" + std::to_string(g);
    for (std::size_t i = 0; i < spec.groups[g].first; ++i) group.activities.push_back(next++);
    group.at_least = spec.groups[g].second;
    m.goal.push_back(group);
  }
  for (std::size_t i = 0; i < spec.precedence && n >= 2; ++i) {
    ActivityId a = ActivityId(rng.below(n)), b = ActivityId(rng.below(n));
    if (a == b) continue;
    if (a > b) std::swap(a, b);  // lower id first: never a cycle
    m.precedence.push_back({a, b});
  }
  m.objective = spec.objective;
  return m;
}

// ---------------------------------------------------------------- brute force

// Every sequence of (activity, waypoint) choices, costed by its own simple arithmetic.
struct BruteForce {
  const TaskModel& m;
  bool found = false;
  double best_penalty = 0.0, best_duration = 0.0;

  bool goal(const std::vector<char>& done) const {
    for (const auto& g : m.goal) {
      std::uint32_t c = 0;
      for (ActivityId a : g.activities) c += done[a] ? 1 : 0;
      if (c < g.at_least) return false;
    }
    return true;
  }
  bool better(double pen, double dur) const {
    if (!found) return true;
    if (m.objective == Objective::penalty_then_duration) {
      const double tol = 1e-9 * std::max({1.0, pen, best_penalty});
      if (pen < best_penalty - tol) return true;
      if (pen > best_penalty + tol) return false;
    }
    return dur < best_duration;
  }
  void search(std::vector<char>& done, WaypointId at, double pen, double dur) {
    if (goal(done)) {
      if (better(pen, dur)) {
        found = true;
        best_penalty = pen;
        best_duration = dur;
      }
      return;  // more steps only cost more
    }
    const std::size_t k = m.waypoint_count();
    for (ActivityId a = 0; a < m.activities.size(); ++a) {
      if (done[a]) continue;
      bool ready = true;
      for (const Precedence& p : m.precedence)
        if (p.after == a && !done[p.before]) ready = false;
      if (!ready) continue;
      for (WaypointId w = 0; w < k; ++w) {
        if (!m.may_dwell[w]) continue;
        if (std::find(m.enabled[w].begin(), m.enabled[w].end(), a) == m.enabled[w].end()) continue;
        const double travel = m.travel[std::size_t(at) * k + w];
        if (std::isinf(travel)) continue;
        const double d = m.activities[a].duration;
        done[a] = 1;
        search(done, w, pen + d * m.penalty_rate[w], dur + travel + d);
        done[a] = 0;
      }
    }
  }
  void run() {
    std::vector<char> done(m.activities.size(), 0);
    search(done, 0, 0.0, 0.0);
  }
};

// Plan cost equal to the optimum within the float rounding of the travel sums.
void expect_matches(const TaskModel& m, const Plan& plan, double penalty, double duration, const std::string& what) {
  EXPECT_NEAR(plan.duration, duration, 1e-4 * std::max(1.0, duration)) << what;
  if (m.objective == Objective::penalty_then_duration) {
    EXPECT_NEAR(plan.penalty, penalty, 1e-6 * std::max(1.0, penalty)) << what;
  }
}

EmbeddedPlannerOptions heuristic_only(std::uint64_t seed = 1) {
  EmbeddedPlannerOptions o;
  o.exact_state_budget = 0;
  o.seed = seed;
  return o;
}

// ---------------------------------------------------------------- tests

TEST(EmbeddedPlanner, ExactSearchEqualsBruteForceOnHundredsOfSmallRandomModels) {
  Rng rng(20240611);
  EmbeddedPlanner planner;
  int solved = 0, unsolvable = 0, by_penalty = 0;
  for (int i = 0; i < 600; ++i) {
    const TaskModel m = random_small_model(rng, /*one_way=*/true);
    BruteForce brute{m};
    brute.run();
    const PlannerResult r = planner.solve(m, StopToken());
    const std::string what = "model " + std::to_string(i);
    if (!brute.found) {
      EXPECT_EQ(r.status, PlanStatus::unsolvable) << what << ": " << r.message;
      ++unsolvable;
      continue;
    }
    ASSERT_EQ(r.status, PlanStatus::solved) << what << ": " << r.message;
    EXPECT_TRUE(r.optimal) << what;
    const PlanCheck check = validate_plan(m, r.plan);
    EXPECT_TRUE(check.valid) << what << ": " << check.reason;
    expect_matches(m, r.plan, brute.best_penalty, brute.best_duration, what);
    ++solved;
    by_penalty += m.objective == Objective::penalty_then_duration ? 1 : 0;
  }
  // The generator must exercise both outcomes and both objectives.
  EXPECT_GT(solved, 300);
  EXPECT_GT(unsolvable, 40);
  EXPECT_GT(by_penalty, 120);
}

TEST(EmbeddedPlanner, HeuristicAloneFindsTheOptimumOnAlmostAllSmallRandomModels) {
  Rng rng(777);
  EmbeddedPlanner planner(heuristic_only());
  int solved = 0, optimal = 0;
  for (int i = 0; i < 400; ++i) {
    const TaskModel m = random_small_model(rng);
    BruteForce brute{m};
    brute.run();
    const PlannerResult r = planner.solve(m, StopToken::after(1.0));
    const std::string what = "model " + std::to_string(i);
    if (!brute.found) {
      EXPECT_EQ(r.status, PlanStatus::unsolvable) << what;
      continue;
    }
    ASSERT_EQ(r.status, PlanStatus::solved) << what << ": " << r.message;
    const PlanCheck check = validate_plan(m, r.plan);
    ASSERT_TRUE(check.valid) << what << ": " << check.reason;
    ++solved;
    const bool same_penalty = m.objective == Objective::duration ||
                              std::abs(r.plan.penalty - brute.best_penalty) <= 1e-6 * std::max(1.0, brute.best_penalty);
    if (same_penalty && r.plan.duration <= brute.best_duration * (1 + 1e-4) + 1e-6) ++optimal;
  }
  EXPECT_GE(optimal, solved * 97 / 100) << optimal << " of " << solved;
}

TEST(EmbeddedPlanner, SeveralActivitiesAtOneWaypointNeedNoTravelBetweenThem) {
  // wp1 (x = 3) enables all three; each also has a nearer waypoint of its own in another direction.
  TaskModel m = empty_model(line_points({0.0, 3.0, -2.0, 2.0, -1.5}), 3, 2.0);
  for (ActivityId a = 0; a < 3; ++a) enable(m, 1, a);
  enable(m, 2, 0);
  enable(m, 3, 1);
  enable(m, 4, 2);
  m.goal = {{"order_0", {0, 1, 2}, 3}};
  const PlannerResult r = EmbeddedPlanner().solve(m, StopToken());
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  ASSERT_EQ(r.plan.steps.size(), 4u);  // one go, three acts
  EXPECT_EQ(r.plan.steps[0].kind, PlanStep::Kind::go);
  EXPECT_EQ(r.plan.steps[0].to, 1u);
  for (std::size_t i = 1; i < 4; ++i) EXPECT_EQ(r.plan.steps[i].kind, PlanStep::Kind::act);
  EXPECT_DOUBLE_EQ(r.plan.duration, 3.0 + 3 * 2.0);
  EXPECT_TRUE(validate_plan(m, r.plan).valid);

  const PlannerResult h = EmbeddedPlanner(heuristic_only()).solve(m, StopToken::after(1.0));
  ASSERT_EQ(h.status, PlanStatus::solved);
  EXPECT_DOUBLE_EQ(h.plan.duration, 9.0);
}

TEST(EmbeddedPlanner, AtLeastKGroupDoesOnlyItsCheapestMembers) {
  // Members at x = 1, -1, 2, 10, -10; durations 1 except a0 (long). Best two: a2 and a1 or a0?
  // a0 at x=1 lasts 20 s, so {a1 (x=-1), a2 (x=2)}: 1 + 3 travel + 2 acts = 6 s beats anything with a0.
  TaskModel m = empty_model(line_points({0.0, 1.0, -1.0, 2.0, 10.0, -10.0}), 5, 1.0);
  m.activities[0].duration = 20.0;
  for (ActivityId a = 0; a < 5; ++a) enable(m, WaypointId(a + 1), a);
  m.goal = {{"order_0", {0, 1, 2, 3, 4}, 2}};
  for (const auto& options : {EmbeddedPlannerOptions{}, heuristic_only()}) {
    const PlannerResult r = EmbeddedPlanner(options).solve(m, StopToken::after(1.0));
    ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
    std::vector<ActivityId> done;
    for (const PlanStep& s : r.plan.steps)
      if (s.kind == PlanStep::Kind::act) done.push_back(s.activity);
    std::sort(done.begin(), done.end());
    EXPECT_EQ(done, (std::vector<ActivityId>{1, 2}));
    EXPECT_NEAR(r.plan.duration, 6.0, 1e-6);
  }
}

TEST(EmbeddedPlanner, PrecedenceIsRespectedEvenWhenTheOtherOrderIsShorter) {
  // a1 lies on the way to a0, but a0 must come first: 0 -> 4 (a0) -> 2 (a1) = 4 + 2 travel.
  TaskModel m = empty_model(line_points({0.0, 4.0, 2.0}), 2, 1.0);
  enable(m, 1, 0);
  enable(m, 2, 1);
  m.goal = {{"order_0", {0, 1}, 2}};
  m.precedence = {{0, 1}};
  for (const auto& options : {EmbeddedPlannerOptions{}, heuristic_only()}) {
    const PlannerResult r = EmbeddedPlanner(options).solve(m, StopToken::after(1.0));
    ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
    EXPECT_TRUE(validate_plan(m, r.plan).valid);
    EXPECT_NEAR(r.plan.duration, 8.0, 1e-6);
  }
}

TEST(EmbeddedPlanner, PredecessorsOutsideTheGoalAreDoneFirst) {
  // Only a1 is required, but it needs a0 (at a far waypoint) first.
  TaskModel m = empty_model(line_points({0.0, 1.0, -5.0}), 2, 1.0);
  enable(m, 1, 1);
  enable(m, 2, 0);
  m.goal = {{"order_0", {1}, 1}};
  m.precedence = {{0, 1}};
  const PlannerResult r = EmbeddedPlanner().solve(m, StopToken());
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_TRUE(validate_plan(m, r.plan).valid);
  EXPECT_NEAR(r.plan.duration, 5.0 + 1.0 + 6.0 + 1.0, 1e-6);
}

TEST(EmbeddedPlanner, PenaltyObjectivePrefersUnpenalisedWaypointsOverShorterPlans) {
  // a0 at wp1 (near, penalised) or wp2 (far, free).
  TaskModel m = empty_model(line_points({0.0, 1.0, 5.0}), 1, 2.0);
  enable(m, 1, 0);
  enable(m, 2, 0);
  m.penalty_rate = {0.0, 0.5, 0.0};
  m.goal = {{"order_0", {0}, 1}};
  const PlannerResult shortest = EmbeddedPlanner().solve(m, StopToken());
  ASSERT_EQ(shortest.status, PlanStatus::solved);
  EXPECT_DOUBLE_EQ(shortest.plan.duration, 3.0);
  EXPECT_DOUBLE_EQ(shortest.plan.penalty, 1.0);
  m.objective = Objective::penalty_then_duration;
  for (const auto& options : {EmbeddedPlannerOptions{}, heuristic_only()}) {
    const PlannerResult r = EmbeddedPlanner(options).solve(m, StopToken::after(1.0));
    ASSERT_EQ(r.status, PlanStatus::solved);
    EXPECT_DOUBLE_EQ(r.plan.penalty, 0.0);
    EXPECT_DOUBLE_EQ(r.plan.duration, 7.0);
  }
}

TaskModel two_activity_model() {
  TaskModel m = empty_model(line_points({0.0, 1.0, 2.0}), 2, 1.0);
  enable(m, 1, 0);
  enable(m, 2, 1);
  m.goal = {{"order_7", {0, 1}, 2}};
  return m;
}

void expect_unsolvable(const TaskModel& m, const std::string& fragment) {
  for (const auto& options : {EmbeddedPlannerOptions{}, heuristic_only()}) {
    Stopwatch clock;
    const PlannerResult r = EmbeddedPlanner(options).solve(m, StopToken::after(5.0));
    EXPECT_LT(clock.seconds(), 0.1 * test::kTimeScale);
    EXPECT_EQ(r.status, PlanStatus::unsolvable);
    EXPECT_NE(r.message.find("goal group 'order_7'"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(fragment), std::string::npos) << r.message;
  }
}

TEST(EmbeddedPlanner, ReportsUnsolvableWhenAnActivityIsEnabledNowhere) {
  TaskModel m = two_activity_model();
  m.enabled[2].clear();
  expect_unsolvable(m, "'do a1' enabled at no waypoint");
}

TEST(EmbeddedPlanner, ReportsUnsolvableWhenAnActivityIsEnabledOnlyWhereTheRobotMayNotStop) {
  TaskModel m = two_activity_model();
  m.may_dwell[2] = 0;
  expect_unsolvable(m, "'do a1' enabled only at waypoints where the robot may not stop");
}

TEST(EmbeddedPlanner, ReportsUnsolvableWhenAnActivityIsEnabledOnlyAtUnreachableWaypoints) {
  Points p = line_points({0.0, 1.0, 2.0});
  p.component[2] = 1;
  TaskModel m = empty_model(p, 2, 1.0);
  enable(m, 1, 0);
  enable(m, 2, 1);
  m.goal = {{"order_7", {0, 1}, 2}};
  expect_unsolvable(m, "'do a1' enabled only at waypoints unreachable from the start");
}

TEST(EmbeddedPlanner, ReportsUnsolvableOnAPrecedenceCycle) {
  TaskModel m = two_activity_model();
  m.precedence = {{0, 1}, {1, 0}};
  expect_unsolvable(m, "on a precedence cycle");
}

TEST(EmbeddedPlanner, ReportsUnsolvableWhenAPredecessorCannotBeDone) {
  TaskModel m = empty_model(line_points({0.0, 1.0, 2.0}), 3, 1.0);
  enable(m, 1, 0);
  enable(m, 2, 1);  // a2 enabled nowhere, and a1 needs it
  m.goal = {{"order_7", {0, 1}, 2}};
  m.precedence = {{2, 1}};
  expect_unsolvable(m, "'do a1' needs 'do a2' first, which cannot be done");
}

TEST(EmbeddedPlanner, AtLeastKGroupIsSolvableWhileEnoughMembersAreDoable) {
  TaskModel m = two_activity_model();
  m.enabled[2].clear();
  m.goal[0].at_least = 1;
  const PlannerResult r = EmbeddedPlanner().solve(m, StopToken());
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_TRUE(validate_plan(m, r.plan).valid);
}

TEST(EmbeddedPlanner, NothingRequiredGivesAnEmptyOptimalPlan) {
  TaskModel m = two_activity_model();
  m.goal[0].at_least = 0;
  const PlannerResult r = EmbeddedPlanner().solve(m, StopToken());
  ASSERT_EQ(r.status, PlanStatus::solved);
  EXPECT_TRUE(r.optimal);
  EXPECT_TRUE(r.plan.steps.empty());
  EXPECT_EQ(r.plan.duration, 0.0);
}

TEST(EmbeddedPlanner, AnInconsistentModelIsReportedAsAnError) {
  TaskModel m = two_activity_model();
  m.travel.pop_back();
  const PlannerResult r = EmbeddedPlanner().solve(m, StopToken());
  EXPECT_EQ(r.status, PlanStatus::error);
  EXPECT_NE(r.message.find("travel"), std::string::npos) << r.message;
  EXPECT_STREQ(to_string(r.status), "error");
}

TEST(EmbeddedPlanner, AnExpiredDeadlineGivesTimeoutAtOnce) {
  const TaskModel m = geometric_model(5, GeometricSpec{});
  Stopwatch clock;
  const PlannerResult r = EmbeddedPlanner().solve(m, StopToken::after(-1.0));
  EXPECT_EQ(r.status, PlanStatus::timeout);
  EXPECT_LT(clock.seconds(), 0.05 * test::kTimeScale);
}

TEST(EmbeddedPlanner, HonoursTheDeadlineOnALargeModel) {
  // 60 relevant activities over 300 waypoints: far beyond the exact search.
  GeometricSpec spec;
  spec.waypoints = 300;
  spec.groups = {{20, 12}, {20, 12}, {20, 20}};
  spec.precedence = 10;
  spec.side = 60.0;
  spec.ring_outer = 5.0;
  for (const Objective objective : {Objective::duration, Objective::penalty_then_duration}) {
    spec.objective = objective;
    const TaskModel m = geometric_model(99, spec);
    // The greedy construction alone takes up to about 20 ms here (several times
    // that in an instrumented build): the budget scales with the build's speed.
    constexpr double kBudget = 0.2 * test::kTimeScale;
    Stopwatch clock;
    const PlannerResult r = EmbeddedPlanner().solve(m, StopToken::after(kBudget));
    const double seconds = clock.seconds();
    EXPECT_LT(seconds, kBudget + 0.05 * test::kTimeScale);
    ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
    EXPECT_FALSE(r.optimal);
    EXPECT_GT(r.expanded, 0u);
    const PlanCheck check = validate_plan(m, r.plan);
    EXPECT_TRUE(check.valid) << check.reason;
    std::printf("[ info     ] large model (%s): %.3f s, %llu iterations, duration %.1f, penalty %.2f\n",
                objective == Objective::duration ? "duration" : "penalty", seconds,
                static_cast<unsigned long long>(r.expanded), r.plan.duration, r.plan.penalty);
  }
}

TEST(EmbeddedPlanner, HeuristicIsWithinTwoPercentOfTheExactOptimumOnMidSizeModels) {
  constexpr int kInstances = 50;
  int within = 0;
  double exact_seconds = 0.0, worst_gap = 0.0, mean_gap = 0.0;
  for (int i = 0; i < kInstances; ++i) {
    GeometricSpec spec;  // R = 10, K = 40
    spec.objective = i % 5 == 4 ? Objective::penalty_then_duration : Objective::duration;
    const TaskModel m = geometric_model(1000 + std::uint64_t(i), spec);
    const PlannerResult exact = EmbeddedPlanner().solve(m, StopToken());
    ASSERT_EQ(exact.status, PlanStatus::solved) << exact.message;
    ASSERT_TRUE(exact.optimal);
    exact_seconds += exact.seconds;
    const PlannerResult h = EmbeddedPlanner(heuristic_only(std::uint64_t(i) + 1)).solve(m, StopToken::after(0.2));
    ASSERT_EQ(h.status, PlanStatus::solved) << h.message;
    ASSERT_TRUE(validate_plan(m, h.plan).valid);
    const bool same_penalty = m.objective == Objective::duration ||
                              h.plan.penalty <= exact.plan.penalty + 1e-6 * std::max(1.0, exact.plan.penalty);
    const double gap = h.plan.duration / exact.plan.duration - 1.0;
    EXPECT_GE(gap, -1e-6) << "instance " << i << ": the heuristic beat the exact optimum";
    if (same_penalty && gap <= 0.02) ++within;
    worst_gap = std::max(worst_gap, same_penalty ? gap : 1.0);
    mean_gap += gap / kInstances;
  }
  std::printf(
      "[ info     ] R=10 K=40: exact %.2f ms mean; heuristic within 2%% on %d/%d, mean gap %.3f%%, worst %.3f%%\n",
      1e3 * exact_seconds / kInstances, within, kInstances, 100 * mean_gap, 100 * worst_gap);
  EXPECT_GE(within, kInstances * 9 / 10);
}

TEST(EmbeddedPlanner, SameSeedGivesTheSamePlan) {
  GeometricSpec spec;
  spec.waypoints = 80;
  spec.groups = {{10, 6}, {10, 6}};
  spec.precedence = 4;
  const TaskModel m = geometric_model(42, spec);
  EmbeddedPlannerOptions options = heuristic_only(7);
  options.stagnation_iterations = 300;  // stops by stagnation, not by the clock
  const PlannerResult a = EmbeddedPlanner(options).solve(m, StopToken());
  const PlannerResult b = EmbeddedPlanner(options).solve(m, StopToken());
  ASSERT_EQ(a.status, PlanStatus::solved);
  ASSERT_EQ(b.status, PlanStatus::solved);
  EXPECT_EQ(a.expanded, b.expanded);
  EXPECT_EQ(a.plan.duration, b.plan.duration);
  ASSERT_EQ(a.plan.steps.size(), b.plan.steps.size());
  for (std::size_t i = 0; i < a.plan.steps.size(); ++i) {
    EXPECT_EQ(a.plan.steps[i].kind, b.plan.steps[i].kind);
    EXPECT_EQ(a.plan.steps[i].to, b.plan.steps[i].to);
    EXPECT_EQ(a.plan.steps[i].activity, b.plan.steps[i].activity);
  }
}

TEST(EmbeddedPlanner, ExactSearchStoppedByTheDeadlineFallsBackToTheHeuristicPlan) {
  GeometricSpec spec;
  spec.waypoints = 60;
  spec.groups = {{10, 10}, {10, 10}};  // R = 20: 2^20 subsets x ~60 waypoints, far more than 0.1 s of work
  spec.side = 30.0;
  const TaskModel m = geometric_model(3, spec);
  EmbeddedPlannerOptions options;
  options.exact_state_budget = std::uint64_t(1) << 26;
  Stopwatch clock;
  const PlannerResult r = EmbeddedPlanner(options).solve(m, StopToken::after(0.1));
  EXPECT_LT(clock.seconds(), 0.1 + 0.05 * test::kTimeScale);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_FALSE(r.optimal);
  EXPECT_TRUE(validate_plan(m, r.plan).valid);
}

TEST(EmbeddedPlanner, ExactSearchOverAWholeRoadmapIsFast) {
  // The reference mode: R = 10 over a 1000-waypoint roadmap.
  GeometricSpec spec;
  spec.waypoints = 1000;
  spec.groups = {{10, 10}};
  spec.precedence = 3;
  spec.side = 40.0;
  spec.ring_outer = 4.0;
  for (const Objective objective : {Objective::duration, Objective::penalty_then_duration}) {
    spec.objective = objective;
    const TaskModel m = geometric_model(11, spec);
    Stopwatch clock;
    const PlannerResult r = EmbeddedPlanner().solve(m, StopToken());
    const double seconds = clock.seconds();
    ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
    EXPECT_TRUE(r.optimal);
    EXPECT_TRUE(validate_plan(m, r.plan).valid);
    EXPECT_LT(seconds, 2.0);
    std::printf("[ info     ] R=10 K=1000 exact (%s): %.3f s, %llu states expanded\n",
                objective == Objective::duration ? "duration" : "penalty", seconds,
                static_cast<unsigned long long>(r.expanded));
  }
}

}  // namespace
}  // namespace taws
