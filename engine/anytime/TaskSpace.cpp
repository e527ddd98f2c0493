#include "taws/anytime/TaskSpace.h"

#include <cmath>

#include "taws/core/Error.h"
#include "taws/core/Format.h"

namespace taws {

TaskSpace::TaskSpace(Parts parts) : p_(std::move(parts)) {
  if (!p_.checker || !p_.roadmap || !p_.costs || !p_.scores || !p_.task)
    throw Error("task space: the checker, roadmap, costs, scores and task are all needed");
  if (p_.costs->size() != p_.roadmap->size() || p_.scores->node_count() != p_.roadmap->size())
    throw Error("task space: the travel costs and scores must be of the roadmap (" +
                std::to_string(p_.roadmap->size()) + " nodes; costs over " + std::to_string(p_.costs->size()) +
                ", scores over " + std::to_string(p_.scores->node_count()) + ")");
  if (!(p_.speed > 0.0) || !std::isfinite(p_.speed)) throw Error("task space: speed must be positive");
  const std::size_t n = p_.roadmap->size();
  const ResolvedTask& task = *p_.task;
  const RoadmapScores& scores = *p_.scores;
  std::vector<std::vector<std::uint32_t>> per_node(n);
  for (std::size_t r = 0; r < task.relevant.size(); ++r) {
    for (const NodeValue& v : scores.activity_nodes(task.relevant[r])) {
      if (v.value > p_.enable_threshold) per_node[v.node].push_back(static_cast<std::uint32_t>(r));
    }
  }
  enabled_offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) enabled_offsets_[i + 1] = enabled_offsets_[i] + per_node[i].size();
  enabled_.reserve(enabled_offsets_[n]);
  for (auto& v : per_node) enabled_.insert(enabled_.end(), v.begin(), v.end());

  // Combined score: product of preferences times the sum of omegas (SPEC Eq. 1).
  combined_.assign(n, 0.0);
  std::vector<std::size_t> scored;
  if (p_.score_activities == ScoredActivities::all) {
    for (std::size_t a = 0; a < scores.activities().size(); ++a) scored.push_back(a);
  } else {
    scored = task.relevant;
  }
  for (std::size_t a : scored)
    for (const NodeValue& v : scores.activity_nodes(a)) combined_[v.node] += v.value;
  for (std::size_t i = 0; i < n; ++i) combined_[i] *= scores.preference_product(static_cast<NodeId>(i));
}

RoadmapScores TaskSpace::score_points(const Roadmap& points) const {
  return RoadmapScores::compute(points, p_.activity_plugins, p_.preference_plugins);
}

std::vector<NodeId> TaskSpace::with_fixed_nodes(std::vector<NodeId> drawn) const {
  if (fixed_only()) drawn.assign(1, roadmap().start());
  for (NodeId n : p_.fixed_nodes)
    if (std::find(drawn.begin(), drawn.end(), n) == drawn.end()) drawn.push_back(n);
  return drawn;
}

std::size_t TaskSpace::max_model_waypoints() const {
  const double budget = p_.memory_budget_mib * 1024.0 * 1024.0;
  return static_cast<std::size_t>(std::sqrt(budget / sizeof(float)));
}

