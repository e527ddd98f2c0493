#pragma once
// Private to EmbeddedPlanner.cpp: the anytime heuristic. A tour is a sequence
// of visits, a visit = (waypoint, the activities done there in precedence
// order). Two greedy rules build a first tour that satisfies every group:
// cheapest insertion per activity (with whatever it needs first), and
// cheapest waypoint per missing member it serves (several members, of any
// groups, that become cheap together). Large-neighbourhood search then removes
// a few activities (random, related by place, a run of visits, or one group's
// choice) and repairs with either rule, each time followed by local search:
// dropping what is no longer needed, re-choosing every visit's waypoint (a
// layered shortest path), 2-opt, or-opt, moving single activities, merging two
// visits into one waypoint that enables both, swapping group members. Every
// tour kept is precedence-feasible (a predecessor's visit never comes after
// its successor's; within a visit activities follow a topological order).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "planners/EmbeddedInstance.h"
#include "taws/core/Random.h"
#include "taws/core/StopToken.h"
#include "taws/core/Stopwatch.h"

namespace taws::embedded {

struct Visit {
  WaypointId waypoint = 0;
  std::vector<ActivityId> acts;  // ascending topological rank
};

struct Tour {
  std::vector<Visit> visits;
  Cost cost;
  std::vector<int> visit_of;         // per activity: its visit, or -1 when not done
  std::vector<std::uint32_t> count;  // per group: members done
};

class VisitSearch {
 public:
  VisitSearch(const Instance& instance, std::uint64_t seed) : in_(instance), rng_(seed) {}

  // Greedy construction plus local search; false when no feasible tour was built (deadline or dead end).
  bool construct(const StopToken& stop);
  // Large-neighbourhood search until the stop, `stagnation` iterations without a better
  // tour (0: no such limit) or `max_iterations` (0: unbounded).
  void search(const StopToken& stop, std::uint64_t stagnation, std::uint64_t max_iterations);

  bool has_tour() const { return has_best_; }
  const Cost& best_cost() const { return best_.cost; }
  Sequence best_sequence() const;
  std::uint64_t iterations() const { return iterations_; }

 private:
  // Local search improvements must beat the current cost by this much (relative), so float noise cannot cycle.
  static constexpr double kImproveRelative = 1e-9;
  static constexpr std::size_t kMaxImproveRounds = 50;
  // Layered waypoint choice keeps at most this many candidate waypoints per visit.
  static constexpr std::size_t kMaxLayerCandidates = 48;
  static constexpr std::size_t kMaxOrOptLength = 3;
  // Destroy at most this fraction of the chosen activities (and at least kMinRemove).
  static constexpr double kMaxRemoveFraction = 0.4;
  static constexpr std::size_t kMinRemove = 2;
  // Repair perturbs insertion costs by up to this factor for diversity.
  static constexpr double kMaxNoise = 0.25;
  // Record-to-record acceptance: keep tours within this fraction of the best.
  static constexpr double kAcceptDeviation = 0.01;
  static constexpr std::uint64_t kRestartAfter = 300;

  struct Insertion {
    bool feasible = false;
    bool merge = false;  // into visits[position]; otherwise a new visit at index `position`
    std::size_t position = 0;
    WaypointId waypoint = 0;
    Cost delta;
  };

  bool better(const Cost& a, const Cost& b) const;
  WaypointId at(const Tour& t, std::ptrdiff_t i) const { return i < 0 ? WaypointId(0) : t.visits[i].waypoint; }
  double hop(WaypointId a, WaypointId b) const { return double(in_.travel(a, b)); }

  void refresh(Tour& t) const;
  bool precedence_ok(const Tour& t) const;
  bool goal_ok(const Tour& t) const;
  Insertion best_insertion(const Tour& t, ActivityId a) const;
  void apply(Tour& t, ActivityId a, const Insertion& ins) const;
  void insert_sorted(std::vector<ActivityId>& acts, ActivityId a) const;
  void remove_activity(Tour& t, ActivityId a) const;
  void merge_neighbours(Tour& t) const;
  std::vector<ActivityId> missing_chain(const Tour& t, ActivityId a) const;
  bool repair(Tour& t, double noise, const StopToken& stop);
  bool repair_by_place(Tour& t, double noise, const StopToken& stop);

  void improve(Tour& t, const StopToken& stop);
  bool drop_unneeded(Tour& t) const;
  bool choose_waypoints(Tour& t) const;
  bool two_opt(Tour& t) const;
  bool or_opt(Tour& t) const;
  bool relocate_activities(Tour& t) const;
  bool swap_members(Tour& t) const;
  bool merge_visits(Tour& t) const;
  bool try_order(Tour& t, std::vector<Visit> visits) const;

