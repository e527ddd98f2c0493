#pragma once
// A scenario file (YAML) is the typed options of one run (pipeline/RunOptions.h)
// plus where its outputs go: the map, the robot, the roadmap, the plugins, the
// task, the sampler, the anytime loop, the planner and the outputs. Every
// field is validated with messages naming the file and the field. See the
// README for a complete example.
#include <filesystem>
#include <string>

#include "taws/core/Files.h"
#include "taws/pipeline/RunOptions.h"

namespace taws {

struct OutputOptions {
  std::filesystem::path json, svg, plan;
};

struct Scenario {
  std::filesystem::path file;      // the scenario file itself
  std::filesystem::path base_dir;  // relative paths resolve against this
  RunOptions run;                  // run.origin is the file, run.base_dir base_dir
  OutputOptions output;
};

// Throws Error("FILE: FIELD: expected ...") on any problem.
Scenario load_scenario(const std::filesystem::path& file);
Scenario parse_scenario(const std::string& text, const std::filesystem::path& file);

// Registers every file the scenario reads with `files`: the scenario itself,
// the map YAML and its image, the waypoint file, plugin libraries, and every
// existing file a plugin's options name. Its outputs are the caller's to add
// (output.*, roadmap.cache), so that one written over an input is refused
// before any work.
void add_scenario_inputs(const Scenario& scenario, RunFiles& files);

// The scenario as YAML with every option resolved (defaults written out,
// paths absolute or as given): what `taws plan --print-scenario` shows. It
// parses back to the same options.
std::string scenario_yaml(const Scenario& scenario);

}  // namespace taws
