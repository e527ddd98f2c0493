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

struct PddlProblem;

struct RobisInputs {
  std::filesystem::path map;
  std::filesystem::path objects;
  std::filesystem::path problem;
  std::filesystem::path prefs;            // optional
  std::vector<double> start{6.61, 5.41};  // the start used in the paper's experiments
};

// The scenario YAML text; paths in it are relative to `scenario_dir`.
// Throws Error naming the file and what is wrong.
std::string convert_robis(const RobisInputs& in, const std::filesystem::path& scenario_dir);

// The steps of convert_robis on text in memory (`name` appears in messages).
struct RobisObjects {
  std::vector<std::string> doughnuts, bananas;  // record names
};
RobisObjects parse_robis_objects(const std::string& text, const std::string& name);
struct RobisPrefs {
  std::vector<std::string> hard, soft;  // region names
};
RobisPrefs parse_robis_prefs(const std::string& text, const std::string& name);
// The task: one group per goal conjunct, (>= (order_complete ORDER) K) over
// the order's part_of objects, or (inspected OBJECT).
struct RobisGroup {
  std::string name;
  std::vector<std::string> activities;
  std::uint32_t at_least = 0;
};
std::vector<RobisGroup> robis_task_groups(const PddlProblem& problem, const std::string& problem_name,
                                          const RobisObjects& objects, const std::string& objects_name);

}  // namespace taws