  void destroy(Tour& t);
  void remove_with_successors(Tour& t, ActivityId a) const;

  const Instance& in_;
  Rng rng_;
  Tour best_;
  bool has_best_ = false;
  std::uint64_t iterations_ = 0;
};

inline bool VisitSearch::better(const Cost& a, const Cost& b) const {
  if (in_.order.by_penalty()) {
    const double slack = penalty_slack(a.penalty, b.penalty);
    if (a.penalty < b.penalty - slack) return true;
    if (a.penalty > b.penalty + slack) return false;
  }
  return a.duration < b.duration - kImproveRelative * std::max(1.0, std::abs(b.duration));
}

inline void VisitSearch::refresh(Tour& t) const {
  t.visit_of.assign(in_.n, -1);
  t.count.assign(in_.groups.size(), 0);
  Cost c;
  WaypointId here = 0;
  for (std::size_t i = 0; i < t.visits.size(); ++i) {
    const Visit& v = t.visits[i];
    c.duration += hop(here, v.waypoint);
    here = v.waypoint;
    for (ActivityId a : v.acts) {
      c = c + in_.act_cost(a, v.waypoint);
      t.visit_of[a] = int(i);
      if (in_.group_of[a] >= 0) ++t.count[in_.group_of[a]];
    }
  }
  t.cost = c;
}

inline bool VisitSearch::precedence_ok(const Tour& t) const {
  for (const Visit& v : t.visits)
    for (ActivityId a : v.acts)
      for (ActivityId p : in_.preds[a])
        if (t.visit_of[p] < 0 || t.visit_of[p] > t.visit_of[a]) return false;
  return true;
}

inline bool VisitSearch::goal_ok(const Tour& t) const {
  for (std::size_t g = 0; g < in_.groups.size(); ++g)
    if (t.count[g] < in_.groups[g].need) return false;
  return true;
}

inline void VisitSearch::insert_sorted(std::vector<ActivityId>& acts, ActivityId a) const {
  const auto pos = std::upper_bound(acts.begin(), acts.end(), a,
                                    [&](ActivityId x, ActivityId y) { return in_.topo_rank[x] < in_.topo_rank[y]; });
  acts.insert(pos, a);
}

// Best place for `a` (all of whose predecessors are done): into a visit whose waypoint
// enables it, or as a new visit between two others, within its precedence window.
inline VisitSearch::Insertion VisitSearch::best_insertion(const Tour& t, ActivityId a) const {
  Insertion best;
  const std::ptrdiff_t nv = std::ptrdiff_t(t.visits.size());
  std::ptrdiff_t lo = -1, hi = nv;
  for (ActivityId p : in_.preds[a]) {
    if (t.visit_of[p] < 0) return best;
    lo = std::max<std::ptrdiff_t>(lo, t.visit_of[p]);
  }
  for (ActivityId s : in_.succs[a])
    if (t.visit_of[s] >= 0) hi = std::min<std::ptrdiff_t>(hi, t.visit_of[s]);
  if (lo > hi) return best;
  const double dur = in_.duration(a);
  for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(lo, 0); j <= std::min(hi, nv - 1); ++j) {
    const WaypointId w = t.visits[j].waypoint;
    if (!in_.can_do_at(a, w)) continue;
    const Cost delta = in_.act_cost(a, w);
    if (!best.feasible || in_.order.less(delta, best.delta)) best = {true, true, std::size_t(j), w, delta};
  }
  for (std::ptrdiff_t i = lo + 1; i <= hi; ++i) {
    const WaypointId prev = at(t, i - 1);
    const bool has_next = i < nv;
    const WaypointId next = has_next ? t.visits[i].waypoint : 0;
    const double base = has_next ? hop(prev, next) : 0.0;
    for (WaypointId w : in_.sites[a]) {
      double dt = hop(prev, w);
      if (has_next) dt += hop(w, next) - base;
      if (!std::isfinite(dt)) continue;
      const Cost delta{dur * in_.rate(w), dt + dur};
      if (!best.feasible || in_.order.less(delta, best.delta)) best = {true, false, std::size_t(i), w, delta};
    }
  }
  return best;
}

inline void VisitSearch::apply(Tour& t, ActivityId a, const Insertion& ins) const {
  if (ins.merge) {
    insert_sorted(t.visits[ins.position].acts, a);
  } else {
    t.visits.insert(t.visits.begin() + std::ptrdiff_t(ins.position), Visit{ins.waypoint, {a}});
  }
  merge_neighbours(t);
  refresh(t);
}

