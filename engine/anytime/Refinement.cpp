#include "taws/anytime/Refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "taws/core/Random.h"
#include "taws/plugins/RoadmapScores.h"
#include "taws/roadmap/NearestNeighbors.h"

namespace taws {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Changes smaller than this (seconds, or penalty units) are not improvements.
constexpr double kTolerance = 1e-9;
// Sweeps over the stops at one radius while they keep improving.
constexpr int kSweepsPerRadius = 3;
// Corner-cutting passes over a leg, and the smallest fraction of a segment cut off.
constexpr int kCornerPasses = 4;
constexpr double kSmallestCut = 1.0 / 64.0;
// Salt of the refinement's random stream (independent of the sampler's).
constexpr std::uint64_t kRefineSalt = 0x726566696e65ULL;  // "refine"

struct Anchor {
  NodeId node;
  double metres;
};

// A stop of the plan: where it is, the roadmap nodes a leg may enter or leave
// it by, and what staying there costs.
struct Stop {
  std::vector<double> config;
  std::vector<Anchor> anchors;
  std::vector<ActivityId> activities;  // done here (model ids: indices into task().relevant)
  double dwell = 0.0;                  // seconds spent on them
  double rate = 0.0;                   // penalty per second spent here
};

// A leg: its length and its configurations, both ends included (consecutive
// ones joined by valid straight motions).
struct Leg {
  double metres = kInf;
  std::vector<double> points;
};

class Refiner {
 public:
  Refiner(const TaskSpace& ws, const RefineOptions& o)
      : ws_(ws), o_(o), dim_(ws.roadmap().dimension()), index_(dim_, ws.roadmap().coords(), o.anchors) {}

  std::size_t dim() const { return dim_; }

  std::vector<Anchor> anchors_of(const double* q, std::optional<NodeId> self) const {
    std::vector<Anchor> out;
    if (self) out.push_back({*self, 0.0});
    std::vector<NodeId> near;
    index_.nearest(q, o_.anchors, near);
    std::vector<double> from, to;
    std::vector<NodeId> tested;
    for (NodeId n : near) {
      if (self && n == *self) continue;
      from.insert(from.end(), q, q + dim_);
      const auto c = ws_.roadmap().config(n);
      to.insert(to.end(), c.begin(), c.end());
      tested.push_back(n);
    }
    std::vector<std::uint8_t> ok(tested.size());
    if (!tested.empty()) ws_.checker().check_motions(from, to, ok);
    for (std::size_t j = 0; j < tested.size(); ++j) {
      if (ok[j]) out.push_back({tested[j], ws_.checker().distance(q, ws_.roadmap().config(tested[j]).data())});
    }
    return out;
  }

  bool free_motion(const double* a, const double* b) const {
    if (ws_.checker().distance(a, b) <= 0.0) return true;
    std::uint8_t ok = 0;
    ws_.checker().check_motions({a, dim_}, {b, dim_}, {&ok, 1});
    return ok != 0;
  }

  // Straight when the segment is free; otherwise the cheapest "to a visible
  // roadmap node, roadmap shortest path, to the stop", its corners then pulled
  // tight (each point joined to the farthest later one it sees in a row).
  Leg leg(const Stop& x, const Stop& y) const {
    Leg best;
    if (free_motion(x.config.data(), y.config.data())) {
      best.metres = ws_.checker().distance(x.config.data(), y.config.data());
      best.points = x.config;
      best.points.insert(best.points.end(), y.config.begin(), y.config.end());
      return best;
    }
    double via = kInf;
    NodeId enter = 0, leave = 0;
    for (const Anchor& u : x.anchors) {
      if (u.metres >= via) continue;
      const CostRow row = ws_.costs().row(u.node);
      for (const Anchor& v : y.anchors) {
        const double c = u.metres + double(row[v.node]) + v.metres;
        if (c < via) {
          via = c;
          enter = u.node;
          leave = v.node;
        }
      }
    }
    if (!std::isfinite(via)) return best;
    std::vector<double> raw(x.config);
    for (NodeId n : ws_.costs().path(enter, leave)) {
      const auto c = ws_.roadmap().config(n);
      raw.insert(raw.end(), c.begin(), c.end());
    }
    raw.insert(raw.end(), y.config.begin(), y.config.end());
    best.points = cut_corners(pull_tight(raw));
    best.metres = length(best.points);
    return best;
  }

