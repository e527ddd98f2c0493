#include "taws/pipeline/Workspace.h"

#include <algorithm>
#include <cmath>

#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/EnumNames.h"
#include "taws/core/Error.h"
#include "taws/core/Files.h"
#include "taws/core/Log.h"
#include "taws/core/Random.h"
#include "taws/pddl/WaypointFile.h"
#include "taws/roadmap/NearestNeighbors.h"
#include "taws/roadmap/RoadmapBuilder.h"
#include "taws/roadmap/RoadmapIO.h"

namespace taws {

namespace {

constexpr EnumName<WaypointMode> kWaypointModes[] = {{WaypointMode::force, "force"}, {WaypointMode::only, "only"}};

// Nodes a new node (densification, a fixed waypoint) is joined to.
constexpr std::size_t kJoinNeighbours = 10;

template <class Plugin>
std::vector<const Plugin*> views(const std::vector<std::unique_ptr<Plugin>>& plugins) {
  std::vector<const Plugin*> out;
  for (const auto& x : plugins) out.push_back(x.get());
  return out;
}

// A roadmap with nodes and edges added, keeping the provenance of the one it extends.
std::shared_ptr<const Roadmap> extended(const Roadmap& base, std::vector<double> coords,
                                        const std::vector<Edge>& edges) {
  auto out = std::make_shared<Roadmap>(base.dimension(), std::move(coords), edges, base.start());
  out->provenance = base.provenance;
  return out;
}

// Edges joining configuration q to those of `near` it reaches by a valid straight motion.
std::vector<Edge> join(const CollisionChecker& checker, const double* q, NodeId id, const std::vector<NodeId>& near,
                       const std::vector<double>& coords, std::size_t dim) {
  std::vector<double> from(near.size() * dim), to;
  for (std::size_t j = 0; j < near.size(); ++j) {
    std::copy_n(q, dim, from.begin() + std::ptrdiff_t(j * dim));
    to.insert(to.end(), coords.begin() + std::ptrdiff_t(std::size_t(near[j]) * dim),
              coords.begin() + std::ptrdiff_t((std::size_t(near[j]) + 1) * dim));
  }
  std::vector<std::uint8_t> ok(near.size());
  checker.check_motions(from, to, ok);
  std::vector<Edge> out;
  for (std::size_t j = 0; j < near.size(); ++j) {
    if (!ok[j] || near[j] >= id) continue;
    out.push_back({near[j], id, static_cast<float>(checker.distance(q, coords.data() + std::size_t(near[j]) * dim))});
  }
  return out;
}

}  // namespace

const char* to_string(WaypointMode mode) {
  return enum_text<WaypointMode>(kWaypointModes, mode);
}
std::optional<WaypointMode> parse_waypoint_mode(std::string_view t) {
  return enum_parse<WaypointMode>(kWaypointModes, t);
}

// ------------------------------------------------------------------ stages --

Scene load_scene(const RunOptions& o, DeviceKind device) {
  Scene scene;
  if (o.collision) {
    PluginRegistry registry({o.plugins.paths, o.plugins.use_environment, o.plugins.use_builtin});
    const PluginSpec& spec = *o.collision;
    scene.checker = std::make_shared<PluginCollisionChecker>(
        registry.find(PluginKind::collision, spec.plugin, spec.library, spec.where), spec.instance_name(), spec.options,
        o.base_dir, spec.where, o.plugins.calls);
  } else {
    if (o.map.empty()) fail(o.origin, "map", "missing, expected a ROS map YAML (or a collision plugin)");
    auto map = std::make_shared<RosMap>(load_ros_map(o.map));
    scene.checker = std::make_shared<GridCollisionChecker>(
        map->grid, GridCollisionOptions{o.robot.radius, o.robot.unknown_is_free, device});
    scene.map = std::move(map);
  }
  if (o.robot.start.size() != scene.checker->dimension()) {
    fail(o.origin, "robot.start",
         "expected " + std::to_string(scene.checker->dimension()) + " coordinates, got " +
             std::to_string(o.robot.start.size()));
  }
  return scene;
}

std::string roadmap_source(const CollisionChecker& checker, std::span<const double> start) {
  const auto* grid = dynamic_cast<const GridCollisionChecker*>(&checker);
  std::string source = grid ? grid->source_key() : checker.describe();
  source += " start";
  for (double v : start) {
    source += ' ';
    source += std::to_string(v);
  }
  return source;
}

Roadmap load_or_build_roadmap(const CollisionChecker& checker, const RunOptions& o, const StopToken& stop,
                              bool use_cache, bool* from_cache) {
  if (from_cache) *from_cache = false;
  const std::string params = describe(o.roadmap);
  const std::string source = roadmap_source(checker, o.robot.start);
  const std::filesystem::path& cache = o.roadmap_cache;
  if (use_cache && !cache.empty() && is_stream_output(cache)) {
    // A device, a FIFO or a standard stream is never a cache: neither read nor written.
    std::string why = "'";  // built by appending: GCC 12 warns falsely on "'" + string (-Wrestrict)
    why.append(cache.string()).append("' is not a regular file; the roadmap is not cached");
    log_warning(format_location(o.origin, "roadmap.cache", why));
    use_cache = false;
  }
  if (use_cache && !cache.empty() && std::filesystem::exists(cache)) {
    try {
      Roadmap cached = load_roadmap(cache);
      if (cached.provenance.source == source && cached.provenance.parameters == params &&
          cached.dimension() == checker.dimension()) {
        if (from_cache) *from_cache = true;
        return cached;
      }
      log_info(cache.string() + ": built for another map or parameters; rebuilding it");
    } catch (const Error& e) {
      log_warning(std::string(e.what()) + "; rebuilding the roadmap");
    }
  }
  Roadmap roadmap;
  try {
    roadmap = build_roadmap(checker, o.robot.start, o.roadmap, stop);
  } catch (const Interrupted&) {
    throw;  // not an options error: the caller reports it
  } catch (const Error& e) {
    // Builder messages name the parameter ("start: ...", "nodes: ..."); place them in the options.
    const std::string what = e.what();
    const std::string field = what.rfind("start:", 0) == 0 ? "robot" : "roadmap";
    throw Error(format_location(o.origin, field, what));
  }
  roadmap.provenance.source = source;
  if (use_cache && !cache.empty()) save_roadmap(roadmap, cache);
  return roadmap;
}

PluginSet::PluginSet(const RunOptions& o, const CollisionChecker& checker)
    : registry_(std::make_unique<PluginRegistry>(
          PluginSearchOptions{o.plugins.paths, o.plugins.use_environment, o.plugins.use_builtin})) {
  if (const auto* grid = dynamic_cast<const GridCollisionChecker*>(&checker)) {
    host_ = std::make_unique<PluginHost>(grid, o.base_dir, o.plugins.calls);
  } else {
    host_ = std::make_unique<PluginHost>(&checker, o.base_dir, o.plugins.calls);
  }
  for (const PluginSpec& spec : o.activities) {
    activities_.push_back(
        std::make_unique<ActivityPlugin>(registry_->find(PluginKind::activity, spec.plugin, spec.library, spec.where),
                                         spec.instance_name(), spec.options, *host_, spec.where));
  }
  for (const PluginSpec& spec : o.preferences) {
    preferences_.push_back(std::make_unique<PreferencePlugin>(
        registry_->find(PluginKind::preference, spec.plugin, spec.library, spec.where), spec.instance_name(),
        spec.options, *host_, spec.where));
  }
}

PluginSet::~PluginSet() {
  // The instances before the host they query.
  activities_.clear();
  preferences_.clear();
}

std::vector<const ActivityPlugin*> PluginSet::activity_views() const {
  return views(activities_);
}
std::vector<const PreferencePlugin*> PluginSet::preference_views() const {
  return views(preferences_);
}

RoadmapScores score_roadmap(const Roadmap& roadmap, const PluginSet& plugins, DeviceKind device,
                            const StopToken& stop) {
  // On the GPU the instances with host-evaluated primitives are scored by its kernels.
  return RoadmapScores::compute(roadmap, plugins.activity_views(), plugins.preference_views(), device, stop);
}

std::vector<ActivityName> activity_names(const RoadmapScores& scores) {
  std::vector<ActivityName> out;
  for (const ScoredActivity& a : scores.activities())
    out.push_back({a.info.id, a.qualified_id(), a.info.name, a.info.duration});
  return out;
}

// --------------------------------------------------------------- workspace --

Workspace::Workspace(RunOptions options, const StopToken& stop, WorkspaceOptions ws, WorkspaceParts parts)
    : options_(std::move(options)) {
  device_ = resolve_device(options_.device, options_.origin + ": device");
  Stopwatch phase;
  scene_ = parts.scene.checker ? std::move(parts.scene) : load_scene(options_, device_);
  if (parts.roadmap) {
    roadmap_ = std::move(parts.roadmap);
  } else {
    roadmap_ = std::make_shared<const Roadmap>(
        load_or_build_roadmap(*scene_.checker, options_, stop, ws.reuse_cache, &from_cache_));
  }
  phases_.roadmap = phase.seconds();
  phase.restart();
  plugins_ = parts.plugins ? std::move(parts.plugins) : std::make_shared<const PluginSet>(options_, *scene_.checker);
  // From here on a plugin call over its limit stops the run too.
  stop_ = stop.combined(plugins_->host().stop_token());
  rescore();
  task_ = resolve_task(options_.task, activity_names(*scores_), options_.origin);
  phases_.scoring = phase.seconds();
  phase.restart();
  const Roadmap* before = roadmap_.get();
  densify();
  add_fixed_waypoints();
  phases_.roadmap += phase.seconds();
  phase.restart();
  if (!(parts.costs && roadmap_.get() == before && &parts.costs->roadmap() == before)) {
    TravelCostOptions topt;
    topt.method = options_.apsp;
    topt.memory_budget_bytes = static_cast<std::size_t>(options_.memory_budget_mib * 1024.0 * 1024.0);
    topt.device = device_;
    costs_ = std::make_shared<const TravelCosts>(*roadmap_, topt, stop_.without_deadline());
  } else {
    costs_ = std::move(parts.costs);
  }
  phases_.apsp = phase.seconds();
  phase.restart();
  TaskSpace::Parts sp;
  sp.checker = scene_.checker.get();
  sp.roadmap = roadmap_.get();
  sp.costs = costs_.get();
  sp.activity_plugins = plugins_->activity_views();
  sp.preference_plugins = plugins_->preference_views();
  sp.scores = scores_.get();
  sp.task = &task_;
  sp.fixed_nodes = fixed_;
  sp.fixed_only = !options_.waypoints.file.empty() && options_.waypoints.mode == WaypointMode::only;
  sp.speed = options_.robot.speed;
  sp.enable_threshold = options_.sampler.enable_threshold;
  sp.score_activities = options_.sampler.score_activities;
  sp.memory_budget_mib = options_.memory_budget_mib;
  sp.origin = options_.origin;
  sp.clock = clock_;
  space_ = std::make_unique<TaskSpace>(std::move(sp));
  phases_.scoring += phase.seconds();
}

Workspace::~Workspace() = default;

void Workspace::rescore() {
  scores_ =
      std::make_shared<const RoadmapScores>(score_roadmap(*roadmap_, *plugins_, device_, stop_.without_deadline()));
}

PddlVocabulary Workspace::pddl_vocabulary() const {
  PddlVocabulary v;
  v.robot = options_.robot.name;
  for (std::size_t a : task_.relevant) {
    const ScoredActivity& act = scores_->activities()[a];
    v.actions.push_back(options_.activities[act.plugin].action());
  }
  return v;
}

void Workspace::densify() {
  if (options_.densify.nodes == 0) return;
  const RoadmapScores& scores = *scores_;
  const CollisionChecker& checker = *scene_.checker;
  const double threshold = options_.sampler.enable_threshold;
  const std::size_t R = task_.relevant.size();
  std::vector<std::uint8_t> covered(R, 0);
  for (std::size_t r = 0; r < R; ++r) {
    for (const NodeValue& v : scores.activity_nodes(task_.relevant[r])) {
      if (v.value > threshold && scores.may_dwell(v.node)) {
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
  const std::size_t dim = roadmap_->dimension();
  const Bounds& bounds = checker.bounds();
  std::vector<double> coords = roadmap_->coords();
  std::vector<Edge> edges = roadmap_->edges();
  Rng rng = Rng::stream(options_.sampler.seed, 0x64656e73ULL);  // "dens"
  std::vector<double> block(kBatch * dim);
  std::vector<std::uint8_t> valid(kBatch);
  std::vector<float> values;
  std::vector<NodeId> near;
  std::size_t added = 0;
  for (std::size_t drawn = 0; missing > 0 && added < options_.densify.nodes && drawn < options_.densify.draws;
       drawn += kBatch) {
    stop_.without_deadline().throw_if_stopped();
    for (std::size_t i = 0; i < kBatch; ++i)
      for (std::size_t d = 0; d < dim; ++d) block[i * dim + d] = rng.uniform(bounds.lower[d], bounds.upper[d]);
    checker.check_points(block, valid);
    std::vector<double> configs;
    for (std::size_t i = 0; i < kBatch; ++i)
      if (valid[i])
        configs.insert(configs.end(), block.begin() + std::ptrdiff_t(i * dim),
                       block.begin() + std::ptrdiff_t((i + 1) * dim));
    const std::size_t m = configs.size() / dim;
    if (m == 0) continue;
    // Hard preferences first: only places where the robot may stop count.
    std::vector<std::uint8_t> allowed(m, 1);
    for (const auto& pref : plugins_->preferences()) {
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
      const ScoredActivity& act = scores.activities()[task_.relevant[r]];
      const ActivityPlugin& plugin = *plugins_->activities()[act.plugin];
      std::size_t index = 0;
      while (plugin.activities()[index].id != act.info.id) ++index;
      values.resize(m);
      plugin.evaluate(configs, dim, index, 1, values.data(), m);
      for (std::size_t i = 0; i < m; ++i)
        if (allowed[i] && values[i] > threshold) enables[i].push_back(static_cast<std::uint32_t>(r));
    }
    const StaticNeighbors index(dim, coords, kJoinNeighbours);
    for (std::size_t i = 0; i < m && missing > 0 && added < options_.densify.nodes; ++i) {
      bool useful = false;
      for (std::uint32_t r : enables[i]) useful = useful || !covered[r];
      if (!useful) continue;
      const double* q = configs.data() + i * dim;
      index.nearest(q, kJoinNeighbours, near);
      const auto id = static_cast<NodeId>(coords.size() / dim);
      const std::vector<Edge> joined = join(checker, q, id, near, coords, dim);
      if (joined.empty()) continue;
      edges.insert(edges.end(), joined.begin(), joined.end());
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
  roadmap_ = extended(*roadmap_, std::move(coords), edges);
  densified_ = added;
  rescore();
}

// Fixed waypoints become nodes of their own joined to their nearest roadmap
// nodes (snapping them would move a waypoint the user placed on purpose); one
// that coincides with a node is that node.
void Workspace::add_fixed_waypoints() {
  if (options_.waypoints.file.empty()) return;
  const std::string file = options_.waypoints.file.string();
  const WaypointFile wf = load_waypoint_file(options_.waypoints.file);
  constexpr double kSameNode = 1e-9;
  const CollisionChecker& checker = *scene_.checker;
  const std::size_t dim = roadmap_->dimension();
  std::vector<double> coords = roadmap_->coords();
  std::vector<Edge> edges = roadmap_->edges();
  std::size_t added = 0;
  {
    // Over the roadmap as it was (the index must be gone before roadmap_ is replaced).
    const StaticNeighbors index(dim, roadmap_->coords(), kJoinNeighbours);
    std::vector<NodeId> near;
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
      if (!near.empty() && checker.distance(q.data(), coords.data() + std::size_t(near[0]) * dim) < kSameNode) {
        node = near[0];
      } else {
        checker.check_points(q, ok);
        if (!ok[0]) fail(file, w.name, "lies in an obstacle or outside the map");
        // Joined to the roadmap's own nodes (the index holds no added waypoint).
        std::vector<Edge> joined = join(checker, q.data(), NodeId(-1), near, coords, dim);
        for (Edge& e : joined) e.b = node;
        if (joined.empty())
          fail(file, w.name,
               "cannot be joined to the roadmap (no free straight motion to its " + std::to_string(near.size()) +
                   " nearest nodes)");
        edges.insert(edges.end(), joined.begin(), joined.end());
        coords.insert(coords.end(), q.begin(), q.end());
        ++added;
      }
      if (node != roadmap_->start() && std::find(fixed_.begin(), fixed_.end(), node) == fixed_.end())
        fixed_.push_back(node);
    }
  }
  if (added == 0) return;
  roadmap_ = extended(*roadmap_, std::move(coords), edges);
  rescore();
}

}  // namespace taws
