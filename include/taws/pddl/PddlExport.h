#pragma once
// One sample's task as a folder (what `taws export-pddl` writes and `taws
// validate` reads): domain.pddl + problem.pddl (temporal: POPF, OPTIC,
// LPG-td), domain_classical.pddl + problem_classical.pddl (Fast Downward),
// domain_numeric.pddl + problem_numeric.pddl (ENHSP), waypoints.yaml (ROSPlan
// waypoint file of wp0..), and model.json (the exact task model and PDDL
// vocabulary, so plans are checked against the numbers planning used).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "taws/pddl/PddlWriter.h"
#include "taws/pddl/WaypointFile.h"
#include "taws/roadmap/Roadmap.h"
#include "taws/task/TaskModel.h"

namespace taws {

// The ROSPlan waypoint file of a model's waypoints (wp0.. at their roadmap
// configurations; on planar roadmaps the heading is 0, or the one a `given`
// waypoint at that position has: planar roadmaps keep no heading).
WaypointFile model_waypoints(const Roadmap& roadmap, const std::vector<std::uint32_t>& nodes,
                             const std::vector<RosWaypoint>& given = {});

nlohmann::json task_model_json(const TaskModel& model);
// Throws Error naming `where` and the field.
TaskModel task_model_from_json(const nlohmann::json& j, const std::string& where);

struct TaskExport {
  TaskModel model;
  PddlVocabulary vocabulary;
  WaypointFile waypoints;
  nlohmann::json meta = nlohmann::json::object();  // provenance (scenario, seed, roadmap nodes)
};

inline constexpr const char* kModelFile = "model.json";

// Writes every file into `dir` (created when missing); returns (file name, bytes) in writing order.
// The names of the files write_task_export writes into its folder.
std::vector<std::string> task_export_file_names();
std::vector<std::pair<std::string, std::uintmax_t>> write_task_export(const std::filesystem::path& dir,
                                                                      const TaskExport& task);

struct LoadedTask {
  TaskModel model;
  PddlNames names;
  std::string source;  // what the model was read from
};

// From dir/model.json when present (and no explicit PDDL files are given),
// else from the PDDL domain + problem (default dir/domain.pddl, dir/problem.pddl)
// through model_from_pddl. Throws Error naming the file.
LoadedTask load_task_export(const std::filesystem::path& dir, const std::filesystem::path& domain = {},
                            const std::filesystem::path& problem = {});

}  // namespace taws