  // Corner cutting: a corner B between A and C is replaced by the two points
  // at fraction t of the way to A and to C when the motion between them is
  // free (t halving from 1/2), which shortens the leg by the triangle
  // inequality; then the corners are pulled tight again. The result hugs the
  // obstacles' corners rather than the roadmap's nodes.
  std::vector<double> cut_corners(std::vector<double> pts) const {
    for (int pass = 0; pass < kCornerPasses; ++pass) {
      bool changed = false;
      std::vector<double> out(pts.begin(), pts.begin() + std::ptrdiff_t(dim_));
      const std::size_t n = pts.size() / dim_;
      for (std::size_t b = 1; b + 1 < n; ++b) {
        const double* A = out.data() + out.size() - dim_;
        const double* B = pts.data() + b * dim_;
        const double* C = pts.data() + (b + 1) * dim_;
        std::vector<double> P(dim_), Q(dim_);
        bool cut = false;
        for (double t = 0.5; t >= kSmallestCut && !cut; t *= 0.5) {
          for (std::size_t d = 0; d < dim_; ++d) {
            P[d] = B[d] + t * (A[d] - B[d]);
            Q[d] = B[d] + t * (C[d] - B[d]);
          }
          cut = free_motion(P.data(), Q.data());
        }
        if (cut) {
          out.insert(out.end(), P.begin(), P.end());
          out.insert(out.end(), Q.begin(), Q.end());
          changed = true;
        } else {
          out.insert(out.end(), B, B + dim_);
        }
      }
      out.insert(out.end(), pts.end() - std::ptrdiff_t(dim_), pts.end());
      pts = pull_tight(out);
      if (!changed) break;
    }
    return pts;
  }

  double length(const std::vector<double>& pts) const {
    double total = 0.0;
    for (std::size_t i = dim_; i < pts.size(); i += dim_)
      total += ws_.checker().distance(pts.data() + i - dim_, pts.data() + i);
    return total;
  }

  // Greedy string pulling: from the last kept point, skip ahead while the
  // straight motion to the next point stays free. Never longer (triangle inequality).
  std::vector<double> pull_tight(const std::vector<double>& pts) const {
    const std::size_t n = pts.size() / dim_;
    std::vector<double> out(pts.begin(), pts.begin() + std::ptrdiff_t(dim_));
    std::size_t kept = 0, j = 1;
    while (j < n) {
      // Advance j while kept -> j + 1 is free.
      while (j + 1 < n && free_motion(pts.data() + kept * dim_, pts.data() + (j + 1) * dim_)) ++j;
      out.insert(out.end(), pts.begin() + std::ptrdiff_t(j * dim_), pts.begin() + std::ptrdiff_t((j + 1) * dim_));
      kept = j;
      ++j;
    }
    return out;
  }

