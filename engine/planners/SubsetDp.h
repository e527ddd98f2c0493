#pragma once
// Private to EmbeddedPlanner.cpp: the exact search. f[S][u] = best cost after
// doing exactly the relevant activities S with the robot at u (where it did the
// last one). Subsets go in increasing numeric order, so every S is final before
// it is expanded. From S the cost of arriving anywhere is one min-plus
// vector-matrix product over the candidate waypoints (travel adds no penalty,
// so only rows of the least penalty matter); then "do a at u" moves to S + a.
// Several activities at one waypoint are consecutive transitions with no travel.
// Only the start and waypoints enabling a relevant activity are candidates.
// States that cannot beat the best plan known (the heuristic's, then the best
// goal state) even with the activity time still needed are pruned.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <vector>

#include "planners/EmbeddedInstance.h"
#include "taws/core/StopToken.h"
#include "taws/core/Stopwatch.h"
#include "taws/kernels/MinPlus.h"

namespace taws::embedded {

struct DpResult {
  bool finished = false;  // false: the deadline stopped it
  bool found = false;     // a plan better than the bound (any plan, without a bound)
  Sequence sequence;
  std::uint64_t expanded = 0;  // (S, u) states expanded
};

class SubsetDp {
 public:
  // Beyond this many relevant activities the subset table cannot be indexed (and would never fit).
  static constexpr std::size_t kMaxActivities = 30;

  explicit SubsetDp(const Instance& instance);
  // 2^R x candidate waypoints, saturating.
  std::uint64_t states() const;
  // `bound`: a known plan's cost; only strictly better plans are searched for.
  DpResult run(const Cost* bound, const StopToken& stop);

 private:
  // Check the clock after about this much min-plus work (cells), or this many subsets.
  static constexpr std::uint64_t kWorkPerClockCheck = std::uint64_t(1) << 18;
  static constexpr std::uint32_t kSubsetsPerClockCheck = 64;
  static constexpr std::size_t kMaxReachClasses = 64;

  void prepare();
  Cost lower_bound(std::uint32_t subset) const;
  bool goal_reached(std::uint32_t subset) const;
  void arrive(const float* dur, const double* pen, std::vector<std::uint32_t>& rows, float* y, double* y_pen, float* x,
              float* scratch, std::vector<char>& class_used) const;
  // f[S][u]: duration, last activity, penalty (penalty objective only), per subset whether initialised.
  struct Table {
    std::unique_ptr<float[]> dur;
    std::unique_ptr<std::uint8_t[]> act;
    std::unique_ptr<double[]> pen;
    std::vector<char> touched;
  };
  void touch(Table& table, std::uint32_t subset) const {
    if (table.touched[subset]) return;
    table.touched[subset] = 1;
    std::fill_n(table.dur.get() + std::size_t(subset) * n_, n_, kInf);
  }
  std::uint32_t previous_waypoint(std::uint32_t subset, std::uint32_t u, const Table& table) const;
  // The stages of run(): the table with only the start set, one subset's expansion, the walk back.
  Table make_table(std::uint32_t subsets) const;
  void expand(Table& table, std::uint32_t s, const std::vector<std::uint32_t>& ready, const float* y,
              const double* y_pen, const Cost& best) const;
  Sequence walk_back(const Table& table, std::uint32_t subset, std::uint32_t u) const;

