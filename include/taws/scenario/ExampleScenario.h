#pragma once
// A ready-to-run scenario for a generated factory map: a delivery through
// three RoboCup Logistics League machines (pick, put, pick, put in order), the
// doorways as hard constraints (never stop in a doorway), the first-aid spots as
// soft preferences (avoid stopping near them).
#include <filesystem>
#include <string>

#include "taws/map/MapGenerator.h"

namespace taws {

struct ExampleScenarioFiles {
  std::string map;       // map YAML, as written in the scenario (relative to it)
  std::string features;  // features YAML, likewise
  std::string outputs;   // stem for the output files (json, svg, plan); empty: none in the scenario
};

// Throws Error when the map is not a factory with at least two machines.
std::string example_scenario_yaml(const GeneratedMap& map, const ExampleScenarioFiles& files, double robot_radius);

}  // namespace taws
