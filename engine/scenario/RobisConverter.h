#pragma once
// `taws convert robis`: a ROB-IS problem (map, object configuration, PDDL
// problem, optional preference file) as a taws scenario. Doughnuts become
// `ring` activities, bananas `sector` activities, the problem's orders,
// part_of facts and goal become the task groups, and the preference file
// becomes a `zone` preference plugin.
#include <filesystem>
#include <string>
#include <vector>

namespace taws {

struct RobisInputs {
  std::filesystem::path map;
  std::filesystem::path objects;
  std::filesystem::path problem;
  std::filesystem::path prefs;  // optional
  std::vector<double> start{6.61, 5.41};  // the start used in the paper's experiments
};

// The scenario YAML text; paths in it are relative to `scenario_dir`.
// Throws Error naming the file and what is wrong.
std::string convert_robis(const RobisInputs& in, const std::filesystem::path& scenario_dir);

}  // namespace taws
