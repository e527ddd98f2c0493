#include "taws/anytime/Baselines.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "taws/core/Format.h"
#include "taws/core/Random.h"
#include "taws/kernels/ShortestPaths.h"
#include "taws/roadmap/NearestNeighbors.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace taws {

namespace {

// Candidate configurations drawn and tested per batch.
constexpr std::size_t kCandidateBatch = 256;
// Metres around the DPRM nodes that enable an activity: its region's box.
constexpr double kRegionMargin = 0.5;
// Half-width of the box around an activity's anchor when no DPRM node enables it.
constexpr double kAnchorReach = 3.0;
// Salts of the baselines' random streams (independent of the TAWS sampler's).
constexpr std::uint64_t kFwpgSalt = 0x66777067ULL;  // "fwpg"
constexpr std::uint64_t kPprmSalt = 0x7070726dULL;  // "pprm"
constexpr std::uint64_t kCastSalt = 0x63617374ULL;  // "cast"

// Per configuration: the product of every preference and whether the robot may
// stop there (no hard preference at 0) — the quantities TAWS scores nodes by.
struct PreferenceValues {
  std::vector<float> product;
  std::vector<std::uint8_t> may_dwell;
};

PreferenceValues evaluate_preferences(const TaskSpace& ws, std::span<const double> configs) {
  const std::size_t dim = ws.roadmap().dimension(), m = configs.size() / dim;
  PreferenceValues out{std::vector<float>(m, 1.0f), std::vector<std::uint8_t>(m, 1)};
  std::vector<float> values;
  for (const PreferencePlugin* plugin : ws.preference_plugins()) {
    const std::size_t count = plugin->function_count();
    values.resize(count * m);
    plugin->evaluate(configs, dim, 0, count, values.data(), m);
    for (std::size_t f = 0; f < count; ++f) {
      const bool hard = plugin->preferences()[f].hard;
      for (std::size_t i = 0; i < m; ++i) {
        const float v = values[f * m + i];
        out.product[i] *= v;
        if (hard && v <= 0.0f) out.may_dwell[i] = 0;
      }
    }
  }
  return out;
}

// Omega of scored activity `a` at each configuration.
void evaluate_activity(const TaskSpace& ws, std::size_t a, std::span<const double> configs, std::vector<float>& out) {
  const ScoredActivity& act = ws.scores().activities()[a];
  const ActivityPlugin& plugin = *ws.activity_plugins()[act.plugin];
  std::size_t index = 0;
  while (plugin.activities()[index].id != act.info.id) ++index;
  const std::size_t dim = ws.roadmap().dimension(), m = configs.size() / dim;
  out.resize(m);
  plugin.evaluate(configs, dim, index, 1, out.data(), m);
}

// The task model over waypoints that are nodes of `points` (any roadmap scored
// by `scores`), `order[0]` being the start, with travel costs in metres: the
// activities each waypoint enables, its dwell flag and penalty rate are taken
// from the plugins exactly as TAWS takes them for DPRM nodes.
TaskModel model_over(const TaskSpace& ws, const RoadmapScores& scores, std::span<const NodeId> order,
                     std::vector<float> travel_metres) {
  const NodeId start = ws.roadmap().start();
  TaskModel m = ws.build_model(std::span<const NodeId>(&start, 1));  // activities, goal, precedence, objective
  const std::size_t K = order.size();
  const float inv_speed = static_cast<float>(1.0 / ws.speed());
  for (float& t : travel_metres) t *= inv_speed;
  m.travel = std::move(travel_metres);
  std::vector<int> position(scores.node_count(), -1);
  for (std::size_t w = 0; w < K; ++w) position[order[w]] = static_cast<int>(w);
  m.enabled.assign(K, {});
  const double threshold = ws.enable_threshold();
  for (std::size_t r = 0; r < ws.task().relevant.size(); ++r) {
    for (const NodeValue& v : scores.activity_nodes(ws.task().relevant[r])) {
      if (v.value > threshold && position[v.node] >= 0)
        m.enabled[std::size_t(position[v.node])].push_back(ActivityId(r));
    }
  }
  m.may_dwell.resize(K);
  m.penalty_rate.resize(K);
  for (std::size_t w = 0; w < K; ++w) {
    m.may_dwell[w] = scores.may_dwell(order[w]) ? 1 : 0;
    m.penalty_rate[w] = scores.penalty_rate(order[w]);
  }
  return m;
}

bool out_of_time(const AnytimeOptions& o, const StopToken& stop, double now) {
  return now >= o.time_limit || stop.stop_requested();
}

// Nothing decided yet: a run that ends without a plan, an error or a proof of
// unsolvability has timed out.
AnytimeResult undecided() {
  AnytimeResult r;
  r.status = PlanStatus::timeout;
  return r;
}

void finish(AnytimeResult& result, double time_limit) {
  if (result.best >= 0) {
    result.status = PlanStatus::solved;
    result.message.clear();
  } else if (result.status != PlanStatus::error && result.status != PlanStatus::unsolvable) {
    result.status = PlanStatus::timeout;
    const auto unsolvable = std::count_if(result.calls.begin(), result.calls.end(),
                                          [](const PlannerCall& c) { return c.status == PlanStatus::unsolvable; });
    result.message =
        "no plan found within " + format_double(time_limit) + " s (" + std::to_string(result.calls.size()) +
        " planner calls" +
        (!result.calls.empty() && std::size_t(unsolvable) == result.calls.size() ? ", every sample unsolvable" : "") +
        ")";
  }
}

// ---- FWPG -------------------------------------------------------------------

// The box FWPG draws an activity's waypoint from: around the DPRM nodes that
// enable it, else around its anchor, else the whole space.
Bounds region_box(const TaskSpace& ws, std::size_t a) {
  const Roadmap& dprm = ws.roadmap();
  const Bounds& all = ws.checker().bounds();
  const std::size_t dim = dprm.dimension();
  const double threshold = ws.enable_threshold();
  Bounds box{std::vector<double>(dim, std::numeric_limits<double>::infinity()),
             std::vector<double>(dim, -std::numeric_limits<double>::infinity())};
  bool any = false;
  for (const NodeValue& v : ws.scores().activity_nodes(a)) {
    if (v.value <= threshold) continue;
    any = true;
    for (std::size_t d = 0; d < dim; ++d) {
      box.lower[d] = std::min(box.lower[d], dprm.coord(v.node, d));
      box.upper[d] = std::max(box.upper[d], dprm.coord(v.node, d));
    }
  }
  const std::vector<double>& anchor = ws.scores().activities()[a].info.anchor;
  double margin = kRegionMargin;
  if (!any) {
    if (anchor.size() != dim) return all;
    box.lower = box.upper = anchor;
    margin = kAnchorReach;
  }
  for (std::size_t d = 0; d < dim; ++d) {
    box.lower[d] = std::max(all.lower[d], box.lower[d] - margin);
    box.upper[d] = std::min(all.upper[d], box.upper[d] + margin);
    if (!(box.lower[d] < box.upper[d])) return all;
  }
  return box;
}

// A waypoint of FWPG: its configuration and the edges joining it to the DPRM.
struct FixedWaypoint {
  std::vector<double> config;
  std::vector<std::pair<NodeId, float>> edges;
};

// Draws one configuration of activity `a` in `box` (valid, omega above the
// threshold, the robot may stop there, accepted with probability equal to the
// preference product) that joins the DPRM; nullopt after `draws` candidates.
std::optional<FixedWaypoint> draw_fixed_waypoint(const TaskSpace& ws, std::size_t a, const Bounds& box,
                                                 std::uint64_t draws, std::size_t neighbours,
                                                 const StaticNeighbors& index, Rng& rng) {
  const Roadmap& dprm = ws.roadmap();
  const CollisionChecker& checker = ws.checker();
  const std::size_t dim = dprm.dimension();
  const double threshold = ws.enable_threshold();
  const bool preferences = ws.has_preferences();
  std::vector<double> batch(kCandidateBatch * dim), configs, from, to;
  std::vector<std::uint8_t> valid(kCandidateBatch), ok;
  std::vector<float> omega;
  std::vector<NodeId> near;
  for (std::uint64_t drawn = 0; drawn < draws; drawn += kCandidateBatch) {
    for (std::size_t i = 0; i < kCandidateBatch; ++i)
      for (std::size_t d = 0; d < dim; ++d) batch[i * dim + d] = rng.uniform(box.lower[d], box.upper[d]);
    checker.check_points(batch, valid);
    configs.clear();
    for (std::size_t i = 0; i < kCandidateBatch; ++i)
      if (valid[i])
        configs.insert(configs.end(), batch.begin() + std::ptrdiff_t(i * dim),
                       batch.begin() + std::ptrdiff_t((i + 1) * dim));
    const std::size_t m = configs.size() / dim;
    if (m == 0) continue;
    evaluate_activity(ws, a, configs, omega);
    const PreferenceValues pref = evaluate_preferences(ws, configs);
    for (std::size_t i = 0; i < m; ++i) {
      if (!(omega[i] > threshold) || !pref.may_dwell[i]) continue;
      // Weighted by the preference product: accept with that probability.
      const double u = rng.uniform();
      if (preferences && !(u < pref.product[i])) continue;
      const double* q = configs.data() + i * dim;
      index.nearest(q, neighbours, near);
      from.assign(near.size() * dim, 0.0);
      to.clear();
      for (std::size_t j = 0; j < near.size(); ++j) {
        std::copy_n(q, dim, from.begin() + std::ptrdiff_t(j * dim));
        const auto c = dprm.config(near[j]);
        to.insert(to.end(), c.begin(), c.end());
      }
      ok.resize(near.size());
      checker.check_motions(from, to, ok);
      FixedWaypoint w;
      for (std::size_t j = 0; j < near.size(); ++j) {
        if (ok[j]) w.edges.emplace_back(near[j], static_cast<float>(checker.distance(q, dprm.config(near[j]).data())));
      }
      if (w.edges.empty()) continue;
      w.config.assign(q, q + dim);
      return w;
    }
  }
  return std::nullopt;
}

// ---- PPRM -------------------------------------------------------------------

// Uniform in [0, 1) from a configuration's bits: the same point always gets the
// same draw, whichever thread of the roadmap builder tests it.
double hash_uniform(const double* q, std::size_t dim, std::uint64_t salt) {
  std::uint64_t state = salt;
  std::uint64_t h = splitmix64(state);
  for (std::size_t d = 0; d < dim; ++d) {
    state = h ^ std::bit_cast<std::uint64_t>(q[d]);
    h = splitmix64(state);
  }
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// The task space's collision checker, thinned by the preference product: a valid
// configuration counts as valid with probability equal to its product, so a
// batch roadmap built on it casts its nodes where preferences are high (the
// paper's PPRM preference variant). Motions are the base checker's. The start
// is always valid: the plan begins there whatever the preferences.
class PreferenceCastChecker final : public CollisionChecker {
 public:
  PreferenceCastChecker(const TaskSpace& ws, std::uint64_t salt)
      : ws_(ws),
        base_(ws.checker()),
        salt_(salt),
        start_(ws.roadmap().config(ws.roadmap().start()).begin(), ws.roadmap().config(ws.roadmap().start()).end()) {}
  void set_salt(std::uint64_t salt) { salt_ = salt; }
  std::size_t dimension() const override { return base_.dimension(); }
  const Bounds& bounds() const override { return base_.bounds(); }
  void check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const override {
    base_.check_points(configs, valid);
    const std::size_t dim = dimension();
    const PreferenceValues pref = evaluate_preferences(ws_, configs);
    const std::vector<double>& start = start_;
    for (std::size_t i = 0; i < valid.size(); ++i) {
      if (!valid[i]) continue;
      const double* q = configs.data() + i * dim;
      if (std::equal(start.begin(), start.end(), q)) continue;
      if (!(hash_uniform(q, dim, salt_) < pref.product[i])) valid[i] = 0;
    }
  }
  void check_motions(std::span<const double> from, std::span<const double> to,
                     std::span<std::uint8_t> valid) const override {
    base_.check_motions(from, to, valid);
  }
  double distance(const double* a, const double* b) const override { return base_.distance(a, b); }
  std::string describe() const override { return base_.describe() + " (cast by preference)"; }

 private:
  const TaskSpace& ws_;
  const CollisionChecker& base_;
  std::uint64_t salt_;
  std::vector<double> start_;  // the roadmap's start: always valid
};

}  // namespace

AnytimeResult run_fwpg(const TaskSpace& ws, Planner& planner, const BaselineOptions& o, const StopToken& stop,
                       const AnytimeHooks& hooks) {
  AnytimeResult result = undecided();
  const Stopwatch& clock = ws.clock();
  const Roadmap& dprm = ws.roadmap();
  const std::size_t dim = dprm.dimension();
  Stopwatch phase;
  // 1. One waypoint per activity of the scenario (task and distractors), joined to the DPRM.
  Rng rng = Rng::stream(o.seed, kFwpgSalt);
  const StaticNeighbors index(dim, dprm.coords(), o.neighbours);
  std::vector<double> coords = dprm.coords();
  std::vector<Edge> edges = dprm.edges();
  const std::span<const double> start = dprm.config(dprm.start());
  std::vector<double> configs(start.begin(), start.end());
  std::vector<NodeId> graph_ids{dprm.start()};
  std::string missing;
  for (std::size_t a = 0; a < ws.scores().activities().size(); ++a) {
    if (out_of_time(o.anytime, stop, clock.seconds())) break;
    std::optional<FixedWaypoint> w =
        draw_fixed_waypoint(ws, a, region_box(ws, a), o.draws_per_activity, o.neighbours, index, rng);
    if (!w) w = draw_fixed_waypoint(ws, a, ws.checker().bounds(), o.draws_per_activity, o.neighbours, index, rng);
    if (!w) {
      if (missing.size() < 200) missing += (missing.empty() ? "" : ", ") + ws.scores().activities()[a].info.name;
      continue;
    }
    const auto id = static_cast<NodeId>(coords.size() / dim);
    coords.insert(coords.end(), w->config.begin(), w->config.end());
    configs.insert(configs.end(), w->config.begin(), w->config.end());
    for (const auto& [n, weight] : w->edges) edges.push_back({n, id, weight});
    graph_ids.push_back(id);
  }
  // 2. Travel costs: shortest paths over the DPRM extended by the fixed waypoints.
  const Roadmap extended(dim, std::move(coords), edges, dprm.start());
  const kernels::CsrView view{extended.size(), extended.offsets().data(), extended.targets().data(),
                              extended.weights().data()};
  const std::size_t K = graph_ids.size();
  std::vector<float> travel(K * K), dist(extended.size());
  kernels::DijkstraWorkspace scratch;
  for (std::size_t i = 0; i < K; ++i) {
    kernels::dijkstra(view, graph_ids[i], dist.data(), scratch);
    for (std::size_t j = 0; j < K; ++j) travel[i * K + j] = dist[graph_ids[j]];
  }
  // 3. The model: waypoints scored by the plugins like DPRM nodes.
  const Roadmap points(dim, configs, {}, 0);
  const RoadmapScores scores = ws.score_points(points);
  std::vector<NodeId> order(K);
  for (std::size_t w = 0; w < K; ++w) order[w] = NodeId(w);
  const TaskModel model = model_over(ws, scores, order, std::move(travel));
  result.phases.sampling += phase.seconds();
  // 4. One planner call with the whole time left.
  const double left = o.anytime.time_limit - clock.seconds();
  if (left <= 0.0 || stop.stop_requested()) {
    result.stop_reason = left <= 0.0 || !stop.interrupted() ? StopReason::time_limit : StopReason::interrupted;
    finish(result, o.anytime.time_limit);
    return result;
  }
  phase.restart();
  PlannerResult r = planner.solve(model, stop.with_timeout(left));
  result.phases.planning += phase.seconds();
  stop.count_call();
  result.calls.push_back({clock.seconds(), K - 1, K, r.status, r.seconds});
  if (hooks.on_call) hooks.on_call(result.calls.back(), result);
  result.stop_reason = StopReason::one_call;
  if (r.status == PlanStatus::solved) {
    record_solution(result, Solution{clock.seconds(), std::move(r.plan), {}, 0, r.optimal, std::move(configs), {}},
                    ws.has_preferences(), hooks);
  } else {
    result.status = r.status;
    result.message = r.message;
    if (!missing.empty()) result.message += " (no waypoint could be placed for: " + missing + ")";
    if (r.status == PlanStatus::error) result.stop_reason = StopReason::error;
  }
  finish(result, o.anytime.time_limit);
  return result;
}

AnytimeResult run_pprm(const TaskSpace& ws, Planner& planner, const BaselineOptions& o, const StopToken& stop,
                       const AnytimeHooks& hooks) {
  // PPRM does not use the DPRM: its clock starts here.
  const Stopwatch clock;
  AnytimeResult result = undecided();
  const AnytimeOptions& set = o.anytime;
  const bool preferences = ws.has_preferences();
  const std::uint64_t seed = o.seed;
  PreferenceCastChecker cast(ws, seed);
  const CollisionChecker& caster = preferences ? static_cast<const CollisionChecker&>(cast) : ws.checker();
  // The same size rules as TAWS, cap included: k never exceeds TAWS's largest
  // sample (every DPRM node that can host a task activity), so that no PPRM
  // model is larger than a TAWS model can be.
  const std::size_t cap = std::max<std::size_t>(1, ws.candidate_nodes().size() - 1);
  std::size_t k = std::min(std::max<std::size_t>(1, set.initial_size), cap);
  result.stop_reason = StopReason::time_limit;
  Stopwatch phase;
  for (std::uint64_t iteration = 0;; ++iteration) {
    if (out_of_time(o.anytime, stop, clock.seconds())) {
      if (stop.interrupted()) result.stop_reason = StopReason::interrupted;
      break;
    }
    phase.restart();
    // A fresh sparse PRM: k random nodes plus the start, each joined to its k
    // nearest by valid motions (a radius fit for the dense roadmap would leave
    // a sparse one in pieces).
    BatchParams bp;
    bp.nodes = k + 1;
    bp.connect = ConnectRule::k_nearest;
    bp.k = o.neighbours;
    Rng stream = Rng::stream(seed ^ kPprmSalt, iteration);
    bp.seed = stream.next();
    cast.set_salt(Rng::stream(seed ^ kCastSalt, iteration).next());
    const Roadmap prm =
        build_batch_roadmap(caster, ws.roadmap().config(ws.roadmap().start()), bp, stop.without_deadline());
    const TravelCosts costs(prm, {}, stop.without_deadline());
    const RoadmapScores scores = ws.score_points(prm);
    std::vector<NodeId> order{prm.start()};
    for (NodeId i = 0; i < prm.size(); ++i)
      if (i != prm.start()) order.push_back(i);
    std::vector<float> travel(order.size() * order.size());
    costs.submatrix(order, travel.data());
    const TaskModel model = model_over(ws, scores, order, std::move(travel));
    result.phases.sampling += phase.seconds();
    const double left = set.time_limit - clock.seconds();
    if (left <= 0.0) break;
    phase.restart();
    PlannerResult r = planner.solve(model, stop.with_timeout(std::min(set.call_limit, left)));
    result.phases.planning += phase.seconds();
    stop.count_call();
    result.calls.push_back({clock.seconds(), k, order.size(), r.status, r.seconds});
    if (hooks.on_call) hooks.on_call(result.calls.back(), result);
    if (r.status == PlanStatus::solved) {
      std::vector<double> configs;
      for (NodeId n : order) configs.insert(configs.end(), prm.config(n).begin(), prm.config(n).end());
      record_solution(
          result,
          Solution{clock.seconds(), std::move(r.plan), {}, result.calls.size() - 1, r.optimal, std::move(configs), {}},
          preferences, hooks);
    } else if (r.status == PlanStatus::timeout && stop.interrupted()) {
      result.stop_reason = StopReason::interrupted;
      break;
    } else if (r.status == PlanStatus::error) {
      result.status = PlanStatus::error;
      result.message = r.message;
      result.stop_reason = StopReason::error;
      return result;
    }
    k = std::min(next_sample_size(k, r.status, set), cap);
  }
  finish(result, set.time_limit);
  return result;
}

std::vector<double> solution_configs(const TaskSpace& ws, const Solution& s) {
  if (!s.configs.empty()) return s.configs;
  std::vector<double> out;
  for (NodeId n : s.nodes) out.insert(out.end(), ws.roadmap().config(n).begin(), ws.roadmap().config(n).end());
  return out;
}

std::size_t hard_violations(const TaskSpace& ws, const Solution& s) {
  const std::size_t dim = ws.roadmap().dimension();
  const std::vector<double> all = solution_configs(ws, s);
  std::vector<double> at;  // where each activity step is done
  for (const PlanStep& step : s.plan.steps) {
    if (step.kind != PlanStep::Kind::act) continue;
    at.insert(at.end(), all.begin() + std::ptrdiff_t(step.to * dim), all.begin() + std::ptrdiff_t((step.to + 1) * dim));
  }
  if (at.empty()) return 0;
  const PreferenceValues pref = evaluate_preferences(ws, at);
  return static_cast<std::size_t>(std::count(pref.may_dwell.begin(), pref.may_dwell.end(), std::uint8_t(0)));
}

double travel_distance(const TaskSpace& ws, const Plan& plan) {
  double seconds = 0.0;
  for (const PlanStep& step : plan.steps)
    if (step.kind == PlanStep::Kind::go) seconds += step.duration;
  return seconds * ws.speed();
}

}  // namespace taws