  const Instance& in_;
  std::size_t r_ = 0;                              // relevant activities
  std::size_t n_ = 0;                              // candidate waypoints; index 0 is the start
  std::vector<WaypointId> wp_;                     // candidate -> model waypoint
  std::vector<float> travel_;                      // n x n among candidates
  std::vector<std::vector<std::uint32_t>> sites_;  // per activity index: candidate indices
  std::vector<std::uint32_t> pred_mask_;
  std::vector<float> dur_f_;
  std::vector<double> dur_;
  std::vector<std::uint32_t> group_mask_, need_;
  std::vector<std::vector<std::uint32_t>> by_duration_, by_penalty_;  // group members, cheapest first
  std::vector<double> min_penalty_;                                   // per activity index, over its sites
  std::vector<std::uint32_t> reach_class_;  // candidates with the same set of reachable candidates
  std::size_t classes_ = 1;                 // with penalties only; else one
};

inline SubsetDp::SubsetDp(const Instance& in) : in_(in) {
  r_ = in.relevant.size();
  if (r_ > kMaxActivities) return;
  std::vector<int> index_of(in.n, -1);
  for (std::size_t i = 0; i < r_; ++i) index_of[in.relevant[i]] = int(i);

  std::vector<char> candidate(in.k, 0);
  for (ActivityId a : in.relevant)
    for (WaypointId w : in.sites[a]) candidate[w] = 1;
  wp_.push_back(0);
  for (WaypointId w = 1; w < in.k; ++w)
    if (candidate[w]) wp_.push_back(w);
  n_ = wp_.size();
  std::vector<std::uint32_t> compact(in.k, 0);
  for (std::size_t c = 0; c < n_; ++c) compact[wp_[c]] = std::uint32_t(c);

  sites_.resize(r_);
  pred_mask_.assign(r_, 0);
  dur_f_.resize(r_);
  dur_.resize(r_);
  min_penalty_.assign(r_, 0.0);
  for (std::size_t i = 0; i < r_; ++i) {
    const ActivityId a = in.relevant[i];
    for (WaypointId w : in.sites[a]) sites_[i].push_back(compact[w]);
    for (ActivityId b : in.preds[a]) pred_mask_[i] |= std::uint32_t(1) << index_of[b];
    dur_[i] = in.duration(a);
    dur_f_[i] = float(dur_[i]);
    double least = std::numeric_limits<double>::infinity();
    for (WaypointId w : in.sites[a]) least = std::min(least, in.act_cost(a, w).penalty);
    min_penalty_[i] = least;
  }
  for (const Group& g : in.groups) {
    std::uint32_t mask = 0;
    std::vector<std::uint32_t> members;
    for (ActivityId a : g.members) {
      mask |= std::uint32_t(1) << index_of[a];
      members.push_back(std::uint32_t(index_of[a]));
    }
    group_mask_.push_back(mask);
    need_.push_back(g.need);
    auto by_d = members, by_p = members;
    std::stable_sort(by_d.begin(), by_d.end(), [&](auto x, auto y) { return dur_[x] < dur_[y]; });
    std::stable_sort(by_p.begin(), by_p.end(), [&](auto x, auto y) { return min_penalty_[x] < min_penalty_[y]; });
    by_duration_.push_back(std::move(by_d));
    by_penalty_.push_back(std::move(by_p));
  }
}

// The candidates' travel matrix and reachability classes: built only when the search runs.
inline void SubsetDp::prepare() {
  travel_.resize(n_ * n_);
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = 0; j < n_; ++j) travel_[i * n_ + j] = in_.travel(wp_[i], wp_[j]);
  // Rows with the same reachability pattern reach the same columns: once the
  // cheapest-penalty row of a class has been used, its class-mates add nothing.
  // Past kMaxReachClasses patterns every further row is a class of its own (correct, slower).
  reach_class_.assign(n_, 0);
  classes_ = 1;
  if (!in_.order.by_penalty()) return;
  classes_ = 0;
  std::vector<std::uint32_t> representative;
  for (std::size_t i = 0; i < n_; ++i) {
    std::uint32_t cls = std::uint32_t(classes_);
    for (std::uint32_t c = 0; c < representative.size(); ++c) {
      const std::size_t j = representative[c];
      bool same = true;
      for (std::size_t t = 0; t < n_ && same; ++t) same = (travel_[i * n_ + t] < kInf) == (travel_[j * n_ + t] < kInf);
      if (same) {
        cls = c;
        break;
      }
    }
    if (cls == classes_) {
      if (representative.size() < kMaxReachClasses) representative.push_back(std::uint32_t(i));
      ++classes_;
    }
    reach_class_[i] = cls;
  }
}

inline std::uint64_t SubsetDp::states() const {
  if (r_ > kMaxActivities) return std::numeric_limits<std::uint64_t>::max();
  return (std::uint64_t(1) << r_) * std::uint64_t(n_);
}

inline bool SubsetDp::goal_reached(std::uint32_t subset) const {
  for (std::size_t g = 0; g < group_mask_.size(); ++g)
    if (std::uint32_t(std::popcount(subset & group_mask_[g])) < need_[g]) return false;
  return true;
}

// Activity time (and penalty) still needed: per group, its cheapest missing members. Ignores travel.
inline Cost SubsetDp::lower_bound(std::uint32_t subset) const {
  Cost lb;
  for (std::size_t g = 0; g < group_mask_.size(); ++g) {
    const std::uint32_t have = std::uint32_t(std::popcount(subset & group_mask_[g]));
    if (have >= need_[g]) continue;
    std::uint32_t missing = need_[g] - have;
    for (std::uint32_t i : by_duration_[g]) {
      if ((subset >> i) & 1u) continue;
      lb.duration += dur_[i];
      if (--missing == 0) break;
    }
    if (!in_.order.by_penalty()) continue;
    missing = need_[g] - have;
    for (std::uint32_t i : by_penalty_[g]) {
      if ((subset >> i) & 1u) continue;
      lb.penalty += min_penalty_[i];
      if (--missing == 0) break;
    }
  }
  return lb;
}

