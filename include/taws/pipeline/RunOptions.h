#pragma once
// Everything one run of the pipeline is made from, as typed options: the map
// (or an n-D collision plugin), the robot, the roadmap and its travel costs,
// the plugin instances, the task, the sampler, the anytime loop and the
// planner. A scenario file is these options written as YAML (scenario/); C++,
// Python and ROS callers fill them directly.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "taws/anytime/AnytimeLoop.h"
#include "taws/core/Device.h"
#include "taws/paths/TravelCosts.h"
#include "taws/planners/PlannerFactory.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginSpec.h"
#include "taws/roadmap/RoadmapBuilder.h"
#include "taws/sampling/WaypointSampler.h"
#include "taws/task/TaskSpec.h"

namespace taws {

struct RobotOptions {
  std::string name = "kenny";  // the robot object in PDDL and POPF plans (ROSPlan's demo name)
  std::vector<double> start;   // metres, or a configuration of a plugin C-space
  double radius = 0.0;         // inflates obstacles
  double speed = 1.0;          // m/s: travel time = roadmap cost / speed
  bool unknown_is_free = false;
};

// Task-aware densification: up to `nodes` extra roadmap nodes where a task
// activity is enabled at no node yet (0 = off), from at most `draws` samples.
struct DensifyOptions {
  std::size_t nodes = 200;
  std::size_t draws = std::size_t(1) << 17;
};

// Fixed waypoints from a ROSPlan waypoint file, each joined to the roadmap as a node of its own.
enum class WaypointMode { force, only };  // force: in every sample | only: these alone, no sampling
const char* to_string(WaypointMode mode);
std::optional<WaypointMode> parse_waypoint_mode(std::string_view text);  // "force" | "only"

struct FixedWaypointOptions {
  std::filesystem::path file;  // empty: none
  WaypointMode mode = WaypointMode::force;
};

struct PluginSetOptions {
  std::vector<std::filesystem::path> paths;  // extra plugin files or folders, searched first
  bool use_environment = true;               // TAWS_PLUGIN_PATH
  bool use_builtin = true;                   // the built-in plugin folder
  PluginCallPolicy calls;                    // the limit on each plugin callback
};

struct RunOptions {
  std::string origin = "options";        // names these options in messages (the scenario file)
  std::filesystem::path base_dir = ".";  // relative paths inside plugin options resolve against this
  std::filesystem::path map;             // ROS map YAML (empty when a collision plugin defines the space)
  std::optional<PluginSpec> collision;   // an n-D collision back end plugin instead of the map
  RobotOptions robot;
  RoadmapOptions roadmap;
  DensifyOptions densify;
  std::filesystem::path roadmap_cache;  // optional: reused when map, start and parameters match
  ApspMethod apsp = ApspMethod::automatic;
  double memory_budget_mib = 4096;
  // Where all-pairs costs, grid segment checks and scoring by host primitives run.
  DeviceRequest device = DeviceRequest::automatic;
  PluginSetOptions plugins;
  std::vector<PluginSpec> activities;
  std::vector<PluginSpec> preferences;
  TaskSpec task;
  SamplerOptions sampler;
  AnytimeOptions anytime;
  PlannerOptions planner;
  FixedWaypointOptions waypoints;
};

}  // namespace taws
