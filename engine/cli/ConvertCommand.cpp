// taws convert robis: a ROB-IS dataset problem as a taws scenario.
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/Commands.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/map/MapIO.h"
#include "taws/scenario/RobisConverter.h"
#include "taws/scenario/Scenario.h"

namespace taws::cli {

Command add_convert_command(CLI::App& app) {
  struct Options {
    std::string map, objects, problem, prefs, start = "6.61,5.41", out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* convert = app.add_subcommand("convert", "Turn other formats into taws scenarios");
  convert->require_subcommand(1);
  CLI::App* robis = convert->add_subcommand("robis", "A ROB-IS problem (map, objects, PDDL problem, preferences)");
  robis->add_option("--map", o->map, "ROS map YAML (e.g. maps/simple_house.yaml)")->required();
  robis->add_option("--objects", o->objects, "Object configuration (object_config/*.yaml)")->required();
  robis->add_option("--problem", o->problem, "PDDL problem (pddl_problems/*.pddl)")->required();
  robis->add_option("--prefs", o->prefs, "Preference file (prefs/prefs_*.yaml)");
  robis->add_option("--start", o->start, "Robot start X,Y")->capture_default_str();
  robis->add_option("-o,--output", o->out, "Scenario YAML to write")->required();
  return {convert, [o] {
            require_output_dir(o->out, "--output");
            RunFiles files;
            files.add_input(o->map, "--map");
            try {
              files.add_input(parse_ros_map_yaml(read_file(o->map, input_limit::yaml), o->map).image_path,
                              "the map image");
            } catch (const Error&) {
              // A map that does not parse is reported when it is read.
            }
            files.add_input(o->objects, "--objects");
            files.add_input(o->problem, "--problem");
            files.add_input(o->prefs, "--prefs");
            files.add_output(o->out, "--output");
            RobisInputs in;
            in.map = o->map;
            in.objects = o->objects;
            in.problem = o->problem;
            in.prefs = o->prefs;
            in.start = parse_point(o->start, "--start");
            const std::filesystem::path out = o->out;
            const std::string text = convert_robis(in, out.has_parent_path() ? out.parent_path() : ".");
            parse_scenario(text, out);  // what we write must read back
            write_file_atomic(out, text);
            std::cout << nlohmann::json{{"scenario", o->out}}.dump() << std::endl;
            return kExitOk;
          }};
}

}  // namespace taws::cli