// y[u] = best arrival at every candidate u from the states of `subset` (rows: its finite ones).
inline void SubsetDp::arrive(const float* dur, const double* pen, std::vector<std::uint32_t>& rows, float* y,
                             double* y_pen, float* x, float* scratch, std::vector<char>& class_used) const {
  std::fill(y, y + n_, kInf);
  if (!in_.order.by_penalty()) {
    kernels::minplus_vector(y, dur, travel_.data(), n_, n_, n_);
    return;
  }
  // Least penalty first: rows in penalty order, one min-plus product per penalty level
  // (within tolerance) that brings a reachability class not seen yet.
  std::sort(rows.begin(), rows.end(),
            [&](std::uint32_t a, std::uint32_t b) { return pen[a] < pen[b] || (pen[a] == pen[b] && a < b); });
  std::size_t used = 0;
  std::vector<std::uint32_t> marked;
  for (std::size_t i = 0; i < rows.size() && used < classes_;) {
    const double level = pen[rows[i]];
    const double limit = level + penalty_slack(level, level);
    bool any = false;
    std::size_t j = i;
    for (; j < rows.size() && pen[rows[j]] <= limit; ++j) {
      const std::uint32_t v = rows[j];
      if (class_used[reach_class_[v]]) continue;
      x[v] = dur[v];
      any = true;
    }
    if (any) {
      std::fill(scratch, scratch + n_, kInf);
      kernels::minplus_vector(scratch, x, travel_.data(), n_, n_, n_);
      for (std::size_t u = 0; u < n_; ++u)
        if (y[u] == kInf && scratch[u] < kInf) {
          y[u] = scratch[u];
          y_pen[u] = level;
        }
      for (std::size_t t = i; t < j; ++t) {
        const std::uint32_t v = rows[t];
        x[v] = kInf;
        if (!class_used[reach_class_[v]]) {
          class_used[reach_class_[v]] = 1;
          marked.push_back(reach_class_[v]);
          ++used;
        }
      }
    }
    i = j;
  }
  for (std::uint32_t c : marked) class_used[c] = 0;
}

// Where the robot came from before doing the last activity of `subset` at u (the DP's own choice rule).
inline std::uint32_t SubsetDp::previous_waypoint(std::uint32_t subset, std::uint32_t u, const Table& table) const {
  const std::size_t base = std::size_t(subset) * n_;
  const float* fd = table.dur.get();
  const double* fp = table.pen.get();
  double least = std::numeric_limits<double>::infinity();
  if (in_.order.by_penalty())
    for (std::size_t v = 0; v < n_; ++v)
      if (fd[base + v] < kInf && travel_[v * n_ + u] < kInf) least = std::min(least, fp[base + v]);
  std::uint32_t best = 0;
  float best_dur = kInf;
  for (std::size_t v = 0; v < n_; ++v) {
    if (fd[base + v] == kInf || travel_[v * n_ + u] == kInf) continue;
    if (in_.order.by_penalty() && fp[base + v] > least + penalty_slack(least, least)) continue;
    const float d = fd[base + v] + travel_[v * n_ + u];
    if (d < best_dur) {
      best_dur = d;
      best = std::uint32_t(v);
    }
  }
  return best;
}

// Rows are initialised on first write: untouched memory costs neither time nor
// resident pages, so the deadline holds even for tables of hundreds of megabytes.
// Only cells with a finite duration are ever read in act and pen.
inline SubsetDp::Table SubsetDp::make_table(std::uint32_t subsets) const {
  const bool by_penalty = in_.order.by_penalty();
  const std::size_t cells = std::size_t(subsets) * n_;
  Table table;
  table.dur.reset(new float[cells]);
  table.act.reset(new std::uint8_t[cells]);
  if (by_penalty) table.pen.reset(new double[cells]);
  table.touched.assign(subsets, 0);
  touch(table, 0);
  table.dur[0] = 0.0f;  // nothing done, robot at the start
  if (by_penalty) table.pen[0] = 0.0;
  return table;
}