 private:
  const TaskSpace& ws_;
  const RefineOptions& o_;
  std::size_t dim_;
  StaticNeighbors index_;
};

// Candidates around `centre`: uniform in the ball of `radius` (the cube above four dimensions).
std::vector<double> draw_around(const std::vector<double>& centre, double radius, std::size_t count, Rng& rng) {
  const std::size_t dim = centre.size();
  std::vector<double> out;
  out.reserve(count * dim);
  std::vector<double> offset(dim);
  while (out.size() < count * dim) {
    double r2 = 0.0;
    for (double& o : offset) {
      o = rng.uniform(-radius, radius);
      r2 += o * o;
    }
    if (dim <= 4 && r2 > radius * radius) continue;
    for (std::size_t d = 0; d < dim; ++d) out.push_back(centre[d] + offset[d]);
  }
  return out;
}

double mean_edge_length(const Roadmap& r) {
  const auto& w = r.weights();
  if (w.empty()) return 0.0;
  double sum = 0.0;
  for (float x : w) sum += x;
  return sum / double(w.size());
}

// The plan's stops in visiting order: the start, then one per goto.
struct PlanStops {
  std::vector<Stop> stops;
  std::vector<std::size_t> stop_of_step;  // the stop each plan step happens at
  std::vector<std::uint8_t> movable;      // the start and the user's fixed waypoints stay where they are
};

// nullopt when the plan is not a single robot's walk: it is then left as it is.
std::optional<PlanStops> plan_stops(const TaskSpace& ws, const Refiner& refiner, const Solution& best) {
  const Roadmap& roadmap = ws.roadmap();
  PlanStops p;
  p.stop_of_step.resize(best.plan.steps.size());
  const auto add_stop = [&](WaypointId w) {
    Stop s;
    const auto c = roadmap.config(best.nodes[w]);
    s.config.assign(c.begin(), c.end());
    s.rate = ws.scores().penalty_rate(best.nodes[w]);
    s.anchors = refiner.anchors_of(s.config.data(), best.nodes[w]);
    p.stops.push_back(std::move(s));
    const auto& fixed = ws.fixed_nodes();
    p.movable.push_back(w != 0 && std::find(fixed.begin(), fixed.end(), best.nodes[w]) == fixed.end());
  };
  add_stop(0);
  WaypointId at = 0;
  for (std::size_t i = 0; i < best.plan.steps.size(); ++i) {
    const PlanStep& step = best.plan.steps[i];
    if (step.kind == PlanStep::Kind::go) {
      if (step.from != at) return std::nullopt;
      add_stop(step.to);
      at = step.to;
    } else {
      if (step.to != at) return std::nullopt;
      p.stops.back().activities.push_back(step.activity);
      p.stops.back().dwell += step.duration;
    }
    p.stop_of_step[i] = p.stops.size() - 1;
  }
  return p;
}

// Coordinate descent: move one stop at a time to the best candidate around it,
// the radius halving after sweeps that no longer improve.
class Descent {
 public:
  Descent(const TaskSpace& ws, const Refiner& refiner, const RefineOptions& o, PlanStops& plan, std::vector<Leg>& legs)
      : ws_(ws),
        refiner_(refiner),
        o_(o),
        stops_(plan.stops),
        movable_(plan.movable),
        legs_(legs),
        dim_(refiner.dim()),
        speed_(ws.speed()),
        preferences_(ws.has_preferences()),
        threshold_(ws.enable_threshold()),
        rng_(Rng::stream(o.seed, kRefineSalt)) {}

  void run(const StopToken& stop) {
    const std::size_t m = stops_.size();
    double radius = mean_edge_length(ws_.roadmap());
    region_boxes(radius);
    for (std::size_t level = 0; level <= o_.halvings && radius > 0.0 && !stop.stop_requested();
         ++level, radius *= 0.5) {
      for (int sweep = 0; sweep < kSweepsPerRadius && !stop.stop_requested(); ++sweep) {
        bool improved = false;
        for (std::size_t i = 1; i < m && !stop.stop_requested(); ++i) {
          if (!movable_[i]) continue;
          if (move_stop(i, radius, level == 0 && sweep == 0)) improved = true;
        }
        if (!improved) break;
      }
    }
  }