TaskModel TaskSpace::build_model(std::span<const NodeId> nodes) const {
  TaskModel m;
  const std::size_t K = nodes.size();
  if (K > max_model_waypoints()) {
    // Checked before the K x K matrix exists: a reference run over a huge roadmap must not exhaust memory.
    fail(p_.origin, "roadmap.memory_budget_mib",
         std::to_string(K) + " waypoints need a " + std::to_string(K) + " x " + std::to_string(K) +
             " travel matrix of " +
             format_double(std::ceil(double(K) * double(K) * sizeof(float) / (1024.0 * 1024.0))) +
             " MiB, above the budget of " + format_double(p_.memory_budget_mib) + " MiB");
  }
  const ResolvedTask& task = *p_.task;
  const RoadmapScores& scores = *p_.scores;
  const auto& acts = scores.activities();
  for (std::size_t r = 0; r < task.relevant.size(); ++r) {
    const std::size_t a = task.relevant[r];
    m.activities.push_back({acts[a].info.id, acts[a].info.name, task.durations[a]});
  }
  std::vector<int> model_id(acts.size(), -1);
  for (std::size_t r = 0; r < task.relevant.size(); ++r) model_id[task.relevant[r]] = static_cast<int>(r);
  m.travel.resize(K * K);
  p_.costs->submatrix(nodes, m.travel.data());
  const float inv_speed = static_cast<float>(1.0 / p_.speed);
  for (float& t : m.travel) t *= inv_speed;
  m.enabled.resize(K);
  m.may_dwell.resize(K);
  m.penalty_rate.resize(K);
  for (std::size_t w = 0; w < K; ++w) {
    const auto en = enabled_at(nodes[w]);
    m.enabled[w].assign(en.begin(), en.end());
    m.may_dwell[w] = scores.may_dwell(nodes[w]) ? 1 : 0;
    m.penalty_rate[w] = scores.penalty_rate(nodes[w]);
  }
  for (const auto& g : task.groups) {
    RequirementGroup rg;
    rg.name = g.name;
    for (std::size_t a : g.activities) rg.activities.push_back(static_cast<ActivityId>(model_id[a]));
    rg.at_least = g.at_least;
    m.goal.push_back(std::move(rg));
  }
  for (const auto& [b, a] : task.precedence) {
    m.precedence.push_back({static_cast<ActivityId>(model_id[b]), static_cast<ActivityId>(model_id[a])});
  }
  m.objective = has_preferences() ? Objective::penalty_then_duration : Objective::duration;
  return m;
}

std::vector<NodeId> TaskSpace::candidate_nodes() const {
  const Roadmap& roadmap = *p_.roadmap;
  std::vector<NodeId> out{roadmap.start()};
  for (NodeId i = 0; i < roadmap.size(); ++i) {
    if (i != roadmap.start() && !enabled_at(i).empty() && p_.scores->may_dwell(i)) out.push_back(i);
  }
  return out;
}

std::string TaskSpace::infeasibility() const {
  const ResolvedTask& task = *p_.task;
  const RoadmapScores& scores = *p_.scores;
  const auto& acts = scores.activities();
  const std::size_t R = task.relevant.size();
  std::vector<std::uint8_t> somewhere(R, 0);
  for (NodeId i = 0; i < p_.roadmap->size(); ++i) {
    if (!scores.may_dwell(i)) continue;
    for (std::uint32_t r : enabled_at(i)) somewhere[r] = 1;
  }
  std::vector<int> model_id(acts.size(), -1);
  for (std::size_t r = 0; r < R; ++r) model_id[task.relevant[r]] = static_cast<int>(r);
  // Doable: enabled somewhere and every predecessor doable (cycles are not).
  std::vector<std::uint8_t> doable(R, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t r = 0; r < R; ++r) {
      if (doable[r] || !somewhere[r]) continue;
      bool ready = true;
      for (const auto& [b, a] : task.precedence) {
        if (std::size_t(model_id[a]) == r && !doable[std::size_t(model_id[b])]) ready = false;
      }
      if (ready) doable[r] = changed = true;
    }
  }
  for (const auto& g : task.groups) {
    std::size_t ok = 0;
    std::string missing;
    for (std::size_t a : g.activities) {
      if (doable[std::size_t(model_id[a])])
        ++ok;
      else if (missing.size() < 200)
        missing += (missing.empty() ? "" : ", ") + acts[a].info.name;
    }
    if (ok < g.at_least) {
      return "group '" + g.name + "' needs " + std::to_string(g.at_least) + " activities but only " +
             std::to_string(ok) +
             " can be done on this roadmap (not doable from any waypoint where the robot may stop: " + missing + ")";
    }
  }
  return {};
}

}  // namespace taws