inline void VisitSearch::remove_activity(Tour& t, ActivityId a) const {
  const int i = t.visit_of[a];
  if (i < 0) return;
  auto& acts = t.visits[i].acts;
  acts.erase(std::find(acts.begin(), acts.end(), a));
  if (acts.empty()) t.visits.erase(t.visits.begin() + i);
  merge_neighbours(t);
  refresh(t);
}

// Consecutive visits to one waypoint are one visit (no travel between them).
inline void VisitSearch::merge_neighbours(Tour& t) const {
  for (std::size_t i = 1; i < t.visits.size();) {
    if (t.visits[i].waypoint != t.visits[i - 1].waypoint) {
      ++i;
      continue;
    }
    for (ActivityId a : t.visits[i].acts) insert_sorted(t.visits[i - 1].acts, a);
    t.visits.erase(t.visits.begin() + std::ptrdiff_t(i));
  }
}

// `a` and its predecessors not yet done, in precedence order.
inline std::vector<ActivityId> VisitSearch::missing_chain(const Tour& t, ActivityId a) const {
  std::vector<ActivityId> chain, stack{a};
  std::vector<char> seen(in_.n, 0);
  while (!stack.empty()) {
    const ActivityId b = stack.back();
    stack.pop_back();
    if (seen[b] || t.visit_of[b] >= 0) continue;
    seen[b] = 1;
    chain.push_back(b);
    for (ActivityId p : in_.preds[b]) stack.push_back(p);
  }
  std::sort(chain.begin(), chain.end(),
            [&](ActivityId x, ActivityId y) { return in_.topo_rank[x] < in_.topo_rank[y]; });
  return chain;
}

// Until every group is satisfied: add the member (with whatever it needs first) that is
// cheapest to insert, costs perturbed by up to `noise`.
inline bool VisitSearch::repair(Tour& t, double noise, const StopToken& stop) {
  for (;;) {
    if (goal_ok(t)) return true;
    if (stop.stop_requested()) return false;
    bool found = false;
    Cost best_score;
    std::vector<ActivityId> best_chain;
    for (std::size_t g = 0; g < in_.groups.size(); ++g) {
      if (t.count[g] >= in_.groups[g].need) continue;
      for (ActivityId a : in_.groups[g].members) {
        if (t.visit_of[a] >= 0) continue;
        std::vector<ActivityId> chain = missing_chain(t, a);
        Cost delta;
        if (chain.size() == 1) {
          const Insertion ins = best_insertion(t, a);
          if (!ins.feasible) continue;
          delta = ins.delta;
        } else {
          Tour trial = t;
          bool ok = true;
          for (ActivityId c : chain) {
            const Insertion ins = best_insertion(trial, c);
            if (!ins.feasible) {
              ok = false;
              break;
            }
            apply(trial, c, ins);
          }
          if (!ok) continue;
          delta = trial.cost - t.cost;
        }
        // Per member still missing: a chain that satisfies two requirements may cost twice as much.
        std::vector<std::uint32_t> lacking(in_.groups.size());
        for (std::size_t h = 0; h < in_.groups.size(); ++h)
          lacking[h] = in_.groups[h].need > t.count[h] ? in_.groups[h].need - t.count[h] : 0;
        std::size_t covered = 0;
        for (ActivityId c : chain) {
          const int h = in_.group_of[c];
          if (h >= 0 && lacking[h] > 0) {
            --lacking[h];
            ++covered;
          }
        }
        const double factor =
            (noise > 0.0 ? 1.0 + noise * rng_.uniform() : 1.0) / double(std::max<std::size_t>(1, covered));
        const Cost score{delta.penalty * factor, delta.duration * factor};
        if (!found || in_.order.less(score, best_score)) {
          found = true;
          best_score = score;
          best_chain = std::move(chain);
        }
      }
    }
    if (!found) return false;
    for (ActivityId c : best_chain) {
      const Insertion ins = best_insertion(t, c);
      if (!ins.feasible) return false;
      apply(t, c, ins);
    }
  }
}