 private:
  // Per stop, the box of the roadmap nodes enabling its first activity, widened
  // by one edge length: the first radius also draws there, so a stop can jump
  // to another part of its region.
  void region_boxes(double radius) {
    const Roadmap& roadmap = ws_.roadmap();
    const std::size_t m = stops_.size();
    box_lo_.assign(m, {});
    box_hi_.assign(m, {});
    for (std::size_t i = 1; i < m; ++i) {
      if (stops_[i].activities.empty()) continue;
      box_lo_[i].assign(dim_, kInf);
      box_hi_[i].assign(dim_, -kInf);
      for (const NodeValue& v : ws_.scores().activity_nodes(ws_.task().relevant[stops_[i].activities[0]])) {
        if (!(v.value > threshold_)) continue;
        for (std::size_t d = 0; d < dim_; ++d) {
          box_lo_[i][d] = std::min(box_lo_[i][d], roadmap.coord(v.node, d) - radius);
          box_hi_[i][d] = std::max(box_hi_[i][d], roadmap.coord(v.node, d) + radius);
        }
      }
      if (!(box_lo_[i][0] <= box_hi_[i][0])) box_lo_[i].clear();
    }
  }

  // Collision-free candidates for stop i, around it and (on the first round) in its region box.
  std::vector<double> free_candidates(std::size_t i, double radius, bool first_round) {
    std::vector<double> cand = draw_around(stops_[i].config, radius, o_.candidates, rng_);
    if (first_round && !box_lo_[i].empty()) {
      for (std::size_t c = 0; c < o_.region_candidates; ++c)
        for (std::size_t d = 0; d < dim_; ++d) cand.push_back(rng_.uniform(box_lo_[i][d], box_hi_[i][d]));
    }
    const std::size_t drawn = cand.size() / dim_;
    std::vector<std::uint8_t> free(drawn);
    ws_.checker().check_points(cand, free);
    std::vector<double> valid;
    for (std::size_t c = 0; c < drawn; ++c)
      if (free[c])
        valid.insert(valid.end(), cand.begin() + std::ptrdiff_t(c * dim_),
                     cand.begin() + std::ptrdiff_t((c + 1) * dim_));
    return valid;
  }

  // Moves stop i to its best candidate, with the legs either side; false when none gains.
  bool move_stop(std::size_t i, double radius, bool first_round) {
    const std::size_t m = stops_.size();
    Stop& s = stops_[i];
    const std::vector<double> valid = free_candidates(i, radius, first_round);
    const std::size_t n = valid.size() / dim_;
    if (n == 0) return false;
    const Roadmap points(dim_, valid, {}, 0);
    const RoadmapScores scores = ws_.score_points(points);
    const Leg& in_now = legs_[i];
    const double out_now = i + 1 < m ? legs_[i + 1].metres : 0.0;
    double best_gain = 0.0;
    std::optional<Stop> best_stop;
    Leg best_in, best_out;
    for (NodeId c = 0; c < n; ++c) {
      if (!s.activities.empty() && !scores.may_dwell(c)) continue;
      bool enables = true;
      for (ActivityId a : s.activities) {
        bool found = false;
        for (const NodeValue& v : scores.activity_nodes(ws_.task().relevant[a]))
          if (v.node == c && v.value > threshold_) found = true;
        enables = enables && found;
      }
      if (!enables) continue;
      const double rate = scores.penalty_rate(c);
      const double pen_change = s.dwell * (rate - s.rate);
      if (preferences_ && pen_change > kTolerance * std::max(1.0, s.dwell * s.rate)) continue;
      Stop t;
      t.config.assign(valid.begin() + std::ptrdiff_t(c * dim_), valid.begin() + std::ptrdiff_t((c + 1) * dim_));
      t.anchors = refiner_.anchors_of(t.config.data(), std::nullopt);
      if (t.anchors.empty()) continue;
      t.activities = s.activities;
      t.dwell = s.dwell;
      t.rate = rate;
      const Leg in = refiner_.leg(stops_[i - 1], t);
      const Leg out = i + 1 < m ? refiner_.leg(t, stops_[i + 1]) : Leg{0.0, {}};
      if (!std::isfinite(in.metres) || !std::isfinite(out.metres)) continue;
      const double time_gain = (in_now.metres + out_now - in.metres - out.metres) / speed_;
      // Lexicographic with preferences: a lower penalty wins outright, an equal one by time.
      const double gain = preferences_ && pen_change < -kTolerance ? 1e12 * -pen_change + time_gain : time_gain;
      if (gain > best_gain + kTolerance) {
        best_gain = gain;
        best_stop = std::move(t);
        best_in = in;
        best_out = out;
      }
    }
    if (!best_stop) return false;
    s = std::move(*best_stop);
    legs_[i] = best_in;
    if (i + 1 < m) legs_[i + 1] = best_out;
    return true;
  }

