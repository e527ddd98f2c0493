#pragma once
// Private to EmbeddedPlanner.cpp: the model preprocessed for search — which
// activities can be done at all, which matter for the goal, where each can be
// done, precedence in both directions, and the lexicographic cost order.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "taws/task/TaskModel.h"

namespace taws::embedded {

inline constexpr float kInf = std::numeric_limits<float>::infinity();
// SPEC §7: penalties compare with this relative tolerance, ties by duration.
inline constexpr double kPenaltyRelativeTolerance = 1e-9;
// How many unreachable members an unsolvable message lists before "...".
inline constexpr std::size_t kReasonsListed = 3;

struct Cost {
  double penalty = 0.0;
  double duration = 0.0;
};

inline Cost operator+(Cost a, Cost b) {
  return {a.penalty + b.penalty, a.duration + b.duration};
}
inline Cost operator-(Cost a, Cost b) {
  return {a.penalty - b.penalty, a.duration - b.duration};
}

// Infinite operands (an unset bound) do not widen the tolerance.
inline double penalty_slack(double a, double b) {
  double scale = 1.0;
  if (std::isfinite(a)) scale = std::max(scale, std::abs(a));
  if (std::isfinite(b)) scale = std::max(scale, std::abs(b));
  return kPenaltyRelativeTolerance * scale;
}

// The objective's order: duration only, or penalty first (with tolerance) then duration.
class CostOrder {
 public:
  explicit CostOrder(Objective objective) : by_penalty_(objective == Objective::penalty_then_duration) {}
  bool by_penalty() const { return by_penalty_; }
  bool less(const Cost& a, const Cost& b) const {
    if (by_penalty_) {
      const double slack = penalty_slack(a.penalty, b.penalty);
      if (a.penalty < b.penalty - slack) return true;
      if (a.penalty > b.penalty + slack) return false;
    }
    return a.duration < b.duration;
  }
  // True when a plan costing at least `lower` can never beat `bound`.
  bool cannot_beat(const Cost& lower, const Cost& bound) const {
    if (by_penalty_) {
      const double slack = penalty_slack(lower.penalty, bound.penalty);
      if (lower.penalty > bound.penalty + slack) return true;
      if (lower.penalty < bound.penalty - slack) return false;
    }
    return lower.duration >= bound.duration;
  }

 private:
  bool by_penalty_;
};

// A plan as the searches see it: do `activity` at `waypoint`, in order, travelling between.
struct Step {
  ActivityId activity;
  WaypointId waypoint;
};
using Sequence = std::vector<Step>;

struct Group {
  std::size_t index = 0;            // in model.goal
  std::vector<ActivityId> members;  // doable members only
  std::uint32_t need = 0;           // at_least (> 0)
};

struct Instance {
  explicit Instance(const TaskModel& m) : model(m), order(m.objective) {}

  const TaskModel& model;
  CostOrder order;
  std::size_t k = 0;  // waypoints
  std::size_t n = 0;  // activities
  std::vector<char> doable;
  std::vector<std::string> why_not;  // per activity, when not doable
  std::vector<ActivityId> relevant;  // goal members with need > 0 plus their predecessor closure, ascending
  std::vector<char> is_relevant;
  // Per activity: the waypoints it can be done from (enabled, may_dwell, reachable from 0), ascending.
  std::vector<std::vector<WaypointId>> sites;
  std::vector<std::vector<std::uint64_t>> site_bits;  // the same as bitsets over waypoints (relevant only)
  std::vector<std::vector<ActivityId>> preds, succs;  // direct precedence, deduplicated
  std::vector<int> topo_rank;                         // relevant activities in a precedence-respecting order
  std::vector<Group> groups;                          // groups with need > 0
  std::vector<int> group_of;                          // index into groups, or -1

  float travel(WaypointId a, WaypointId b) const { return model.travel[std::size_t(a) * k + b]; }
  double duration(ActivityId a) const { return model.activities[a].duration; }
  double rate(WaypointId w) const { return model.penalty_rate[w]; }
  Cost act_cost(ActivityId a, WaypointId w) const { return {duration(a) * rate(w), duration(a)}; }
  bool can_do_at(ActivityId a, WaypointId w) const { return (site_bits[a][w >> 6] >> (w & 63)) & 1u; }
  std::string label(ActivityId a) const {
    const TaskActivity& act = model.activities[a];
    return "'" + (act.name.empty() ? (act.id.empty() ? "#" + std::to_string(a) : act.id) : act.name) + "'";
  }

  // Fills everything; returns an empty string when a plan exists, else why not (naming the group).
  std::string analyse();

 private:
  // The stages of analyse(), in order.
  void link_precedence();
  void find_doable();
  std::string build_groups();
  void find_relevant();
  void rank_relevant();
  void fill_site_bits();