// Until every group is satisfied: add the waypoint (new visit, or joining a visit already
// there) that does the most missing members per unit of cost. Sees what per-activity
// insertion cannot: several members, of any groups, that become cheap together.
inline bool VisitSearch::repair_by_place(Tour& t, double noise, const StopToken& stop) {
  std::vector<char> listed(in_.k, 0);
  std::vector<WaypointId> places;
  std::vector<ActivityId> acts, best_acts;
  for (;;) {
    if (goal_ok(t)) return true;
    if (stop.stop_requested()) return false;
    const auto ready = [&](ActivityId a) {
      return t.visit_of[a] < 0 &&
             std::all_of(in_.preds[a].begin(), in_.preds[a].end(), [&](ActivityId p) { return t.visit_of[p] >= 0; });
    };
    places.clear();
    for (std::size_t g = 0; g < in_.groups.size(); ++g) {
      if (t.count[g] >= in_.groups[g].need) continue;
      for (ActivityId a : in_.groups[g].members) {
        if (!ready(a)) continue;
        for (WaypointId w : in_.sites[a])
          if (!listed[w]) {
            listed[w] = 1;
            places.push_back(w);
          }
      }
    }
    for (WaypointId w : places) listed[w] = 0;
    // Members waiting on predecessors not yet done: per-activity insertion adds whole chains.
    if (places.empty()) return repair(t, noise, stop);
    std::sort(places.begin(), places.end());

    const std::ptrdiff_t nv = std::ptrdiff_t(t.visits.size());
    bool found = false;
    Cost best_score;
    Insertion best_place;
    for (WaypointId w : places) {
      acts.clear();
      for (std::size_t g = 0; g < in_.groups.size(); ++g) {
        if (t.count[g] >= in_.groups[g].need) continue;
        const std::size_t first = acts.size();
        for (ActivityId a : in_.groups[g].members)
          if (in_.can_do_at(a, w) && ready(a)) acts.push_back(a);
        // The group's cheapest ones here, no more than it lacks.
        std::stable_sort(acts.begin() + std::ptrdiff_t(first), acts.end(), [&](ActivityId x, ActivityId y) {
          return in_.order.less(in_.act_cost(x, w), in_.act_cost(y, w));
        });
        acts.resize(std::min(acts.size(), first + (in_.groups[g].need - t.count[g])));
      }
      std::ptrdiff_t lo = -1;
      Cost sum;
      for (ActivityId a : acts) {
        sum = sum + in_.act_cost(a, w);
        for (ActivityId p : in_.preds[a]) lo = std::max<std::ptrdiff_t>(lo, t.visit_of[p]);
      }
      // Joining a visit already at w costs no travel (never beaten: travel obeys the triangle inequality).
      Insertion here;
      for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(lo, 0); j < nv && !here.feasible; ++j)
        if (t.visits[j].waypoint == w) here = {true, true, std::size_t(j), w, sum};
      for (std::ptrdiff_t i = lo + 1; i <= nv && !here.merge; ++i) {
        const WaypointId prev = at(t, i - 1);
        double dt = hop(prev, w);
        if (i < nv) dt += hop(w, t.visits[i].waypoint) - hop(prev, t.visits[i].waypoint);
        if (!std::isfinite(dt)) continue;
        const Cost delta = sum + Cost{0.0, dt};
        if (!here.feasible || in_.order.less(delta, here.delta)) here = {true, false, std::size_t(i), w, delta};
      }
      if (!here.feasible) continue;
      const double factor = (noise > 0.0 ? 1.0 + noise * rng_.uniform() : 1.0) / double(acts.size());
      const Cost score{here.delta.penalty * factor, here.delta.duration * factor};
      if (!found || in_.order.less(score, best_score)) {
        found = true;
        best_score = score;
        best_place = here;
        best_acts = acts;
      }
    }
    if (!found) return repair(t, noise, stop);
    if (best_place.merge) {
      for (ActivityId a : best_acts) insert_sorted(t.visits[best_place.position].acts, a);
    } else {
      Visit v{best_place.waypoint, {}};
      for (ActivityId a : best_acts) insert_sorted(v.acts, a);
      t.visits.insert(t.visits.begin() + std::ptrdiff_t(best_place.position), std::move(v));
    }
    merge_neighbours(t);
    refresh(t);
  }
}

inline void VisitSearch::improve(Tour& t, const StopToken& stop) {
  drop_unneeded(t);
  for (std::size_t round = 0; round < kMaxImproveRounds; ++round) {
    bool changed = false;
    // Cheap moves first; the costlier ones only when those are exhausted.
    changed |= choose_waypoints(t);
    changed |= two_opt(t);
    changed |= or_opt(t);
    if (stop.stop_requested()) return;
    if (!changed) changed |= relocate_activities(t);
    if (!changed) changed |= merge_visits(t);
    if (stop.stop_requested()) return;
    if (!changed) changed |= swap_members(t);
    changed |= drop_unneeded(t);
    if (!changed || stop.stop_requested()) return;
  }
}

// Remove activities nothing needs: their group has more than enough and nothing done needs them first.
inline bool VisitSearch::drop_unneeded(Tour& t) const {
  bool improved = false;
  for (bool again = true; again;) {
    again = false;
    for (const Visit& v : t.visits) {
      for (ActivityId a : v.acts) {
        const int g = in_.group_of[a];
        if (g >= 0 && t.count[g] <= in_.groups[g].need) continue;
        const bool needed =
            std::any_of(in_.succs[a].begin(), in_.succs[a].end(), [&](ActivityId s) { return t.visit_of[s] >= 0; });
        if (needed) continue;
        const Cost before = t.cost;
        remove_activity(t, a);
        improved |= better(t.cost, before);
        again = true;
        break;
      }
      if (again) break;
    }
  }
  return improved;
}