  const TaskSpace& ws_;
  const Refiner& refiner_;
  const RefineOptions& o_;
  std::vector<Stop>& stops_;
  const std::vector<std::uint8_t>& movable_;
  std::vector<Leg>& legs_;  // legs_[i]: stop i - 1 to stop i
  const std::size_t dim_;
  const double speed_;
  const bool preferences_;
  const double threshold_;
  Rng rng_;
  std::vector<std::vector<double>> box_lo_, box_hi_;  // empty: no region box
};

// The refined plan over the stops: travel between every pair, the same steps;
// nullopt unless it beats `best`.
std::optional<Solution> refined_solution(const TaskSpace& ws, const Refiner& refiner, const Solution& best,
                                         const PlanStops& plan, const std::vector<Leg>& legs) {
  const std::vector<Stop>& stops = plan.stops;
  const std::size_t m = stops.size();
  const double speed = ws.speed();
  TaskModel model = ws.build_model(std::span<const NodeId>(&best.nodes[0], 1));
  model.travel.assign(m * m, 0.0f);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      if (i == j) continue;
      const double metres = j == i + 1 ? legs[j].metres : refiner.leg(stops[i], stops[j]).metres;
      model.travel[i * m + j] = static_cast<float>(metres / speed);
    }
  model.enabled.assign(m, {});
  model.may_dwell.assign(m, 1);
  model.penalty_rate.assign(m, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    model.enabled[i] = stops[i].activities;
    std::sort(model.enabled[i].begin(), model.enabled[i].end());
    model.enabled[i].erase(std::unique(model.enabled[i].begin(), model.enabled[i].end()), model.enabled[i].end());
    model.penalty_rate[i] = stops[i].rate;
  }
  std::vector<PlanStep> steps = best.plan.steps;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto s = WaypointId(plan.stop_of_step[k]);
    if (steps[k].kind == PlanStep::Kind::go)
      steps[k].from = s - 1;
    else
      steps[k].from = s;
    steps[k].to = s;
  }
  Solution out;
  out.plan = evaluate_plan(model, std::move(steps));
  if (!better_solution(out.plan, best.plan, ws.has_preferences())) return std::nullopt;
  out.call = best.call;
  out.optimal = false;
  for (const Stop& s : stops) out.configs.insert(out.configs.end(), s.config.begin(), s.config.end());
  for (std::size_t i = 1; i < m; ++i) out.routes.push_back(legs[i].points);
  return out;
}

}  // namespace

std::optional<Solution> refine_solution(const TaskSpace& ws, const Solution& best, const RefineOptions& o,
                                        const StopToken& stop) {
  if (best.nodes.empty() || best.plan.steps.empty() || stop.stop_requested()) return std::nullopt;
  Refiner refiner(ws, o);

  // 1. The plan's stops in visiting order, and the legs between them.
  std::optional<PlanStops> plan = plan_stops(ws, refiner, best);
  if (!plan) return std::nullopt;
  const std::size_t m = plan->stops.size();
  std::vector<Leg> legs(m);  // legs[i]: stop i - 1 to stop i
  for (std::size_t i = 1; i < m; ++i) legs[i] = refiner.leg(plan->stops[i - 1], plan->stops[i]);

  // 2. Coordinate descent over the stops.
  Descent(ws, refiner, o, *plan, legs).run(stop);

  // 3. The refined plan over the stops.
  return refined_solution(ws, refiner, best, *plan, legs);
}

}  // namespace taws
