#include "taws/scenario/ExampleScenario.h"

#include <cmath>
#include <sstream>

#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"

namespace taws {

namespace {
// Keep-out disc around a doorway: half its width and a robot's length beyond.
constexpr double kDoorMargin = 0.3;
constexpr double kFirstAidRadius = 1.0;
constexpr double kFirstAidEpsilon = 0.5;
}  // namespace

std::string example_scenario_yaml(const GeneratedMap& map, const ExampleScenarioFiles& files, double robot_radius) {
  if (map.params.style != MapStyle::factory) throw Error("--scenario: needs a factory map (--style factory)");
  if (map.machines.size() < 2) throw Error("--scenario: needs at least two machines (--machines)");
  // The delivery: from a base station through a cap or ring station to a
  // delivery station when the map has them, else through the first machines.
  const auto find_type = [&](const std::string& type, std::size_t skip) -> std::size_t {
    for (std::size_t i = 0; i < map.machines.size(); ++i)
      if (map.machines[i].type == type && i != skip) return i;
    return map.machines.size();
  };
  std::size_t a = find_type("BS", map.machines.size());
  if (a == map.machines.size()) a = 0;
  std::size_t b = find_type("CS", a);
  if (b == map.machines.size()) b = find_type("RS", a);
  if (b == map.machines.size()) b = a == 0 ? 1 : 0;
  std::size_t c = find_type("DS", a);
  if (c == b) c = map.machines.size();
  const std::string A = map.machines[a].name, B = map.machines[b].name;
  const std::string C = c < map.machines.size() ? map.machines[c].name : std::string();

  GridCollisionChecker checker(map.grid, {robot_radius, false});
  double sx = 0.0, sy = 0.0;
  const Point2 centre = map.building.centre();
  if (!checker.nearest_free_point(centre.x, centre.y, sx, sy)) throw Error("--scenario: the map has no free cell");
  // Millimetres are plenty and read better (cell centres are exact in the grid, not in decimal).
  sx = std::round(sx * 1000.0) / 1000.0;
  sy = std::round(sy * 1000.0) / 1000.0;

  std::ostringstream y;
  y << "# taws example scenario for a generated factory (seed " << map.params.seed << ")\n"
    << "# Deliver a work-piece: pick it at " << A << "'s output, put it into " << B << ", pick the result"
    << (C.empty() ? "" : " and put it into " + C) << ".\n"
    << "# Doorways are hard constraints (never stop there); first-aid spots soft ones.\n"
    << "map: " << files.map << "\n"
    << "robot:\n  start: [" << format_double(sx) << ", " << format_double(sy)
    << "]\n  radius: " << format_double(robot_radius) << "\n  speed: 0.8\n"
    << "roadmap:\n  strategy: batch\n  nodes: 3000\n  k: 12\n  sampler: halton\n  seed: 1\n"
    << "activities:\n  - plugin: rcll_machine\n    name: machines\n    pddl_action: use_machine\n    options:\n"
    << "      machines: {file: " << files.features << ", key: machines}\n      reach: 0.6\n"
    << "preferences:\n  - plugin: zone\n    name: safety\n    options:\n      regions:\n";
  for (std::size_t i = 0; i < map.doors.size(); ++i) {
    const Door& d = map.doors[i];
    y << "        - {name: door_" << i + 1 << ", kind: hard, shape: disc, x: " << format_double(d.centre.x)
      << ", y: " << format_double(d.centre.y) << ", radius: " << format_double(d.width / 2 + kDoorMargin) << "}\n";
  }
  for (std::size_t i = 0; i < map.first_aid.size(); ++i) {
    const Point2& q = map.first_aid[i];
    y << "        - {name: first_aid_" << i + 1 << ", kind: soft, shape: disc, x: " << format_double(q.x)
      << ", y: " << format_double(q.y) << ", radius: " << format_double(kFirstAidRadius)
      << ", profile: epsilon, epsilon: " << format_double(kFirstAidEpsilon) << "}\n";
  }
  y << "task:\n  groups:\n    - name: delivery\n      activities: [" << A << ".output, " << B << ".input, " << B
    << ".output" << (C.empty() ? "" : ", " + C + ".input") << "]\n"
    << "  precedence:\n    - [" << A << ".output, " << B << ".input]\n    - [" << B << ".input, " << B << ".output]\n";
  if (!C.empty()) y << "    - [" << B << ".output, " << C << ".input]\n";
  y << "sampler:\n  separation_radius: 0.0\n  seed: 1\n"
    << "anytime:\n  initial_size: 1\n  step: 4\n  call_limit: 2\n  time_limit: 10\n";
  if (!files.outputs.empty()) {
    y << "output:\n  json: " << files.outputs << ".json\n  svg: " << files.outputs << ".svg\n  plan: " << files.outputs
      << ".plan\n";
  }
  return y.str();
}

}  // namespace taws
