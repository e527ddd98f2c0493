#include "taws/plugins/DeviceScoring.h"

#include <cmath>
#include <optional>
#include <variant>
#include <vector>

#include "taws/collision/GridCollisionChecker.h"

namespace taws {

namespace {

// The libraries and templates whose rules kernels/ScoreRules.h repeats.
constexpr const char* kRingLibrary = "taws-builtin-ring";
constexpr const char* kZoneLibrary = "taws-builtin-zone";
constexpr const char* kRingTemplate = "ring";
constexpr const char* kZoneTemplate = "zone";

template <class T>
std::optional<T> scalar(const PluginOptions& options, const char* name) {
  const OptionValue* v = options.find(name);
  if (!v || !std::holds_alternative<T>(v->scalar)) return std::nullopt;
  return std::get<T>(v->scalar);
}

// Per-function parameters read from the validated records.
struct Circles {
  std::vector<double> cx, cy, radius, std_dev;
  std::vector<std::uint8_t> hard;

  // Appends the records of `option`; false when a field is missing or not a number.
  bool add(const PluginOptions& options, const char* option, bool is_hard) {
    const OptionValue* v = options.find(option);
    if (!v) return false;
    for (const OptionRecord& r : v->records) {
      double f[4];
      const char* names[4] = {"x", "y", "radius", "std_dev"};
      for (int k = 0; k < 4; ++k) {
        const auto it = r.fields.find(names[k]);
        if (it == r.fields.end() || !std::holds_alternative<double>(it->second)) return false;
        f[k] = std::get<double>(it->second);
      }
      cx.push_back(f[0]);
      cy.push_back(f[1]);
      radius.push_back(f[2]);
      std_dev.push_back(f[3]);
      hard.push_back(is_hard ? 1 : 0);
    }
    return true;
  }
};

bool is_ring(const ScoringPlugin& p) {
  return p.template_name() == kRingTemplate && p.library_name() == kRingLibrary &&
         scalar<std::string>(p.options(), "profile") == std::string("reference") &&
         scalar<bool>(p.options(), "line_of_sight").has_value();
}

bool is_zone(const ScoringPlugin& p) {
  if (p.template_name() != kZoneTemplate || p.library_name() != kZoneLibrary) return false;
  const OptionValue* general = p.options().find("regions");
  return general && general->records.empty();
}

std::optional<Circles> circles_of(const ScoringPlugin& p) {
  Circles c;
  if (is_ring(p)) {
    if (!c.add(p.options(), "instances", false)) return std::nullopt;
  } else if (is_zone(p)) {
    if (!c.add(p.options(), "hard_regions", true) || !c.add(p.options(), "soft_regions", false)) return std::nullopt;
  } else {
    return std::nullopt;
  }
  if (c.cx.size() != p.function_count()) return std::nullopt;
  return c;
}

}  // namespace

bool DeviceScoring::covers(const ScoringPlugin& plugin) const {
  if (is_ring(plugin) && *scalar<bool>(plugin.options(), "line_of_sight") && !host_.grid_scene()) return false;
  return circles_of(plugin).has_value();
}

bool DeviceScoring::evaluate(const ScoringPlugin& plugin, std::span<const double> coords, float* out,
                             std::string* error) const {
  const std::optional<Circles> c = circles_of(plugin);
  if (!c) {
    if (error) *error = "device scoring: not a built-in ring or zone instance";
    return false;
  }
  const std::size_t n = coords.size() / 2;
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = coords[2 * i];
    y[i] = coords[2 * i + 1];
  }
  const bool cuda = device_ == kernels::DeviceKind::cuda;
  if (is_zone(plugin)) {
    const kernels::ZoneSet zones{c->cx.data(), c->cy.data(), c->radius.data(), c->std_dev.data(), c->hard.data(),
                                 c->cx.size()};
    if (cuda) return kernels::score_zones_cuda(x.data(), y.data(), n, zones, out, n, error);
    kernels::score_zones(x.data(), y.data(), n, zones, out, n);
    return true;
  }
  const bool line_of_sight = *scalar<bool>(plugin.options(), "line_of_sight");
  const kernels::RingSet rings{c->cx.data(), c->cy.data(), c->radius.data(), c->std_dev.data(), c->cx.size(),
                               line_of_sight};
  kernels::SightGrid sight;
  if (line_of_sight) {
    const OccupancyGrid& g = host_.grid_scene()->grid();
    sight.occupied = {host_.sight_mask().data(), g.width(), g.height()};
    sight.frame = {g.origin().x, g.origin().y, std::cos(g.origin().yaw), std::sin(g.origin().yaw), g.resolution()};
  }
  if (cuda) return kernels::score_rings_cuda(x.data(), y.data(), n, rings, &sight, out, n, error);
  kernels::score_rings(x.data(), y.data(), n, rings, &sight, out, n);
  return true;
}

}  // namespace taws
