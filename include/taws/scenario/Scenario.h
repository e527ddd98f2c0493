#pragma once
// A scenario file (YAML) is the typed options of one run (pipeline/RunOptions.h)
// plus where its outputs go: the map, the robot, the roadmap, the plugins, the
// task, the sampler, the anytime loop, the planner and the outputs. Every
// field is validated with messages naming the file and the field. See the
// README for a complete example.
#include <filesystem>
#include <string>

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

// The scenario as YAML with every option resolved (defaults written out,
// paths absolute or as given): what `taws plan --print-scenario` shows. It
// parses back to the same options.
std::string scenario_yaml(const Scenario& scenario);

}  // namespace taws
