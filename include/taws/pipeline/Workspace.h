#pragma once
// The pipeline: one run assembled from typed options (RunOptions), stage by
// stage — map and collision scene, roadmap (or its cache), plugin instances,
// node scores, the task resolved against their activities, task-aware
// densification, fixed waypoints, all-pairs travel costs — into a TaskSpace
// the anytime loop, the baselines and the refinement read.
//
// Each stage is also a function of its own (below), and a caller may bring
// any part it already has (WorkspaceParts): its own collision scene, a
// roadmap and its costs reused for many tasks, its own plugin instances.
// Build phases are timed from the moment the workspace starts, so solution
// time stamps include the roadmap build.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "taws/anytime/AnytimeLoop.h"
#include "taws/anytime/TaskSpace.h"
#include "taws/collision/CollisionChecker.h"
#include "taws/core/Device.h"
#include "taws/core/StopToken.h"
#include "taws/core/Stopwatch.h"
#include "taws/map/MapIO.h"
#include "taws/paths/TravelCosts.h"
#include "taws/pddl/PddlWriter.h"
#include "taws/pipeline/RunOptions.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/RoadmapScores.h"
#include "taws/roadmap/Roadmap.h"

namespace taws {

// ---------------------------------------------------------------- stages --

// The configuration space: a ROS map and its grid scene, or a collision plugin.
struct Scene {
  std::shared_ptr<const RosMap> map;  // null for a plugin C-space
  std::shared_ptr<const CollisionChecker> checker;
};
// Throws Error naming options.origin and the field (map, collision, robot.start).
Scene load_scene(const RunOptions& options, DeviceKind device);

// What identifies a roadmap built on `checker` from `start` (the cache key's first half).
std::string roadmap_source(const CollisionChecker& checker, std::span<const double> start);

// The roadmap of options.roadmap on `checker` from options.robot.start:
// loaded from options.roadmap_cache when `use_cache` and it was built for the
// same map, start and parameters, else built (and saved there when `use_cache`).
Roadmap load_or_build_roadmap(const CollisionChecker& checker, const RunOptions& options, const StopToken& stop,
                              bool use_cache = true, bool* from_cache = nullptr);

// The plugin instances of a run and the host they query, which outlives them.
class PluginSet {
 public:
  // Loads options.activities and options.preferences for `checker` (a grid
  // scene gives plugins the map and line of sight; any other space its bounds).
  PluginSet(const RunOptions& options, const CollisionChecker& checker);
  ~PluginSet();
  const PluginHost& host() const { return *host_; }
  const std::vector<std::unique_ptr<ActivityPlugin>>& activities() const { return activities_; }
  const std::vector<std::unique_ptr<PreferencePlugin>>& preferences() const { return preferences_; }
  std::vector<const ActivityPlugin*> activity_views() const;
  std::vector<const PreferencePlugin*> preference_views() const;

 private:
  std::unique_ptr<PluginRegistry> registry_;
  std::unique_ptr<PluginHost> host_;
  std::vector<std::unique_ptr<ActivityPlugin>> activities_;
  std::vector<std::unique_ptr<PreferencePlugin>> preferences_;
};

// Every node of `roadmap` scored by the plugins (on `device` where the
// plugins allow it).
RoadmapScores score_roadmap(const Roadmap& roadmap, const PluginSet& plugins, DeviceKind device,
                            const StopToken& stop = {});

// The scored activities as the task refers to them.
std::vector<ActivityName> activity_names(const RoadmapScores& scores);

// ------------------------------------------------------------- workspace --

struct WorkspaceOptions {
  bool reuse_cache = true;  // use (and write) options.roadmap_cache
};

// Parts a caller brings; the workspace builds those left empty. `costs` must
// be over `roadmap`, and is used only when the workspace keeps that roadmap as
// it is (densification or fixed waypoints that add nodes make a new one).
struct WorkspaceParts {
  Scene scene;
  std::shared_ptr<const Roadmap> roadmap;
  std::shared_ptr<const TravelCosts> costs;
  std::shared_ptr<const PluginSet> plugins;
};

class Workspace {
 public:
  // Builds every stage from `options`. `stop` interrupts the long stages
  // (Interrupted); a plugin call over its limit stops them too.
  explicit Workspace(RunOptions options, const StopToken& stop = {}, WorkspaceOptions workspace = {},
                     WorkspaceParts parts = {});
  ~Workspace();
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  const RunOptions& options() const { return options_; }
  const Stopwatch& clock() const { return clock_; }
  // Where the batch kernels run (options.device, resolved when the workspace was created).
  DeviceKind device() const { return device_; }
  // Seconds of the build phases (roadmap, apsp, scoring).
  const PhaseTimes& phases() const { return phases_; }

  const RosMap* map() const { return scene_.map.get(); }
  const CollisionChecker& checker() const { return *scene_.checker; }
  const Roadmap& roadmap() const { return *roadmap_; }
  const TravelCosts& costs() const { return *costs_; }
  const RoadmapScores& scores() const { return *scores_; }
  const ResolvedTask& task() const { return task_; }
  const PluginSet& plugins() const { return *plugins_; }
  const TaskSpace& space() const { return *space_; }
  bool has_preferences() const { return space_->has_preferences(); }
  bool roadmap_from_cache() const { return from_cache_; }
  // Nodes added by task-aware densification.
  std::size_t densified_nodes() const { return densified_; }
  // Fixed waypoints (options.waypoints) as roadmap nodes, in file order; never the start.
  const std::vector<NodeId>& fixed_nodes() const { return space_->fixed_nodes(); }
  // The parts another workspace may reuse (same map and roadmap, another task).
  WorkspaceParts parts() const { return {scene_, roadmap_, costs_, plugins_}; }

  // Stops once the caller's token says so or a plugin call overran its limit.
  const StopToken& stop_token() const { return stop_; }
  // The PDDL names of this run: the robot and each model activity's action.
  PddlVocabulary pddl_vocabulary() const;

 private:
  void densify();
  void add_fixed_waypoints();
  void rescore();

  RunOptions options_;
  Stopwatch clock_;
  DeviceKind device_ = DeviceKind::cpu;
  StopToken stop_;
  PhaseTimes phases_;
  Scene scene_;
  std::shared_ptr<const Roadmap> roadmap_;
  std::shared_ptr<const TravelCosts> costs_;
  std::shared_ptr<const PluginSet> plugins_;
  std::shared_ptr<const RoadmapScores> scores_;
  ResolvedTask task_;
  std::vector<NodeId> fixed_;
  bool from_cache_ = false;
  std::size_t densified_ = 0;
  std::unique_ptr<TaskSpace> space_;
};

}  // namespace taws
