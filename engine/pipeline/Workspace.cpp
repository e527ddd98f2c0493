#include "taws/pipeline/Workspace.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Interrupt.h"
#include "taws/core/Log.h"
#include "taws/core/Random.h"
#include "plugins/PluginWatchdog.h"
#include "taws/roadmap/NearestNeighbors.h"
#include "taws/roadmap/RoadmapBuilder.h"
#include "taws/roadmap/RoadmapIO.h"
#include "taws/pddl/WaypointFile.h"

namespace taws {

Workspace::Workspace(Scenario scenario, WorkspaceOptions options) : scenario_(std::move(scenario)), options_(options) {
  device_ = resolve_device(scenario_.device, scenario_.file.string() + ": device");
  set_plugin_call_limit(scenario_.plugin_call_limit);  // plugins.call_limit, for every callback from here on
  Stopwatch phase;
  build_scene();
  build_roadmap();
  phases_.roadmap = phase.seconds();
  phase.restart();
  load_plugins();
  score();
  resolve_task();
  phases_.scoring = phase.seconds();
  phase.restart();
  densify();
  add_fixed_waypoints();
  phases_.roadmap += phase.seconds();
  phase.restart();
  TravelCostOptions topt;
  topt.method = parse_apsp_method(scenario_.apsp);
  topt.memory_budget_bytes = static_cast<std::size_t>(scenario_.memory_budget_mib * 1024.0 * 1024.0);
  topt.device = device_;
  costs_ = std::make_unique<TravelCosts>(roadmap_, topt);
  phases_.apsp = phase.seconds();
  phase.restart();
  index_enabled();
  phases_.scoring += phase.seconds();
}

namespace {
template <class Plugin>
std::vector<const Plugin*> views(const std::vector<std::unique_ptr<Plugin>>& plugins) {
  std::vector<const Plugin*> out;
  for (const auto& x : plugins) out.push_back(x.get());
  return out;
}
}  // namespace

void Workspace::score() {
  // On the GPU the instances with host-evaluated primitives are scored by its kernels.
  scores_ = RoadmapScores::compute(roadmap_, views(activities_), views(preferences_), device_);
}

RoadmapScores Workspace::score_points(const Roadmap& points) const {
  return RoadmapScores::compute(points, views(activities_), views(preferences_));
}

void Workspace::densify() {
  if (scenario_.densify_nodes == 0) return;
  const double threshold = scenario_.sampler.enable_threshold;
  const std::size_t R = task_.relevant.size();
  std::vector<std::uint8_t> covered(R, 0);
  for (std::size_t r = 0; r < R; ++r) {
    for (const NodeValue& v : scores_.activity_nodes(task_.relevant[r])) {
      if (v.value > threshold && scores_.may_dwell(v.node)) {
        covered[r] = 1;
        break;
      }
    }
  }
  std::size_t missing = std::count(covered.begin(), covered.end(), std::uint8_t(0));
  if (missing == 0) return;
  // Draw free configurations, keep those enabling an uncovered task activity at
  // a place the robot may stop, and join each to its nearest roadmap nodes.
  constexpr std::size_t kBatch = 2048;
  constexpr std::size_t kJoinNeighbours = 10;
  const std::size_t dim = roadmap_.dimension();
  const Bounds& bounds = checker_->bounds();
  std::vector<double> coords = roadmap_.coords();
  std::vector<Edge> edges = roadmap_.edges();
  Rng rng = Rng::stream(scenario_.sampler.seed, 0x64656e73ULL);  // "dens"
  std::vector<double> block(kBatch * dim);
  std::vector<std::uint8_t> valid(kBatch), ok;
  std::vector<float> values;
  std::vector<NodeId> near;
  std::vector<double> from, to;
  std::size_t added = 0;
  for (std::size_t drawn = 0; missing > 0 && added < scenario_.densify_nodes && drawn < scenario_.densify_draws;
       drawn += kBatch) {
    for (std::size_t i = 0; i < kBatch; ++i)
      for (std::size_t d = 0; d < dim; ++d) block[i * dim + d] = rng.uniform(bounds.lower[d], bounds.upper[d]);
    checker_->check_points(block, valid);
    std::vector<double> configs;
    for (std::size_t i = 0; i < kBatch; ++i)
      if (valid[i]) configs.insert(configs.end(), block.begin() + std::ptrdiff_t(i * dim), block.begin() + std::ptrdiff_t((i + 1) * dim));
    const std::size_t m = configs.size() / dim;
    if (m == 0) continue;
    // Hard preferences first: only places where the robot may stop count.
    std::vector<std::uint8_t> allowed(m, 1);
    for (const auto& pref : preferences_) {
      values.resize(pref->function_count() * m);
      pref->evaluate(configs, dim, 0, pref->function_count(), values.data(), m);
      for (std::size_t f = 0; f < pref->function_count(); ++f) {
        if (!pref->preferences()[f].hard) continue;
        for (std::size_t i = 0; i < m; ++i)
          if (values[f * m + i] <= 0.0f) allowed[i] = 0;
      }
    }
    std::vector<std::vector<std::uint32_t>> enables(m);
    for (std::size_t r = 0; r < R; ++r) {
      if (covered[r]) continue;
      const ScoredActivity& act = scores_.activities()[task_.relevant[r]];
      const ActivityPlugin& plugin = *activities_[act.plugin];
      std::size_t index = 0;
      while (plugin.activities()[index].id != act.info.id) ++index;
      values.resize(m);
      plugin.evaluate(configs, dim, index, 1, values.data(), m);
      for (std::size_t i = 0; i < m; ++i)
        if (allowed[i] && values[i] > threshold) enables[i].push_back(static_cast<std::uint32_t>(r));
    }
    const StaticNeighbors index(dim, coords, kJoinNeighbours);
    for (std::size_t i = 0; i < m && missing > 0 && added < scenario_.densify_nodes; ++i) {
      bool useful = false;
      for (std::uint32_t r : enables[i]) useful = useful || !covered[r];
      if (!useful) continue;
      const double* q = configs.data() + i * dim;
      index.nearest(q, kJoinNeighbours, near);
      from.assign(near.size() * dim, 0.0);
      to.clear();
      for (std::size_t j = 0; j < near.size(); ++j) {
        std::copy_n(q, dim, from.begin() + std::ptrdiff_t(j * dim));
        to.insert(to.end(), coords.begin() + std::ptrdiff_t(near[j] * dim), coords.begin() + std::ptrdiff_t((near[j] + 1) * dim));
      }
      ok.resize(near.size());
      checker_->check_motions(from, to, ok);
      const auto id = static_cast<NodeId>(coords.size() / dim);
      bool joined = false;
      for (std::size_t j = 0; j < near.size(); ++j) {
        if (!ok[j] || near[j] >= id) continue;
        edges.push_back({near[j], id, static_cast<float>(checker_->distance(q, coords.data() + std::size_t(near[j]) * dim))});
        joined = true;
      }
      if (!joined) continue;
      coords.insert(coords.end(), q, q + dim);
      ++added;
      for (std::uint32_t r : enables[i]) {
        if (!covered[r]) {
          covered[r] = 1;
          --missing;
        }
      }
    }
  }
  if (added == 0) return;
  RoadmapProvenance provenance = roadmap_.provenance;
  roadmap_ = Roadmap(dim, std::move(coords), edges, roadmap_.start());
  roadmap_.provenance = provenance;
  densified_ = added;
  score();
}

// Fixed waypoints become nodes of their own joined to their nearest roadmap
// nodes (snapping them would move a waypoint the user placed on purpose); one
// that coincides with a node is that node.
void Workspace::add_fixed_waypoints() {
  if (scenario_.waypoints.file.empty()) return;
  const std::string file = scenario_.waypoints.file.string();
  const WaypointFile wf = load_waypoint_file(scenario_.waypoints.file);
  constexpr std::size_t kJoinNeighbours = 10;
  constexpr double kSameNode = 1e-9;
  const std::size_t dim = roadmap_.dimension();
  std::vector<double> coords = roadmap_.coords();
  std::vector<Edge> edges = roadmap_.edges();
  std::size_t added = 0;
  {
    // Over the roadmap as it was (the index must be gone before roadmap_ is replaced).
    const StaticNeighbors index(dim, roadmap_.coords(), kJoinNeighbours);
    std::vector<NodeId> near;
    std::vector<double> from, to;
    std::vector<std::uint8_t> ok(1);
    for (const RosWaypoint& w : wf.waypoints) {
      // x, y (and theta for a 3-D configuration space; the heading is ignored on planar roadmaps).
      if (w.pose.size() < dim)
        fail(file, w.name,
             "expected " + std::to_string(dim) + " coordinates for this configuration space, got " +
                 std::to_string(w.pose.size()));
      const std::vector<double> q(w.pose.begin(), w.pose.begin() + std::ptrdiff_t(dim));
      index.nearest(q.data(), kJoinNeighbours, near);
      NodeId node = static_cast<NodeId>(coords.size() / dim);
      if (!near.empty() &&
          checker_->distance(q.data(), coords.data() + std::size_t(near[0]) * dim) < kSameNode) {
        node = near[0];
      } else {
        checker_->check_points(q, ok);
        if (!ok[0]) fail(file, w.name, "lies in an obstacle or outside the map");
        from.clear();
        to.clear();
        for (NodeId j : near) {
          from.insert(from.end(), q.begin(), q.end());
          to.insert(to.end(), coords.begin() + std::ptrdiff_t(std::size_t(j) * dim),
                    coords.begin() + std::ptrdiff_t((std::size_t(j) + 1) * dim));
        }
        std::vector<std::uint8_t> free(near.size());
        checker_->check_motions(from, to, free);
        bool joined = false;
        for (std::size_t j = 0; j < near.size(); ++j) {
          if (!free[j]) continue;
          edges.push_back({near[j], node,
                           static_cast<float>(checker_->distance(
                               q.data(), coords.data() + std::size_t(near[j]) * dim))});
          joined = true;
        }
        if (!joined)
          fail(file, w.name,
               "cannot be joined to the roadmap (no free straight motion to its " +
                   std::to_string(near.size()) + " nearest nodes)");
        coords.insert(coords.end(), q.begin(), q.end());
        ++added;
      }
      if (node != roadmap_.start() && std::find(fixed_.begin(), fixed_.end(), node) == fixed_.end())
        fixed_.push_back(node);
    }
  }
  if (added == 0) return;
  RoadmapProvenance provenance = roadmap_.provenance;
  roadmap_ = Roadmap(dim, std::move(coords), edges, roadmap_.start());
  roadmap_.provenance = provenance;
  score();
}

std::vector<NodeId> Workspace::with_fixed_nodes(std::vector<NodeId> drawn) const {
  if (fixed_only()) drawn.assign(1, roadmap_.start());
  for (NodeId n : fixed_)
    if (std::find(drawn.begin(), drawn.end(), n) == drawn.end()) drawn.push_back(n);
  return drawn;
}

Workspace::~Workspace() = default;

void Workspace::build_scene() {
  const std::string file = scenario_.file.string();
  if (scenario_.collision) {
    PluginRegistry registry({scenario_.plugin_paths, true, true});
    const PluginUse& use = *scenario_.collision;
    checker_ = std::make_unique<PluginCollisionChecker>(registry.find(PluginKind::collision, use.plugin, use.library),
                                                        use.name, use.options, scenario_.base_dir, use.where);
  } else {
    map_ = load_ros_map(scenario_.map);
    checker_ = std::make_unique<GridCollisionChecker>(map_->grid, GridCollisionOptions{scenario_.robot_radius,
                                                                                      scenario_.unknown_is_free, device_});
  }
  if (scenario_.start.size() != checker_->dimension()) {
    fail(file, "robot.start", "expected " + std::to_string(checker_->dimension()) + " coordinates, got " +
                                  std::to_string(scenario_.start.size()));
  }
}

void Workspace::build_roadmap() {
  const std::string file = scenario_.file.string();
  const auto* grid = dynamic_cast<const GridCollisionChecker*>(checker_.get());
  const std::string params = scenario_.strategy == "expansion" ? describe(scenario_.expansion) : describe(scenario_.batch);
  std::string source = grid ? grid->source_key() : checker_->describe();
  source += " start";
  for (double v : scenario_.start) {
    source += ' ';
    source += std::to_string(v);
  }
  if (options_.reuse_cache && !scenario_.roadmap_cache.empty() && std::filesystem::exists(scenario_.roadmap_cache)) {
    try {
      Roadmap cached = load_roadmap(scenario_.roadmap_cache);
      if (cached.provenance.source == source && cached.provenance.parameters == params &&
          cached.dimension() == checker_->dimension()) {
        roadmap_ = std::move(cached);
        from_cache_ = true;
        return;
      }
      log_info(scenario_.roadmap_cache.string() + ": built for another map or parameters; rebuilding it");
    } catch (const Error& e) {
      log_warning(std::string(e.what()) + "; rebuilding the roadmap");
    }
  }
  try {
    roadmap_ = scenario_.strategy == "expansion" ? build_expansion_roadmap(*checker_, scenario_.start, scenario_.expansion)
                                                 : build_batch_roadmap(*checker_, scenario_.start, scenario_.batch);
  } catch (const Interrupted&) {
    throw;  // not a scenario error: the caller reports it and exits with 130
  } catch (const Error& e) {
    // Builder messages name the parameter ("start: ...", "nodes: ..."); place them in the scenario.
    const std::string what = e.what();
    const std::string field = what.rfind("start:", 0) == 0 ? "robot" : "roadmap";
    throw Error(format_location(file, field, what));
  }
  roadmap_.provenance.source = source;
  if (options_.reuse_cache && !scenario_.roadmap_cache.empty()) save_roadmap(roadmap_, scenario_.roadmap_cache);
}

void Workspace::load_plugins() {
  registry_ = std::make_unique<PluginRegistry>(PluginSearchOptions{scenario_.plugin_paths, true, true});
  if (const auto* grid = dynamic_cast<const GridCollisionChecker*>(checker_.get())) {
    host_ = std::make_unique<PluginHost>(grid, scenario_.base_dir);
  } else {
    host_ = std::make_unique<PluginHost>(checker_.get(), scenario_.base_dir);
  }
  for (const PluginUse& use : scenario_.activities) {
    activities_.push_back(std::make_unique<ActivityPlugin>(registry_->find(PluginKind::activity, use.plugin, use.library),
                                                           use.name, use.options, *host_, use.where));
  }
  for (const PluginUse& use : scenario_.preferences) {
    preferences_.push_back(std::make_unique<PreferencePlugin>(
        registry_->find(PluginKind::preference, use.plugin, use.library), use.name, use.options, *host_, use.where));
  }
}

void Workspace::resolve_task() {
  const std::string file = scenario_.file.string();
  const auto& acts = scores_.activities();
  std::map<std::string, std::vector<std::size_t>> by_id;
  std::map<std::string, std::size_t> by_qualified;
  for (std::size_t i = 0; i < acts.size(); ++i) {
    by_id[acts[i].info.id].push_back(i);
    by_qualified[acts[i].qualified_id()] = i;
  }
  const auto lookup = [&](const std::string& ref, const std::string& field) -> std::size_t {
    if (auto q = by_qualified.find(ref); q != by_qualified.end()) return q->second;
    const auto it = by_id.find(ref);
    if (it == by_id.end()) {
      std::string known;
      std::size_t shown = 0;
      for (const auto& [id, _] : by_id) {
        if (shown++ == 8) {
          known += ", ...";
          break;
        }
        known += (known.empty() ? "" : ", ") + id;
      }
      fail(file, field, "unknown activity '" + ref + "' (the activity plugins provide: " + known + ")");
    }
    if (it->second.size() > 1) {
      fail(file, field, "activity '" + ref + "' is provided by several plugin instances; write it as instance:" + ref);
    }
    return it->second.front();
  };
  task_.durations.resize(acts.size());
  for (std::size_t i = 0; i < acts.size(); ++i) task_.durations[i] = acts[i].info.duration;
  for (const auto& [id, d] : scenario_.task.durations) task_.durations[lookup(id, "task.durations")] = d;
  std::vector<int> owner(acts.size(), -1);
  for (std::size_t g = 0; g < scenario_.task.groups.size(); ++g) {
    const ScenarioGroup& sg = scenario_.task.groups[g];
    const std::string field = "task.groups[" + std::to_string(g) + "].activities";
    ResolvedTask::Group group;
    group.name = sg.name;
    for (const std::string& ref : sg.activities) {
      const std::size_t a = lookup(ref, field);
      if (owner[a] >= 0) {
        fail(file, field, "activity '" + ref + "' already belongs to group '" + task_.groups[std::size_t(owner[a])].name +
                              "' (groups must be disjoint)");
      }
      if (std::find(group.activities.begin(), group.activities.end(), a) != group.activities.end()) {
        fail(file, field, "activity '" + ref + "' is listed twice");
      }
      owner[a] = static_cast<int>(g);
      group.activities.push_back(a);
    }
    group.at_least = sg.at_least ? *sg.at_least : static_cast<std::uint32_t>(group.activities.size());
    task_.groups.push_back(std::move(group));
  }
  for (std::size_t i = 0; i < scenario_.task.precedence.size(); ++i) {
    const auto& [b, a] = scenario_.task.precedence[i];
    const std::string field = "task.precedence[" + std::to_string(i) + "]";
    task_.precedence.emplace_back(lookup(b, field), lookup(a, field));
  }
  // Relevant: group members plus the predecessor closure.
  std::vector<std::uint8_t> relevant(acts.size(), 0);
  for (const auto& g : task_.groups)
    for (std::size_t a : g.activities) relevant[a] = 1;
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [before, after] : task_.precedence) {
      if (relevant[after] && !relevant[before]) relevant[before] = changed = true;
    }
  }
  for (std::size_t a = 0; a < acts.size(); ++a)
    if (relevant[a]) task_.relevant.push_back(a);
}