// From subset s, with y[u] (and y_pen[u]) the best arrival at each candidate:
// "do a at u" for each ready activity a, into the states of s + a.
inline void SubsetDp::expand(Table& table, std::uint32_t s, const std::vector<std::uint32_t>& ready, const float* y,
                             const double* y_pen, const Cost& best) const {
  const bool by_penalty = in_.order.by_penalty();
  for (std::uint32_t i : ready) {
    const std::uint32_t next = s | (std::uint32_t(1) << i);
    touch(table, next);
    float* next_dur = table.dur.get() + std::size_t(next) * n_;
    double* next_pen = by_penalty ? table.pen.get() + std::size_t(next) * n_ : nullptr;
    std::uint8_t* next_act = table.act.get() + std::size_t(next) * n_;
    const ActivityId a = in_.relevant[i];
    for (std::uint32_t u : sites_[i]) {
      if (y[u] == kInf) continue;
      const float d = y[u] + dur_f_[i];
      if (!by_penalty) {
        if (d < next_dur[u] && double(d) < best.duration) {
          next_dur[u] = d;
          next_act[u] = std::uint8_t(i);
        }
        continue;
      }
      const Cost candidate{y_pen[u] + in_.act_cost(a, wp_[u]).penalty, double(d)};
      if (in_.order.cannot_beat(candidate, best)) continue;
      if (next_dur[u] == kInf || in_.order.less(candidate, Cost{next_pen[u], double(next_dur[u])})) {
        next_dur[u] = d;
        next_pen[u] = candidate.penalty;
        next_act[u] = std::uint8_t(i);
      }
    }
  }
}

// Walk back from the best goal state: the last activity is stored, the previous waypoint is recomputed.
inline Sequence SubsetDp::walk_back(const Table& table, std::uint32_t subset, std::uint32_t u) const {
  Sequence sequence;
  std::uint32_t s = subset;
  while (s != 0) {
    const std::uint8_t i = table.act[std::size_t(s) * n_ + u];
    sequence.push_back({in_.relevant[i], wp_[u]});
    s &= ~(std::uint32_t(1) << i);
    u = previous_waypoint(s, u, table);
  }
  std::reverse(sequence.begin(), sequence.end());
  return sequence;
}

inline DpResult SubsetDp::run(const Cost* bound, const StopToken& stop) {
  DpResult result;
  if (r_ > kMaxActivities) return result;
  prepare();
  const bool by_penalty = in_.order.by_penalty();
  const std::uint32_t subsets = std::uint32_t(1) << r_;
  Table table = make_table(subsets);

  const double inf = std::numeric_limits<double>::infinity();
  Cost best = bound ? *bound : Cost{inf, inf};
  std::uint32_t best_subset = 0, best_u = 0;
  std::vector<float> y(n_), x(n_, kInf), scratch(n_);
  std::vector<double> y_pen(n_, 0.0);
  std::vector<char> class_used(classes_, 0);
  std::vector<std::uint32_t> rows, ready;
  rows.reserve(n_);
  std::uint64_t work = 0;

  for (std::uint32_t s = 0; s < subsets; ++s) {
    if (work >= kWorkPerClockCheck || s % kSubsetsPerClockCheck == 0) {
      work = 0;
      if (stop.stop_requested()) return result;
    }
    if (!table.touched[s]) continue;  // unreachable subset
    float* dur = table.dur.get() + std::size_t(s) * n_;
    double* pen = by_penalty ? table.pen.get() + std::size_t(s) * n_ : nullptr;
    const Cost lb = lower_bound(s);
    rows.clear();
    for (std::uint32_t v = 0; v < n_; ++v) {
      if (dur[v] == kInf) continue;
      const Cost here{pen ? pen[v] : 0.0, double(dur[v])};
      if (in_.order.cannot_beat(here + lb, best)) {
        dur[v] = kInf;  // pruned: never expanded, never a parent
        continue;
      }
      rows.push_back(v);
    }
    if (rows.empty()) continue;
    result.expanded += rows.size();

    if (goal_reached(s)) {
      // Doing more only costs more: record and do not expand.
      for (std::uint32_t v : rows) {
        const Cost here{pen ? pen[v] : 0.0, double(dur[v])};
        if (in_.order.less(here, best)) {
          best = here;
          best_subset = s;
          best_u = v;
          result.found = true;
        }
      }
      continue;
    }
    ready.clear();
    for (std::uint32_t i = 0; i < r_; ++i)
      if (!((s >> i) & 1u) && (pred_mask_[i] & ~s) == 0) ready.push_back(i);
    if (ready.empty()) continue;

    arrive(dur, pen, rows, y.data(), y_pen.data(), x.data(), scratch.data(), class_used);
    work += std::uint64_t(rows.size()) * n_ + n_;
    expand(table, s, ready, y.data(), y_pen.data(), best);
  }

  result.finished = true;
  if (!result.found) return result;
  result.sequence = walk_back(table, best_subset, best_u);
  return result;
}

}  // namespace taws::embedded
