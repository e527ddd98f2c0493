#pragma once
// Everything a run computes once from a scenario and then shares read-only:
// the map and collision scene, the roadmap, its all-pairs travel costs, the
// plugin instances, the node scores, and the task resolved against the
// plugins' activities. Each phase is timed from the moment the workspace
// starts, so solution time stamps include the roadmap build.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "taws/collision/CollisionChecker.h"
#include "taws/core/Device.h"
#include "taws/core/Stopwatch.h"
#include "taws/map/MapIO.h"
#include "taws/paths/TravelCosts.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/RoadmapScores.h"
#include "taws/roadmap/Roadmap.h"
#include "taws/scenario/Scenario.h"
#include "taws/task/TaskModel.h"

namespace taws {

struct PhaseTimes {
  double roadmap = 0.0;
  double apsp = 0.0;
  double scoring = 0.0;
  double sampling = 0.0;
  double planning = 0.0;
};

// The scenario's task over the scored activities (indices into scores.activities()).
struct ResolvedTask {
  struct Group {
    std::string name;
    std::vector<std::size_t> activities;
    std::uint32_t at_least = 0;
  };
  std::vector<Group> groups;
  std::vector<std::pair<std::size_t, std::size_t>> precedence;
  // The activities a plan may need (group members and their predecessors), ascending.
  std::vector<std::size_t> relevant;
  std::vector<double> durations;  // per scored activity, overrides applied
};

struct WorkspaceOptions {
  bool reuse_cache = true;          // use (and write) scenario.roadmap.cache
};

class Workspace {
 public:
  explicit Workspace(Scenario scenario, WorkspaceOptions options = {});
  ~Workspace();

  const Scenario& scenario() const { return scenario_; }
  const Stopwatch& clock() const { return clock_; }
  // Where the batch kernels run (the scenario's device, resolved when the workspace was created).
  DeviceKind device() const { return device_; }
  const PhaseTimes& phases() const { return phases_; }
  PhaseTimes& phases() { return phases_; }

  const RosMap* map() const { return map_ ? &*map_ : nullptr; }
  const CollisionChecker& checker() const { return *checker_; }
  const Roadmap& roadmap() const { return roadmap_; }
  const TravelCosts& costs() const { return *costs_; }
  const RoadmapScores& scores() const { return scores_; }
  const ResolvedTask& task() const { return task_; }
  const std::vector<std::unique_ptr<ActivityPlugin>>& activity_plugins() const { return activities_; }
  const std::vector<std::unique_ptr<PreferencePlugin>>& preference_plugins() const { return preferences_; }
  bool has_preferences() const { return !scores_.preferences().empty(); }
  bool roadmap_from_cache() const { return from_cache_; }
  // Nodes added by task-aware densification.
  std::size_t densified_nodes() const { return densified_; }

  // Scores other configurations (a roadmap of this space, edges or not) with the
  // scenario's plugins, on the CPU, exactly as the roadmap's nodes were scored.
  RoadmapScores score_points(const Roadmap& points) const;

  // Combined score of every node (SPEC Eq. 1) over the task's or all activities.
  const std::vector<double>& combined_score() const { return combined_; }
  // Per node, the relevant activities it enables (indices into task().relevant), ascending.
  std::span<const std::uint32_t> enabled_at(NodeId node) const {
    return {enabled_.data() + enabled_offsets_[node], enabled_.data() + enabled_offsets_[node + 1]};
  }

  // The task model over `nodes` (the first must be the start node).
  TaskModel build_model(std::span<const NodeId> nodes) const;
  // Most waypoints whose K x K travel matrix fits roadmap.memory_budget_mib;
  // build_model refuses more.
  std::size_t max_model_waypoints() const;
  // Every node that can host a relevant activity, after the start: the
  // waypoints of the whole-roadmap reference model.
  std::vector<NodeId> candidate_nodes() const;
  // Fixed waypoints (scenario `waypoints:`) as roadmap nodes, in file order; never the start.
  const std::vector<NodeId>& fixed_nodes() const { return fixed_; }
  // Mode only: the fixed waypoints are the whole sample (no sampling).
  bool fixed_only() const { return !scenario_.waypoints.file.empty() && scenario_.waypoints.mode == "only"; }
  // A sample with the fixed waypoints: `drawn` plus those it lacks (force), or start + fixed (only).
  std::vector<NodeId> with_fixed_nodes(std::vector<NodeId> drawn) const;
  // Empty when the task can be done on this roadmap; otherwise why not
  // (an activity enabled at no node where the robot may stop, a precedence cycle, ...).
  std::string infeasibility() const;

 private:
  void build_scene();
  void build_roadmap();
  void load_plugins();
  void resolve_task();
  void densify();
  void add_fixed_waypoints();
  void score();
  void index_enabled();

  Scenario scenario_;
  WorkspaceOptions options_;
  DeviceKind device_ = DeviceKind::cpu;
  Stopwatch clock_;
  PhaseTimes phases_;
  std::optional<RosMap> map_;
  std::unique_ptr<CollisionChecker> checker_;
  Roadmap roadmap_;
  bool from_cache_ = false;
  std::size_t densified_ = 0;
  std::vector<NodeId> fixed_;
  std::unique_ptr<TravelCosts> costs_;
  std::unique_ptr<PluginRegistry> registry_;
  std::unique_ptr<PluginHost> host_;
  std::vector<std::unique_ptr<ActivityPlugin>> activities_;
  std::vector<std::unique_ptr<PreferencePlugin>> preferences_;
  RoadmapScores scores_;
  ResolvedTask task_;
  std::vector<double> combined_;
  std::vector<std::uint64_t> enabled_offsets_;
  std::vector<std::uint32_t> enabled_;
};

}  // namespace taws