void Workspace::index_enabled() {
  const std::size_t n = roadmap_.size();
  const double threshold = scenario_.sampler.enable_threshold;
  std::vector<std::vector<std::uint32_t>> per_node(n);
  for (std::size_t r = 0; r < task_.relevant.size(); ++r) {
    for (const NodeValue& v : scores_.activity_nodes(task_.relevant[r])) {
      if (v.value > threshold) per_node[v.node].push_back(static_cast<std::uint32_t>(r));
    }
  }
  enabled_offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) enabled_offsets_[i + 1] = enabled_offsets_[i] + per_node[i].size();
  enabled_.reserve(enabled_offsets_[n]);
  for (auto& v : per_node) enabled_.insert(enabled_.end(), v.begin(), v.end());

  // Combined score: product of preferences times the sum of omegas (SPEC Eq. 1).
  combined_.assign(n, 0.0);
  std::vector<std::size_t> scored;
  if (scenario_.sampler.score_all_activities) {
    for (std::size_t a = 0; a < scores_.activities().size(); ++a) scored.push_back(a);
  } else {
    scored = task_.relevant;
  }
  for (std::size_t a : scored)
    for (const NodeValue& v : scores_.activity_nodes(a)) combined_[v.node] += v.value;
  for (std::size_t i = 0; i < n; ++i) combined_[i] *= scores_.preference_product(static_cast<NodeId>(i));
}

