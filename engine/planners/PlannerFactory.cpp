#include "taws/planners/PlannerFactory.h"

#include "taws/core/EnumNames.h"
#include "taws/core/Error.h"

namespace taws {

namespace {
constexpr EnumName<PlannerKind> kKinds[] = {{PlannerKind::embedded, "embedded"}, {PlannerKind::external, "external"}};
}  // namespace

const char* to_string(PlannerKind kind) {
  return enum_text<PlannerKind>(kKinds, kind);
}
std::optional<PlannerKind> parse_planner_kind(std::string_view text) {
  return enum_parse<PlannerKind>(kKinds, text);
}

std::string resolve_planner_command(PlannerPreset preset, const std::string& command,
                                    const std::filesystem::path& base_dir) {
  const bool binary_only = preset != PlannerPreset::custom && command.find('{') == std::string::npos;
  if (binary_only && command.find('/') != std::string::npos && std::filesystem::path(command).is_relative())
    return (base_dir / command).lexically_normal().string();
  return command;
}

std::unique_ptr<Planner> make_planner(const PlannerOptions& options, const PddlVocabulary& vocabulary,
                                      const std::string& origin) {
  if (options.kind == PlannerKind::embedded) return std::make_unique<EmbeddedPlanner>(options.embedded);
  ExternalPlannerOptions o;
  o.preset = options.preset;
  o.command = options.command;
  o.flavour = options.flavour;
  o.vocabulary = vocabulary;
  o.grace_seconds = options.grace_seconds;
  o.keep_dir = options.keep_dir;
  try {
    return std::make_unique<ExternalPlanner>(std::move(o));
  } catch (const Error& e) {
    fail(origin, "planner.command", e.what());
  }
}

}  // namespace taws
