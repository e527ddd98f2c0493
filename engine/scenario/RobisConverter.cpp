#include "taws/scenario/RobisConverter.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"
#include "taws/core/Yaml.h"
#include "taws/pddl/PddlProblem.h"

namespace taws {

namespace {

// Roadmap for the ROB-IS house: the paper's expansion strategy, denser than its
// defaults (which stop near 160 nodes) so that every doughnut's visible ring
// holds waypoints. See perf/README.md for the coverage this gives.
constexpr double kMinSeparation = 0.35;
constexpr double kCastingDistance = 0.7;
constexpr double kConnectRadius = 1.0;
constexpr std::uint64_t kAttempts = 200000;
// The paper's anytime settings (Evaluation): k0 = 1, step 4, 10 s per call, 10 min total.
constexpr double kCallLimit = 10.0;
constexpr double kTimeLimit = 600.0;

std::string rel(const std::filesystem::path& p, const std::filesystem::path& base) {
  std::error_code ec;
  const auto abs = std::filesystem::absolute(p, ec);
  const auto r = std::filesystem::relative(abs, std::filesystem::absolute(base, ec), ec);
  return (ec || r.empty()) ? abs.string() : r.string();
}

std::string quoted(const std::string& s) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << s;
  return e.c_str();
}

YAML::Node parse_yaml(const std::string& text, const std::string& name) {
  try {
    return load_yaml_text(text);
  } catch (const YAML::Exception& e) {
    fail(name, "", "invalid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
}

YAML::Node load_yaml(const std::filesystem::path& p) {
  return parse_yaml(read_file(p, input_limit::yaml), p.string());
}

std::vector<std::string> record_names(const YAML::Node& list, const std::string& file, const std::string& key) {
  std::vector<std::string> out;
  if (!list || list.IsNull()) return out;
  if (!list.IsSequence()) fail(file, key, "expected a list of objects");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = yaml_child(list[i], "name");
    if (!list[i].IsMap() || !n || !n.IsScalar())
      fail(file, key + "[" + std::to_string(i) + "]", "expected {name, x, y, ...}");
    out.push_back(n.Scalar());
  }
  return out;
}

}  // namespace

RobisObjects parse_robis_objects(const std::string& text, const std::string& objects_file) {
  const YAML::Node objects = parse_yaml(text, objects_file);
  if (!objects.IsMap() || !yaml_child(objects, "doughnuts")) {
    fail(objects_file, "doughnuts",
         "missing: expected a ROB-IS object configuration (doughnuts: [...], bananas: [...])");
  }
  RobisObjects out;
  out.doughnuts = record_names(yaml_child(objects, "doughnuts"), objects_file, "doughnuts");
  out.bananas = record_names(yaml_child(objects, "bananas"), objects_file, "bananas");
  std::set<std::string> known(out.doughnuts.begin(), out.doughnuts.end());
  known.insert(out.bananas.begin(), out.bananas.end());
  if (known.size() != out.doughnuts.size() + out.bananas.size()) fail(objects_file, "", "two objects share a name");
  if (known.empty()) fail(objects_file, "doughnuts", "no objects to inspect");
  return out;
}

RobisPrefs parse_robis_prefs(const std::string& text, const std::string& name) {
  const YAML::Node prefs = parse_yaml(text, name);
  if (!prefs.IsMap() || (!yaml_child(prefs, "hard_prefs") && !yaml_child(prefs, "soft_prefs"))) {
    fail(name, "", "expected hard_prefs and/or soft_prefs lists");
  }
  return {record_names(yaml_child(prefs, "hard_prefs"), name, "hard_prefs"),
          record_names(yaml_child(prefs, "soft_prefs"), name, "soft_prefs")};
}

std::vector<RobisGroup> robis_task_groups(const PddlProblem& problem, const std::string& problem_file,
                                          const RobisObjects& objects, const std::string& objects_file) {
  std::set<std::string> known(objects.doughnuts.begin(), objects.doughnuts.end());
  known.insert(objects.bananas.begin(), objects.bananas.end());
  std::map<std::string, std::vector<std::string>> members;  // order -> objects (part_of)
  for (const PddlAtom& f : problem.facts_of("part_of")) {
    if (f.args.size() != 2) fail(problem_file, "part_of", "expected (part_of OBJECT ORDER)");
    if (!known.count(f.args[0])) {
      fail(problem_file, "part_of", "object '" + f.args[0] + "' is not in " + objects_file);
    }
    std::vector<std::string>& in_order = members[f.args[1]];
    if (std::find(in_order.begin(), in_order.end(), f.args[0]) != in_order.end()) {
      log_warning(problem_file + ": part_of: (part_of " + f.args[0] + " " + f.args[1] +
                  ") is given more than once; the repeat is ignored");
      continue;
    }
    in_order.push_back(f.args[0]);
  }
  std::vector<RobisGroup> groups;
  std::vector<const Sexpr*> conjuncts;
  if (problem.goal.head() == "and") {
    for (std::size_t i = 1; i < problem.goal.items.size(); ++i) conjuncts.push_back(&problem.goal.items[i]);
  } else {
    conjuncts.push_back(&problem.goal);
  }
  for (const Sexpr* g : conjuncts) {
    // (>= (order_complete ORDER) K)
    if (g->head() == ">=" && g->items.size() == 3 && g->items[1].head() == "order_complete" &&
        g->items[1].items.size() == 2 && !g->items[2].is_list) {
      const std::string order = g->items[1].items[1].atom;
      const double k = std::strtod(g->items[2].atom.c_str(), nullptr);
      const auto it = members.find(order);
      if (it == members.end()) fail(problem_file, ":goal", "order '" + order + "' has no part_of objects");
      if (!(k >= 0) || k > double(it->second.size()) || k != std::floor(k)) {
        fail(problem_file, ":goal",
             "order '" + order + "' needs " + g->items[2].atom + " objects but has " +
                 std::to_string(it->second.size()));
      }
      groups.push_back({order, it->second, static_cast<std::uint32_t>(k)});
    } else if (g->head() == "inspected" && g->items.size() == 2 && !g->items[1].is_list) {
      const std::string obj = g->items[1].atom;
      if (!known.count(obj)) fail(problem_file, ":goal", "object '" + obj + "' is not in " + objects_file);
      groups.push_back({"inspect_" + obj, {obj}, 1});
    } else {
      fail(problem_file, ":goal",
           "unsupported goal " + to_string(*g) + " (expected (>= (order_complete ORDER) K) or (inspected OBJECT))");
    }
  }
  if (groups.empty()) fail(problem_file, ":goal", "the goal asks for nothing");
  return groups;
}

std::string convert_robis(const RobisInputs& in, const std::filesystem::path& dir) {
  // Validate every input before writing anything.
  const std::string objects_file = in.objects.string();
  const RobisObjects objects = parse_robis_objects(read_file(in.objects, input_limit::yaml), objects_file);
  const std::vector<std::string>& bananas = objects.bananas;
  const std::string problem_file = in.problem.string();
  const PddlProblem problem = load_pddl_problem(problem_file);
  const std::vector<RobisGroup> groups = robis_task_groups(problem, problem_file, objects, objects_file);
  const YAML::Node map_check = load_yaml(in.map);
  if (!map_check.IsMap() || !yaml_child(map_check, "image")) fail(in.map.string(), "image", "not a ROS map YAML");
  RobisPrefs prefs;
  if (!in.prefs.empty()) prefs = parse_robis_prefs(read_file(in.prefs, input_limit::yaml), in.prefs.string());
  if (in.start.size() != 2) fail("", "--start", "expected X,Y");

  std::ostringstream y;
  y << "# taws scenario converted from the ROB-IS dataset\n"
    << "#   objects: " << in.objects.filename().string() << "\n"
    << "#   problem: " << in.problem.filename().string() << "\n";
  if (!in.prefs.empty()) y << "#   preferences: " << in.prefs.filename().string() << "\n";
  y << "map: " << quoted(rel(in.map, dir)) << "\n"
    << "robot:\n  name: kenny\n  start: [" << format_double(in.start[0]) << ", " << format_double(in.start[1]) << "]\n"
    << "  radius: 0.0\n  speed: 1.0\n"
    << "roadmap:\n  strategy: expansion\n  nodes: 2000\n  min_separation: " << format_double(kMinSeparation)
    << "\n  casting_distance: " << format_double(kCastingDistance)
    << "\n  connect_radius: " << format_double(kConnectRadius) << "\n  attempts: " << kAttempts << "\n  seed: 1\n"
    << "activities:\n"
    << "  - plugin: ring\n    name: doughnuts\n    pddl_action: inspect_doughnut\n    options:\n"
    << "      instances: {file: " << quoted(rel(in.objects, dir)) << ", key: doughnuts}\n"
    << "      activity_prefix: inspect\n";
  if (!bananas.empty()) {
    y << "  - plugin: sector\n    name: bananas\n    pddl_action: inspect_banana\n    options:\n"
      << "      instances: {file: " << quoted(rel(in.objects, dir)) << ", key: bananas}\n"
      << "      activity_prefix: inspect\n";
  }
  if (!in.prefs.empty()) {
    y << "preferences:\n  - plugin: zone\n    name: " << quoted(in.prefs.stem().string()) << "\n    options:\n";
    if (!prefs.hard.empty()) y << "      hard_regions: {file: " << quoted(rel(in.prefs, dir)) << ", key: hard_prefs}\n";
    if (!prefs.soft.empty()) y << "      soft_regions: {file: " << quoted(rel(in.prefs, dir)) << ", key: soft_prefs}\n";
  }
  y << "task:\n  groups:\n";
  for (const RobisGroup& g : groups) {
    y << "    - name: " << quoted(g.name) << "\n      activities: [";
    for (std::size_t i = 0; i < g.activities.size(); ++i) y << (i ? ", " : "") << quoted(g.activities[i]);
    y << "]\n      at_least: " << g.at_least << "\n";
  }
  y << "sampler:\n  separation_radius: 0.0\n  suppression: 0.0\n  score_activities: task\n  seed: 1\n"
    << "anytime:\n  initial_size: 1\n  step: 4\n  call_limit: " << format_double(kCallLimit)
    << "\n  time_limit: " << format_double(kTimeLimit) << "\n";
  return y.str();
}

}  // namespace taws