std::size_t Workspace::max_model_waypoints() const {
  const double budget = scenario_.memory_budget_mib * 1024.0 * 1024.0;
  return static_cast<std::size_t>(std::sqrt(budget / sizeof(float)));
}

TaskModel Workspace::build_model(std::span<const NodeId> nodes) const {
  TaskModel m;
  const std::size_t K = nodes.size();
  if (K > max_model_waypoints()) {
    // Checked before the K x K matrix exists: a reference run over a huge roadmap must not exhaust memory.
    fail(scenario_.file.string(), "roadmap.memory_budget_mib",
         std::to_string(K) + " waypoints need a " + std::to_string(K) + " x " + std::to_string(K) + " travel matrix of " +
             format_double(std::ceil(double(K) * double(K) * sizeof(float) / (1024.0 * 1024.0))) + " MiB, above the budget of " +
             format_double(scenario_.memory_budget_mib) + " MiB");
  }
  const auto& acts = scores_.activities();
  for (std::size_t r = 0; r < task_.relevant.size(); ++r) {
    const std::size_t a = task_.relevant[r];
    m.activities.push_back({acts[a].info.id, acts[a].info.name, task_.durations[a]});
  }
  std::vector<int> model_id(acts.size(), -1);
  for (std::size_t r = 0; r < task_.relevant.size(); ++r) model_id[task_.relevant[r]] = static_cast<int>(r);
  m.travel.resize(K * K);
  costs_->submatrix(nodes, m.travel.data());
  const float inv_speed = static_cast<float>(1.0 / scenario_.speed);
  for (float& t : m.travel) t *= inv_speed;
  m.enabled.resize(K);
  m.may_dwell.resize(K);
  m.penalty_rate.resize(K);
  for (std::size_t w = 0; w < K; ++w) {
    const auto en = enabled_at(nodes[w]);
    m.enabled[w].assign(en.begin(), en.end());
    m.may_dwell[w] = scores_.may_dwell(nodes[w]) ? 1 : 0;
    m.penalty_rate[w] = scores_.penalty_rate(nodes[w]);
  }
  for (const auto& g : task_.groups) {
    RequirementGroup rg;
    rg.name = g.name;
    for (std::size_t a : g.activities) rg.activities.push_back(static_cast<ActivityId>(model_id[a]));
    rg.at_least = g.at_least;
    m.goal.push_back(std::move(rg));
  }
  for (const auto& [b, a] : task_.precedence) {
    m.precedence.push_back({static_cast<ActivityId>(model_id[b]), static_cast<ActivityId>(model_id[a])});
  }
  m.objective = has_preferences() ? Objective::penalty_then_duration : Objective::duration;
  return m;
}

