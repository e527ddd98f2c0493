#pragma once
// The read-only world one run plans in: the collision scene, the roadmap and
// its all-pairs travel costs, the plugin instances and the scores they gave
// every node, and the task resolved against their activities. Built once (by
// the pipeline, or by a caller from parts of its own) and shared by the TAWS
// loop, the baselines and the refinement, which only read it. It owns nothing
// but the per-node index of enabled activities and the combined score; the
// parts it points to must outlive it.
#include <span>
#include <string>
#include <vector>

#include "taws/collision/CollisionChecker.h"
#include "taws/core/Stopwatch.h"
#include "taws/paths/TravelCosts.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/RoadmapScores.h"
#include "taws/roadmap/Roadmap.h"
#include "taws/sampling/WaypointSampler.h"
#include "taws/task/TaskModel.h"
#include "taws/task/TaskSpec.h"

namespace taws {

class TaskSpace {
 public:
  struct Parts {
    const CollisionChecker* checker = nullptr;
    const Roadmap* roadmap = nullptr;
    const TravelCosts* costs = nullptr;  // over `roadmap`
    std::vector<const ActivityPlugin*> activity_plugins;
    std::vector<const PreferencePlugin*> preference_plugins;
    const RoadmapScores* scores = nullptr;  // of `roadmap` by those plugins
    const ResolvedTask* task = nullptr;     // over scores->activities()
    // Fixed waypoints as roadmap nodes, in file order, never the start.
    std::vector<NodeId> fixed_nodes;
    bool fixed_only = false;        // they are the whole sample (WaypointMode::only)
    double speed = 1.0;             // m/s: travel time = roadmap cost / speed
    double enable_threshold = 0.0;  // omega above this enables an activity
    ScoredActivities score_activities = ScoredActivities::task;
    double memory_budget_mib = 4096;  // for the K x K travel matrix of a model
    std::string origin = "options";   // names the options in messages (a scenario file)
    Stopwatch clock;                  // when the run started: solution time stamps count from here
  };
  // Throws Error when a part is missing or the parts do not fit together.
  explicit TaskSpace(Parts parts);

  const CollisionChecker& checker() const { return *p_.checker; }
  const Roadmap& roadmap() const { return *p_.roadmap; }
  const TravelCosts& costs() const { return *p_.costs; }
  const RoadmapScores& scores() const { return *p_.scores; }
  const ResolvedTask& task() const { return *p_.task; }
  const std::vector<const ActivityPlugin*>& activity_plugins() const { return p_.activity_plugins; }
  const std::vector<const PreferencePlugin*>& preference_plugins() const { return p_.preference_plugins; }
  bool has_preferences() const { return !p_.scores->preferences().empty(); }
  double speed() const { return p_.speed; }
  double enable_threshold() const { return p_.enable_threshold; }
  const std::string& origin() const { return p_.origin; }
  const Stopwatch& clock() const { return p_.clock; }

  // Scores other configurations (a roadmap of this space, edges or not) with
  // the same plugins, on the CPU, exactly as the roadmap's nodes were scored.
  RoadmapScores score_points(const Roadmap& points) const;

  // Combined score of every node (SPEC Eq. 1) over the task's or all activities.
  const std::vector<double>& combined_score() const { return combined_; }
  // Per node, the relevant activities it enables (indices into task().relevant), ascending.
  std::span<const std::uint32_t> enabled_at(NodeId node) const {
    return {enabled_.data() + enabled_offsets_[node], enabled_.data() + enabled_offsets_[node + 1]};
  }

  // The task model over `nodes` (the first must be the start node).
  TaskModel build_model(std::span<const NodeId> nodes) const;
  // Most waypoints whose K x K travel matrix fits the memory budget; build_model refuses more.
  std::size_t max_model_waypoints() const;
  // Every node that can host a relevant activity, after the start: the
  // waypoints of the whole-roadmap reference model.
  std::vector<NodeId> candidate_nodes() const;
  const std::vector<NodeId>& fixed_nodes() const { return p_.fixed_nodes; }
  // Mode only: the fixed waypoints are the whole sample (no sampling).
  bool fixed_only() const { return p_.fixed_only; }
  // A sample with the fixed waypoints: `drawn` plus those it lacks (force), or start + fixed (only).
  std::vector<NodeId> with_fixed_nodes(std::vector<NodeId> drawn) const;
  // Empty when the task can be done on this roadmap; otherwise why not
  // (an activity enabled at no node where the robot may stop, a precedence cycle, ...).
  std::string infeasibility() const;

 private:
  Parts p_;
  std::vector<double> combined_;
  std::vector<std::uint64_t> enabled_offsets_;
  std::vector<std::uint32_t> enabled_;
};

}  // namespace taws