  bool on_cycle(ActivityId start) const;
};

inline bool Instance::on_cycle(ActivityId start) const {
  // Depth-first over undoable predecessors: does `start` reach itself?
  std::vector<char> seen(n, 0);
  std::vector<ActivityId> stack(preds[start].begin(), preds[start].end());
  while (!stack.empty()) {
    const ActivityId a = stack.back();
    stack.pop_back();
    if (a == start) return true;
    if (seen[a] || doable[a]) continue;
    seen[a] = 1;
    stack.insert(stack.end(), preds[a].begin(), preds[a].end());
  }
  return false;
}

inline std::string Instance::analyse() {
  k = model.waypoint_count();
  n = model.activities.size();
  link_precedence();
  find_doable();
  if (std::string why = build_groups(); !why.empty()) return why;
  find_relevant();
  rank_relevant();
  fill_site_bits();
  return {};
}

inline void Instance::link_precedence() {
  preds.assign(n, {});
  succs.assign(n, {});
  for (const Precedence& p : model.precedence) {
    preds[p.after].push_back(p.before);
    succs[p.before].push_back(p.after);
  }
  for (auto* lists : {&preds, &succs})
    for (auto& list : *lists) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
}

inline void Instance::find_doable() {
  // Where each activity can be done; the base condition of doability.
  sites.assign(n, {});
  std::vector<char> enabled_somewhere(n, 0), enabled_at_dwell(n, 0);
  for (WaypointId w = 0; w < k; ++w) {
    const bool reachable = std::isfinite(travel(0, w));
    for (ActivityId a : model.enabled[w]) {
      enabled_somewhere[a] = 1;
      if (!model.may_dwell[w]) continue;
      enabled_at_dwell[a] = 1;
      if (reachable) sites[a].push_back(w);
    }
  }
  // Doable = has a site and every predecessor is doable; grown from nothing so that
  // cycles never qualify.
  doable.assign(n, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (ActivityId a = 0; a < n; ++a) {
      if (doable[a] || sites[a].empty()) continue;
      if (std::all_of(preds[a].begin(), preds[a].end(), [&](ActivityId b) { return doable[b] != 0; })) {
        doable[a] = 1;
        changed = true;
      }
    }
  }
  why_not.assign(n, {});
  for (ActivityId a = 0; a < n; ++a) {
    if (doable[a]) continue;
    if (!enabled_somewhere[a]) {
      why_not[a] = "enabled at no waypoint";
    } else if (!enabled_at_dwell[a]) {
      why_not[a] = "enabled only at waypoints where the robot may not stop";
    } else if (sites[a].empty()) {
      why_not[a] = "enabled only at waypoints unreachable from the start";
    } else if (on_cycle(a)) {
      why_not[a] = "on a precedence cycle";
    } else {
      for (ActivityId b : preds[a])
        if (!doable[b]) {
          why_not[a] = "needs " + label(b) + " first, which cannot be done";
          break;
        }
    }
  }
}

// The goal groups that need something, over their doable members; why not when one cannot be met.
inline std::string Instance::build_groups() {
  group_of.assign(n, -1);
  groups.clear();
  for (std::size_t g = 0; g < model.goal.size(); ++g) {
    const RequirementGroup& goal = model.goal[g];
    if (goal.at_least == 0) continue;
    Group group;
    group.index = g;
    group.need = goal.at_least;
    std::vector<std::string> reasons;
    for (ActivityId a : goal.activities) {
      if (doable[a]) {
        group.members.push_back(a);
      } else if (reasons.size() < kReasonsListed) {
        reasons.push_back(label(a) + " " + why_not[a]);
      }
    }
    if (group.members.size() < group.need) {
      std::string message = "goal group '" + goal.name + "' needs " + std::to_string(group.need) +
                            " activities but only " + std::to_string(group.members.size()) + " can be done";
      for (std::size_t i = 0; i < reasons.size(); ++i) message += (i == 0 ? ": " : "; ") + reasons[i];
      if (goal.activities.size() - group.members.size() > reasons.size()) message += "; ...";
      return message;
    }
    std::sort(group.members.begin(), group.members.end());
    for (ActivityId a : group.members) group_of[a] = int(groups.size());
    groups.push_back(std::move(group));
  }
  return {};
}

// Relevant: what the goal can use, plus everything those need first.
inline void Instance::find_relevant() {
  is_relevant.assign(n, 0);
  std::vector<ActivityId> stack;
  for (const Group& g : groups)
    for (ActivityId a : g.members) stack.push_back(a);
  while (!stack.empty()) {
    const ActivityId a = stack.back();
    stack.pop_back();
    if (is_relevant[a]) continue;
    is_relevant[a] = 1;
    for (ActivityId b : preds[a]) stack.push_back(b);
  }
  relevant.clear();
  for (ActivityId a = 0; a < n; ++a)
    if (is_relevant[a]) relevant.push_back(a);
}

// Kahn's order over the relevant activities (all acyclic: they are doable).
inline void Instance::rank_relevant() {
  topo_rank.assign(n, -1);
  std::vector<std::size_t> waiting(n, 0);
  std::vector<ActivityId> ready;
  for (ActivityId a : relevant) {
    waiting[a] = preds[a].size();
    if (waiting[a] == 0) ready.push_back(a);
  }
  for (int rank = 0; !ready.empty(); ++rank) {
    const auto it = std::min_element(ready.begin(), ready.end());  // smallest id first: deterministic
    const ActivityId a = *it;
    ready.erase(it);
    topo_rank[a] = rank;
    for (ActivityId s : succs[a])
      if (is_relevant[s] && --waiting[s] == 0) ready.push_back(s);
  }
}

inline void Instance::fill_site_bits() {
  const std::size_t words = (k + 63) / 64;
  site_bits.assign(n, {});
  for (ActivityId a : relevant) {
    site_bits[a].assign(words, 0);
    for (WaypointId w : sites[a]) site_bits[a][w >> 6] |= std::uint64_t(1) << (w & 63);
  }
}

}  // namespace taws::embedded
