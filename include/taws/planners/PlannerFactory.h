#pragma once
// The one place a planner is made from typed options: the embedded planner,
// or an external PDDL planner (a preset or a command template). `taws plan`,
// `taws bench`, the Python package and the ROS node all go through it.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "taws/pddl/PddlWriter.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/planners/ExternalPlanner.h"

namespace taws {

enum class PlannerKind { embedded, external };
const char* to_string(PlannerKind kind);
std::optional<PlannerKind> parse_planner_kind(std::string_view text);  // "embedded" | "external"

struct PlannerOptions {
  PlannerKind kind = PlannerKind::embedded;
  EmbeddedPlannerOptions embedded;
  // External planners (kind external):
  PlannerPreset preset = PlannerPreset::popf;
  // Presets: the binary's path (or a full template when it holds '{'); custom: the template.
  std::string command;
  std::optional<PddlFlavour> flavour;  // overrides the preset's PDDL flavour
  double grace_seconds = 0.5;          // SIGTERM -> SIGKILL at the deadline
  std::filesystem::path keep_dir;      // each call's files copied here (debugging)
};

// A preset's binary given by a relative path (one holding a '/') is relative
// to `base_dir`; a bare name is looked up on PATH and a template is taken as written.
std::string resolve_planner_command(PlannerPreset preset, const std::string& command,
                                    const std::filesystem::path& base_dir);

// The planner `options` ask for; an external one names the PDDL objects with
// `vocabulary`. Throws Error("ORIGIN: planner.command: ...") when the
// external planner's command is empty or does not parse.
std::unique_ptr<Planner> make_planner(const PlannerOptions& options, const PddlVocabulary& vocabulary = {},
                                      const std::string& origin = "planner");

}  // namespace taws