// Keep the visit order, re-choose every visit's waypoint: a shortest path through layers of
// the waypoints that enable all of each visit's activities.
inline bool VisitSearch::choose_waypoints(Tour& t) const {
  const std::size_t nv = t.visits.size();
  if (nv == 0) return false;
  std::vector<std::vector<WaypointId>> layers(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    const auto& acts = t.visits[i].acts;
    const ActivityId narrow = *std::min_element(acts.begin(), acts.end(), [&](ActivityId x, ActivityId y) {
      return in_.sites[x].size() < in_.sites[y].size();
    });
    auto& layer = layers[i];
    for (WaypointId w : in_.sites[narrow]) {
      if (std::all_of(acts.begin(), acts.end(), [&](ActivityId a) { return in_.can_do_at(a, w); })) layer.push_back(w);
    }
    if (layer.size() > kMaxLayerCandidates) {
      // Keep the current waypoint and those with the smallest detour between the current neighbours.
      const WaypointId prev = at(t, std::ptrdiff_t(i) - 1);
      const bool has_next = i + 1 < nv;
      const WaypointId next = has_next ? t.visits[i + 1].waypoint : 0;
      const WaypointId current = t.visits[i].waypoint;
      const auto detour = [&](WaypointId w) {
        if (w == current) return -1.0;
        return hop(prev, w) + (has_next ? hop(w, next) : 0.0);
      };
      std::nth_element(
          layer.begin(), layer.begin() + std::ptrdiff_t(kMaxLayerCandidates), layer.end(),
          [&](WaypointId x, WaypointId y) { return detour(x) < detour(y) || (detour(x) == detour(y) && x < y); });
      layer.resize(kMaxLayerCandidates);
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<Cost>> cost(nv);
  std::vector<std::vector<std::uint32_t>> parent(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    const auto& layer = layers[i];
    cost[i].assign(layer.size(), Cost{inf, inf});
    parent[i].assign(layer.size(), 0);
    for (std::size_t c = 0; c < layer.size(); ++c) {
      const WaypointId w = layer[c];
      Cost acts;
      for (ActivityId a : t.visits[i].acts) acts = acts + in_.act_cost(a, w);
      if (i == 0) {
        const double d = hop(0, w);
        if (std::isfinite(d)) cost[i][c] = acts + Cost{0.0, d};
        continue;
      }
      for (std::size_t p = 0; p < layers[i - 1].size(); ++p) {
        if (!std::isfinite(cost[i - 1][p].duration)) continue;
        const double d = hop(layers[i - 1][p], w);
        if (!std::isfinite(d)) continue;
        const Cost here = cost[i - 1][p] + acts + Cost{0.0, d};
        if (!std::isfinite(cost[i][c].duration) || in_.order.less(here, cost[i][c])) {
          cost[i][c] = here;
          parent[i][c] = std::uint32_t(p);
        }
      }
    }
  }
  std::size_t end = 0;
  bool any = false;
  for (std::size_t c = 0; c < layers[nv - 1].size(); ++c) {
    if (!std::isfinite(cost[nv - 1][c].duration)) continue;
    if (!any || in_.order.less(cost[nv - 1][c], cost[nv - 1][end])) end = c;
    any = true;
  }
  if (!any || !better(cost[nv - 1][end], t.cost)) return false;
  for (std::size_t i = nv; i-- > 0;) {
    t.visits[i].waypoint = layers[i][end];
    end = parent[i][end];
  }
  merge_neighbours(t);
  refresh(t);
  return true;
}

// Accept `visits` when precedence-feasible and better.
inline bool VisitSearch::try_order(Tour& t, std::vector<Visit> visits) const {
  Tour trial;
  trial.visits = std::move(visits);
  merge_neighbours(trial);
  refresh(trial);
  if (!better(trial.cost, t.cost) || !precedence_ok(trial)) return false;
  t = std::move(trial);
  return true;
}

inline bool VisitSearch::two_opt(Tour& t) const {
  bool improved = false;
  for (bool again = true; again;) {
    again = false;
    const std::size_t nv = t.visits.size();
    // forward[m] / backward[m]: travel along visits 0..m in / against tour direction (works for asymmetric travel).
    std::vector<double> forward(nv, 0.0), backward(nv, 0.0);
    for (std::size_t m = 1; m < nv; ++m) {
      forward[m] = forward[m - 1] + hop(t.visits[m - 1].waypoint, t.visits[m].waypoint);
      backward[m] = backward[m - 1] + hop(t.visits[m].waypoint, t.visits[m - 1].waypoint);
    }
    for (std::size_t i = 0; i < nv && !again; ++i) {
      const WaypointId prev = at(t, std::ptrdiff_t(i) - 1);
      for (std::size_t j = i + 1; j < nv && !again; ++j) {
        const WaypointId wi = t.visits[i].waypoint, wj = t.visits[j].waypoint;
        const bool has_next = j + 1 < nv;
        const WaypointId next = has_next ? t.visits[j + 1].waypoint : 0;
        const double old_cost = hop(prev, wi) + (forward[j] - forward[i]) + (has_next ? hop(wj, next) : 0.0);
        const double new_cost = hop(prev, wj) + (backward[j] - backward[i]) + (has_next ? hop(wi, next) : 0.0);
        if (!(new_cost < old_cost - kImproveRelative * std::max(1.0, t.cost.duration))) continue;
        std::vector<Visit> visits = t.visits;
        std::reverse(visits.begin() + std::ptrdiff_t(i), visits.begin() + std::ptrdiff_t(j) + 1);
        again = try_order(t, std::move(visits));
        improved |= again;
      }
    }
  }
  return improved;
}

inline bool VisitSearch::or_opt(Tour& t) const {
  bool improved = false;
  for (bool again = true; again;) {
    again = false;
    const std::size_t nv = t.visits.size();
    for (std::size_t len = 1; len <= kMaxOrOptLength && !again; ++len) {
      for (std::size_t i = 0; i + len <= nv && !again; ++i) {
        const WaypointId first = t.visits[i].waypoint, last = t.visits[i + len - 1].waypoint;
        const WaypointId prev = at(t, std::ptrdiff_t(i) - 1);
        const bool has_next = i + len < nv;
        const WaypointId next = has_next ? t.visits[i + len].waypoint : 0;
        const double removed = has_next ? hop(prev, next) - hop(prev, first) - hop(last, next) : -hop(prev, first);
        // The rest of the tour without the segment: rest[q]; insert before rest[q] (q == size: at the end).
        std::vector<std::size_t> rest;
        for (std::size_t m = 0; m < nv; ++m)
          if (m < i || m >= i + len) rest.push_back(m);
        for (std::size_t q = 0; q <= rest.size() && !again; ++q) {
          if (q == i) continue;  // where it already is
          const WaypointId a = q == 0 ? WaypointId(0) : t.visits[rest[q - 1]].waypoint;
          const bool has_b = q < rest.size();
          const WaypointId b = has_b ? t.visits[rest[q]].waypoint : 0;
          const double added = hop(a, first) + (has_b ? hop(last, b) - hop(a, b) : 0.0);
          if (!(added + removed < -kImproveRelative * std::max(1.0, t.cost.duration))) continue;
          std::vector<Visit> visits;
          visits.reserve(nv);
          for (std::size_t m = 0; m < q; ++m) visits.push_back(t.visits[rest[m]]);
          for (std::size_t m = i; m < i + len; ++m) visits.push_back(t.visits[m]);
          for (std::size_t m = q; m < rest.size(); ++m) visits.push_back(t.visits[rest[m]]);
          again = try_order(t, std::move(visits));
          improved |= again;
        }
      }
    }
  }
  return improved;
}

// Take one activity out and put it back at its best place (possibly into another visit).
inline bool VisitSearch::relocate_activities(Tour& t) const {
  bool improved = false;
  std::vector<ActivityId> chosen;
  for (const Visit& v : t.visits) chosen.insert(chosen.end(), v.acts.begin(), v.acts.end());
  for (ActivityId a : chosen) {
    Tour trial = t;
    remove_activity(trial, a);
    const Insertion ins = best_insertion(trial, a);
    if (!ins.feasible) continue;
    apply(trial, a, ins);
    if (better(trial.cost, t.cost) && precedence_ok(trial)) {
      t = std::move(trial);
      improved = true;
    }
  }
  return improved;
}

// Within an at-least-k group: replace a chosen member by one not chosen.
inline bool VisitSearch::swap_members(Tour& t) const {
  bool improved = false;
  for (std::size_t g = 0; g < in_.groups.size(); ++g) {
    const auto& members = in_.groups[g].members;
    if (members.size() <= in_.groups[g].need) continue;
    for (ActivityId outgoing : members) {
      if (t.visit_of[outgoing] < 0) continue;
      if (std::any_of(in_.succs[outgoing].begin(), in_.succs[outgoing].end(),
                      [&](ActivityId s) { return t.visit_of[s] >= 0; }))
        continue;
      Tour without = t;
      remove_activity(without, outgoing);
      for (ActivityId incoming : members) {
        if (incoming == outgoing || without.visit_of[incoming] >= 0) continue;
        if (std::any_of(in_.preds[incoming].begin(), in_.preds[incoming].end(),
                        [&](ActivityId p) { return without.visit_of[p] < 0; }))
          continue;
        const Insertion ins = best_insertion(without, incoming);
        if (!ins.feasible || !better(without.cost + ins.delta, t.cost)) continue;
        Tour trial = without;
        apply(trial, incoming, ins);
        if (better(trial.cost, t.cost) && precedence_ok(trial)) {
          t = std::move(trial);
          improved = true;
          break;
        }
      }
      if (improved) break;  // t changed: member states are stale
    }
  }
  return improved;
}

// Two visits whose activities one waypoint enables all together: do them there, once.
inline bool VisitSearch::merge_visits(Tour& t) const {
  const std::size_t nv = t.visits.size();
  if (nv < 2) return false;
  const std::size_t words = (in_.k + 63) / 64;
  std::vector<std::vector<std::uint64_t>> common(nv, std::vector<std::uint64_t>(words, ~std::uint64_t(0)));
  for (std::size_t i = 0; i < nv; ++i)
    for (ActivityId a : t.visits[i].acts)
      for (std::size_t w = 0; w < words; ++w) common[i][w] &= in_.site_bits[a][w];
  // Travel of the tour with visit p moved to waypoint w and visit q deleted, relative to now.
  const auto travel_delta = [&](std::size_t p, WaypointId w, std::size_t q) {
    const auto old_wp = [&](std::ptrdiff_t m) { return at(t, m); };
    const auto new_wp = [&](std::ptrdiff_t m) -> WaypointId {
      if (m < 0) return 0;
      const std::size_t o = std::size_t(m) < q ? std::size_t(m) : std::size_t(m) + 1;
      return o == p ? w : t.visits[o].waypoint;
    };
    std::size_t olds[4] = {p, p + 1, q, q + 1};
    double delta = 0.0;
    std::sort(olds, olds + 4);
    for (std::size_t e = 0; e < 4; ++e) {
      if (olds[e] >= nv || (e > 0 && olds[e] == olds[e - 1])) continue;
      delta -= hop(old_wp(std::ptrdiff_t(olds[e]) - 1), old_wp(std::ptrdiff_t(olds[e])));
    }
    const std::size_t np = p < q ? p : p - 1;
    std::size_t news[3] = {np, np + 1, q};
    std::sort(news, news + 3);
    for (std::size_t e = 0; e < 3; ++e) {
      if (news[e] >= nv - 1 || (e > 0 && news[e] == news[e - 1])) continue;
      delta += hop(new_wp(std::ptrdiff_t(news[e]) - 1), new_wp(std::ptrdiff_t(news[e])));
    }
    return delta;
  };
  for (std::size_t i = 0; i < nv; ++i) {
    for (std::size_t j = i + 1; j < nv; ++j) {
      Cost old_acts;
      for (std::size_t m : {i, j})
        for (ActivityId a : t.visits[m].acts) old_acts = old_acts + in_.act_cost(a, t.visits[m].waypoint);
      for (std::size_t word = 0; word < words; ++word) {
        for (std::uint64_t bits = common[i][word] & common[j][word]; bits; bits &= bits - 1) {
          const WaypointId w = WaypointId(word * 64 + std::size_t(std::countr_zero(bits)));
          Cost new_acts;
          for (std::size_t m : {i, j})
            for (ActivityId a : t.visits[m].acts) new_acts = new_acts + in_.act_cost(a, w);
          for (const auto& [keep, drop] : {std::pair{i, j}, std::pair{j, i}}) {
            const double dt = travel_delta(keep, w, drop);
            if (!std::isfinite(dt)) continue;
            const Cost after = t.cost + (new_acts - old_acts) + Cost{0.0, dt};
            if (!better(after, t.cost)) continue;
            std::vector<Visit> visits = t.visits;
            visits[keep].waypoint = w;
            for (ActivityId a : visits[drop].acts) insert_sorted(visits[keep].acts, a);
            visits.erase(visits.begin() + std::ptrdiff_t(drop));
            if (try_order(t, std::move(visits))) return true;
          }
        }
      }
    }
  }
  return false;
}

inline void VisitSearch::remove_with_successors(Tour& t, ActivityId a) const {
  std::vector<ActivityId> stack{a}, doomed;
  std::vector<char> seen(in_.n, 0);
  while (!stack.empty()) {
    const ActivityId b = stack.back();
    stack.pop_back();
    if (seen[b] || t.visit_of[b] < 0) continue;
    seen[b] = 1;
    doomed.push_back(b);
    for (ActivityId s : in_.succs[b]) stack.push_back(s);
  }
  for (ActivityId b : doomed) remove_activity(t, b);
}

inline void VisitSearch::destroy(Tour& t) {
  std::vector<ActivityId> chosen;
  for (const Visit& v : t.visits) chosen.insert(chosen.end(), v.acts.begin(), v.acts.end());
  if (chosen.empty()) return;
  const std::size_t cap = std::max(kMinRemove, std::size_t(std::ceil(kMaxRemoveFraction * double(chosen.size()))));
  const std::size_t count = 1 + std::size_t(rng_.below(std::min(cap, chosen.size())));
  std::vector<ActivityId> doomed;
  switch (rng_.below(4)) {
    case 0: {  // random activities
      for (std::size_t i = 0; i < count; ++i) {
        const std::size_t j = i + std::size_t(rng_.below(chosen.size() - i));
        std::swap(chosen[i], chosen[j]);
        doomed.push_back(chosen[i]);
      }
      break;
    }
    case 1: {  // activities done near a random one
      const WaypointId centre = t.visits[t.visit_of[chosen[rng_.below(chosen.size())]]].waypoint;
      std::vector<std::pair<double, ActivityId>> near;
      for (ActivityId a : chosen) {
        const WaypointId w = t.visits[t.visit_of[a]].waypoint;
        near.push_back({hop(centre, w) + hop(w, centre), a});
      }
      std::sort(near.begin(), near.end());
      for (std::size_t i = 0; i < count; ++i) doomed.push_back(near[i].second);
      break;
    }
    case 2: {  // a run of consecutive visits
      const std::size_t nv = t.visits.size();
      std::size_t start = std::size_t(rng_.below(nv));
      for (std::size_t i = start; i < nv && doomed.size() < count; ++i)
        doomed.insert(doomed.end(), t.visits[i].acts.begin(), t.visits[i].acts.end());
      break;
    }
    default: {  // one group's choice, to be made afresh
      const std::size_t g = std::size_t(rng_.below(std::max<std::size_t>(1, in_.groups.size())));
      if (g < in_.groups.size())
        for (ActivityId a : in_.groups[g].members)
          if (t.visit_of[a] >= 0 && doomed.size() < count + 1) doomed.push_back(a);
      break;
    }
  }
  for (ActivityId a : doomed) remove_with_successors(t, a);
}

inline bool VisitSearch::construct(const StopToken& stop) {
  // Both greedy rules; keep the better tour.
  for (const bool by_place : {false, true}) {
    Tour t;
    refresh(t);
    if (!(by_place ? repair_by_place(t, 0.0, stop) : repair(t, 0.0, stop))) continue;
    improve(t, stop);
    if (!goal_ok(t) || !precedence_ok(t)) continue;
    if (!has_best_ || better(t.cost, best_.cost)) {
      best_ = std::move(t);
      has_best_ = true;
    }
  }
  return has_best_;
}

inline void VisitSearch::search(const StopToken& stop, std::uint64_t stagnation, std::uint64_t max_iterations) {
  if (!has_best_) return;
  Tour current = best_;
  std::uint64_t since_best = 0;
  while (!stop.stop_requested()) {
    if (stagnation > 0 && since_best >= stagnation) break;
    if (max_iterations > 0 && iterations_ >= max_iterations) break;
    ++iterations_;
    ++since_best;
    Tour trial = current;
    destroy(trial);
    const double noise = kMaxNoise * rng_.uniform();
    const bool repaired = rng_.below(2) == 0 ? repair(trial, noise, stop) : repair_by_place(trial, noise, stop);
    if (!repaired) continue;
    improve(trial, stop);
    if (!goal_ok(trial) || !precedence_ok(trial)) continue;
    if (better(trial.cost, best_.cost)) {
      best_ = trial;
      since_best = 0;
    }
    const bool close_to_best =
        (!in_.order.by_penalty() ||
         trial.cost.penalty <= best_.cost.penalty + penalty_slack(trial.cost.penalty, best_.cost.penalty)) &&
        trial.cost.duration <= best_.cost.duration * (1.0 + kAcceptDeviation);
    if (better(trial.cost, current.cost) || close_to_best) current = std::move(trial);
    if (since_best > 0 && since_best % kRestartAfter == 0) current = best_;
  }
}

inline Sequence VisitSearch::best_sequence() const {
  Sequence out;
  for (const Visit& v : best_.visits)
    for (ActivityId a : v.acts) out.push_back({a, v.waypoint});
  return out;
}

}  // namespace taws::embedded
