#pragma once
// A scenario file (YAML) holds everything one `taws plan` run needs: the map,
// the robot, the roadmap, the plugins, the task, the sampler, the anytime loop,
// the planner and the outputs. Every field is validated with messages naming
// the file and the field. See the README for a complete example.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "taws/roadmap/RoadmapBuilder.h"

namespace taws {

struct PluginUse {
  std::string plugin;                // template name, e.g. "ring"
  std::string name;                  // instance name (default: the template name)
  std::filesystem::path library;     // optional explicit library file
  YAML::Node options;                // validated later against the plugin's declarations
  std::string where;                 // "FILE: activities[2]" for messages
  std::string pddl_action;           // activity plugins: the PDDL action of their activities (default do_<plugin>)
};

struct ScenarioGroup {
  std::string name;
  std::vector<std::string> activities;  // activity ids ("id" or "instance:id")
  std::optional<std::uint32_t> at_least;  // default: all
};

struct ScenarioTask {
  std::vector<ScenarioGroup> groups;
  std::vector<std::pair<std::string, std::string>> precedence;  // (before, after)
  std::vector<std::pair<std::string, double>> durations;        // overrides, by activity id
};

struct SamplerSettings {
  double separation_radius = 0.5;
  double suppression = 0.0;
  bool score_all_activities = false;  // false: only the task's activities shape the score
  double enable_threshold = 0.0;      // omega above this enables an activity at a waypoint
  bool uniform_fallback = false;
  std::uint64_t seed = 1;
};

struct AnytimeSettings {
  std::size_t initial_size = 1;
  std::size_t step = 4;
  double call_limit = 10.0;   // seconds per planner call
  double time_limit = 600.0;  // seconds in total, roadmap build included
  bool stop_when_optimal = true;
  // Once draws cannot grow (every drawable node is drawn), stop after this many
  // planner calls without a better plan; 0 = run to the time limit.
  std::size_t stagnation_calls = 200;
  // Stop after this many planner calls (0 = no limit): a stop that does not
  // depend on the machine's speed, for reproducible runs.
  std::size_t max_calls = 0;
  // Refine the best plan off the roadmap at the end (anytime/Refinement.h):
  // when the loop stops early, in the time left; when it runs to the limit, in
  // the last refine_share of it.
  bool refine = true;
  double refine_share = 0.05;
};

struct PlannerSettings {
  std::string kind = "embedded";      // embedded | external
  std::string preset;                 // external: popf | optic | lpg | fast-downward | enhsp | custom
  std::string command;                // external: binary path or a command template
  YAML::Node options;                 // planner-specific
};

// Fixed waypoints from a ROSPlan waypoint file (wpN: [x, y, theta]), each
// joined to the roadmap as a node of its own.
struct FixedWaypointSettings {
  std::filesystem::path file;   // empty: none
  std::string mode = "force";   // force: in every sample | only: the only waypoints (no sampling)
};

struct OutputSettings {
  std::filesystem::path json, svg, plan;
};

struct Scenario {
  std::filesystem::path file;       // the scenario file itself
  std::filesystem::path base_dir;   // relative paths resolve against this
  std::filesystem::path map;        // ROS map YAML (absent when a collision plugin defines the space)
  std::vector<double> start;
  std::string robot_name = "kenny";  // the robot object in PDDL and POPF plans (ROSPlan's demo name)
  double robot_radius = 0.0;
  double speed = 1.0;               // m/s
  bool unknown_is_free = false;

  std::string strategy = "expansion";  // expansion | batch
  ExpansionParams expansion;
  BatchParams batch;
  std::filesystem::path roadmap_cache;  // optional
  // Task-aware densification: up to this many extra nodes where a task
  // activity is enabled at no node yet (0 = off), from at most `densify_draws` samples.
  std::size_t densify_nodes = 200;
  std::size_t densify_draws = 1 << 17;
  std::string apsp = "auto";
  double memory_budget_mib = 4096;
  // Where all-pairs costs, grid segment checks and built-in scoring run: cpu, cuda or auto (cuda when a GPU is there).
  std::string device = "auto";

  std::optional<PluginUse> collision;  // an n-D collision back end plugin instead of the map
  std::vector<std::filesystem::path> plugin_paths;
  // Seconds one plugin callback may run before the process is stopped (plugins.call_limit; 0 = none).
  double plugin_call_limit = 60.0;
  std::vector<PluginUse> activities;
  std::vector<PluginUse> preferences;
  ScenarioTask task;
  SamplerSettings sampler;
  AnytimeSettings anytime;
  PlannerSettings planner;
  FixedWaypointSettings waypoints;
  OutputSettings output;
};

// Throws Error("FILE: FIELD: expected ...") on any problem.
Scenario load_scenario(const std::filesystem::path& file);
Scenario parse_scenario(const std::string& text, const std::filesystem::path& file);

}  // namespace taws
