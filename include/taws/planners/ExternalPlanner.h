#pragma once
// Any PDDL task planner as a Planner (SPEC §6): the model is written as PDDL
// into a private temporary directory, the planner runs without a shell in its
// own process group under the call's deadline (run_subprocess), its plan is
// parsed, mapped back to model steps and checked by validate_plan before it is
// accepted.
//
// Status: a plan that passes the validator -> solved (a complete plan printed
// before a kill at the deadline counts too); "no plan exists" output or exit
// code (POPF ";; Problem unsolvable!", Fast Downward 10/11/12) -> unsolvable;
// killed at the deadline with no valid plan, or the planner's own time/memory
// limit (Fast Downward 20-24, exit 124 of a `timeout` wrapper, SIGXCPU) -> timeout; a rejected
// plan, a planner that cannot start, crashes or exits otherwise -> error naming why (the
// validator's reason, or the last line of its stderr).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "taws/pddl/PddlWriter.h"
#include "taws/planners/Planner.h"

namespace taws {

enum class PlannerPreset { popf, optic, lpg, fast_downward, enhsp, custom };
const char* to_string(PlannerPreset preset);
// "popf" | "optic" | "lpg" | "fast-downward" | "enhsp" | "custom".
std::optional<PlannerPreset> parse_planner_preset(std::string_view text);

// The PDDL a preset reads: temporal (POPF, OPTIC, LPG-td), classical (Fast Downward), numeric
// (ENHSP).
PddlFlavour preset_flavour(PlannerPreset preset);

// The preset's command template over `{bin}`; custom has none. Placeholders:
// {bin}, {domain}, {problem}, {plan}, {dir}.
std::string preset_template(PlannerPreset preset, std::string_view binary);

// Splits a template into argv tokens (no shell: whitespace separates, '...'
// and "..." group, backslash escapes) and substitutes the placeholders.
// Throws Error on an unbalanced quote or an unknown {placeholder}.
struct PlannerFiles {
  std::string bin, domain, problem, plan, dir;
};
std::vector<std::string> planner_argv(std::string_view command_template, const PlannerFiles& files);

struct ExternalPlannerOptions {
  PlannerPreset preset = PlannerPreset::popf;
  // Presets: the binary's path (or a full template when it holds '{'); custom: the template.
  std::string command;
  std::optional<PddlFlavour> flavour;  // overrides the preset's PDDL flavour (custom: default temporal)
  PddlVocabulary vocabulary;
  double grace_seconds = 0.5;  // SIGTERM -> SIGKILL at the deadline
  std::uint64_t output_limit_bytes = std::uint64_t(64) << 20;
  // When set, each call's PDDL, outputs and plan are copied into a numbered subfolder here
  // (debugging).
  std::filesystem::path keep_dir;
};

class ExternalPlanner final : public Planner {
 public:
  // Throws Error when the command is empty or the template does not parse.
  explicit ExternalPlanner(ExternalPlannerOptions options);

  std::string name() const override { return to_string(options_.preset); }
  PlannerResult solve(const TaskModel& model, const StopToken& stop) override;

  const ExternalPlannerOptions& options() const { return options_; }
  PddlFlavour flavour() const;
  // The last call's planner output (stdout then stderr, each cut to its last 4 KiB), for messages
  // and tests.
  const std::string& last_output() const { return last_output_; }

 private:
  ExternalPlannerOptions options_;
  std::string template_;
  std::string last_output_;
  std::size_t calls_ = 0;
};

}  // namespace taws