std::vector<NodeId> Workspace::candidate_nodes() const {
  std::vector<NodeId> out{roadmap_.start()};
  for (NodeId i = 0; i < roadmap_.size(); ++i) {
    if (i != roadmap_.start() && !enabled_at(i).empty() && scores_.may_dwell(i)) out.push_back(i);
  }
  return out;
}

std::string Workspace::infeasibility() const {
  const auto& acts = scores_.activities();
  const std::size_t R = task_.relevant.size();
  std::vector<std::uint8_t> somewhere(R, 0);
  for (NodeId i = 0; i < roadmap_.size(); ++i) {
    if (!scores_.may_dwell(i)) continue;
    for (std::uint32_t r : enabled_at(i)) somewhere[r] = 1;
  }
  std::vector<int> model_id(acts.size(), -1);
  for (std::size_t r = 0; r < R; ++r) model_id[task_.relevant[r]] = static_cast<int>(r);
  // Doable: enabled somewhere and every predecessor doable (cycles are not).
  std::vector<std::uint8_t> doable(R, 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t r = 0; r < R; ++r) {
      if (doable[r] || !somewhere[r]) continue;
      bool ready = true;
      for (const auto& [b, a] : task_.precedence) {
        if (std::size_t(model_id[a]) == r && !doable[std::size_t(model_id[b])]) ready = false;
      }
      if (ready) doable[r] = changed = true;
    }
  }
  for (const auto& g : task_.groups) {
    std::size_t ok = 0;
    std::string missing;
    for (std::size_t a : g.activities) {
      if (doable[std::size_t(model_id[a])]) ++ok;
      else if (missing.size() < 200) missing += (missing.empty() ? "" : ", ") + acts[a].info.name;
    }
    if (ok < g.at_least) {
      return "group '" + g.name + "' needs " + std::to_string(g.at_least) + " activities but only " +
             std::to_string(ok) + " can be done on this roadmap (not doable from any waypoint where the robot may stop: " +
             missing + ")";
    }
  }
  return {};
}

}  // namespace taws
