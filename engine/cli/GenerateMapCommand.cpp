// taws generate-map: a synthetic factory or house as a ROS map (OUT.yaml +
// OUT.pgm) and its semantic features (OUT.features.yaml), with a JSON summary.
#include <nlohmann/json.hpp>

#include <iostream>

#include "cli/Commands.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"
#include "taws/core/Parse.h"
#include "taws/core/Stopwatch.h"
#include "taws/map/MapGenerator.h"
#include "taws/map/MapIO.h"
#include "taws/scenario/ExampleScenario.h"
#include "taws/scenario/Scenario.h"

namespace taws::cli {

namespace {

struct GenerateMapOptions {
  std::string style = "factory", size, out, scenario;
  double robot_radius = 0.2;
  double resolution = 0.05, wall_thickness = 0.2, door_width = 0.0;
  std::uint64_t seed = 1;
  std::int64_t machines = 0;
  bool unknown_border = false;
};

// "WxH" in metres, e.g. 20x15 or 12.5X8.
void parse_size(const std::string& text, double& width, double& height) {
  const std::size_t cut = text.find_first_of("xX");
  const auto number = [](const std::string& part, double& v) {
    const std::optional<double> parsed = parse_finite(part);
    if (!parsed || !(*parsed > 0.0)) return false;
    v = *parsed;
    return true;
  };
  if (cut == std::string::npos || !number(text.substr(0, cut), width) || !number(text.substr(cut + 1), height)) {
    throw Error("--size: expected WxH in metres (e.g. 20x15), got '" + text + "'");
  }
}

bool has_yaml_extension(const std::filesystem::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".yaml" || ext == ".yml";
}

int run_generate_map(const GenerateMapOptions& o, const CLI::App& sub) {
  MapGeneratorParams p;
  p.style = parse_map_style(o.style, "--style");
  parse_size(o.size, p.width_m, p.height_m);
  p.resolution = o.resolution;
  p.seed = o.seed;
  p.wall_thickness = o.wall_thickness;
  p.unknown_border = o.unknown_border;
  if (sub.count("--machines")) {
    if (o.machines < 0) throw Error("--machines: expected a count of 0 or more, got " + std::to_string(o.machines));
    p.machines = static_cast<std::size_t>(o.machines);
  }
  if (sub.count("--door-width")) p.door_width = o.door_width;

  const std::filesystem::path yaml_path = o.out;
  if (!has_yaml_extension(yaml_path)) throw Error("-o: expected a .yaml file name, got '" + o.out + "'");
  require_output_dir(o.out, "-o");
  std::filesystem::path image_path = yaml_path, features_path = yaml_path;
  image_path.replace_extension(".pgm");
  features_path.replace_extension(".features.yaml");

  if (!o.scenario.empty()) {
    require_output_dir(o.scenario, "--scenario");
    if (!has_yaml_extension(o.scenario))
      throw Error("--scenario: expected a .yaml file name, got '" + o.scenario + "'");
  }

  {
    // -o names three files; --scenario must be none of them.
    RunFiles files;
    files.add_output(yaml_path, "-o");
    files.add_output(image_path, "-o (the image)");
    files.add_output(features_path, "-o (the features)");
    files.add_output(o.scenario, "--scenario");
  }
  const Stopwatch clock;
  const GeneratedMap map = generate_map(p);
  const double generate_seconds = clock.seconds();
  if (map.repairs > 0) {
    log_info("connectivity check made " + std::to_string(map.repairs) + " repair(s)");
  }
  std::string scenario;
  if (!o.scenario.empty()) {
    const std::filesystem::path sp = o.scenario;
    const auto dir = std::filesystem::absolute(sp).parent_path();
    const auto rel = [&](const std::filesystem::path& f) {
      return std::filesystem::relative(std::filesystem::absolute(f), dir).string();
    };
    scenario = example_scenario_yaml(map, {rel(yaml_path), rel(features_path), ""}, o.robot_radius);
    parse_scenario(scenario, sp);  // what we write must read back
  }
  // Everything is computed; only now write files.
  const std::string features = map_features_yaml(map);
  save_ros_map(map.grid, yaml_path);
  write_file_atomic(features_path, features);
  if (!scenario.empty()) write_file_atomic(o.scenario, scenario);

  nlohmann::json summary = {
      {"map", yaml_path.string()},
      {"image", image_path.string()},
      {"features", features_path.string()},
      {"scenario", o.scenario},
      {"style", to_string(p.style)},
      {"seed", p.seed},
      {"width_cells", map.grid.width()},
      {"height_cells", map.grid.height()},
      {"resolution", p.resolution},
      {"width_m", map.grid.width() * p.resolution},
      {"height_m", map.grid.height() * p.resolution},
      {"unknown_border", p.unknown_border},
      {"free_fraction", map.free_fraction()},
      {"rooms", map.rooms.size()},
      {"doors", map.doors.size()},
      {"machines", map.machines.size()},
      {"first_aid", map.first_aid.size()},
      {"furniture", map.furniture.size()},
      {"walls", map.walls.size()},
      {"repairs", map.repairs},
      {"generate_seconds", generate_seconds},
      {"seconds", clock.seconds()},
  };
  std::cout << summary.dump() << std::endl;
  return kExitOk;
}

}  // namespace

Command add_generate_map_command(CLI::App& app) {
  auto o = std::make_shared<GenerateMapOptions>();
  CLI::App* sub = app.add_subcommand("generate-map", "Generate a factory- or house-like ROS map and its features");
  sub->add_option("--style", o->style, "factory (halls, machines, first-aid spots) or house (rooms, furniture)")
      ->capture_default_str();
  sub->add_option("--size", o->size, "Map size WxH in metres, e.g. 20x15")->required();
  sub->add_option("--resolution", o->resolution, "Metres per cell")->capture_default_str();
  sub->add_option("--seed", o->seed, "Random seed; the same seed gives the same map")->capture_default_str();
  sub->add_option("--machines", o->machines, "Factory: number of machines (default: one per 20 m^2 of floor)");
  sub->add_option("--wall-thickness", o->wall_thickness, "Wall thickness in metres")->capture_default_str();
  sub->add_option("--door-width", o->door_width, "Door width in metres (default: 2 m gates, 0.9-1.2 m house doors)");
  sub->add_flag("--unknown-border", o->unknown_border, "Mark cells outside the outer wall unknown, as in a SLAM map");
  sub->add_option("--scenario", o->scenario,
                  "Factory: also write a ready-to-run scenario (a delivery through three machines, "
                  "doorways hard, first-aid spots soft)");
  sub->add_option("--robot-radius", o->robot_radius, "Robot radius for --scenario")->capture_default_str();
  sub->add_option("-o,--out", o->out, "Output map YAML; OUT.pgm and OUT.features.yaml are written beside it")
      ->required();
  return {sub, [o, sub] { return run_generate_map(*o, *sub); }};
}

}  // namespace taws::cli
