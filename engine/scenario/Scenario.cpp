#include "taws/scenario/Scenario.h"

#include <cctype>
#include <cmath>
#include <set>

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/MemoryBudget.h"
#include "taws/core/Parse.h"
#include "taws/core/Yaml.h"
#include "taws/map/MapIO.h"

namespace taws {

namespace {

// Reads one mapping, refusing keys it does not know.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail_here("", "expected a mapping");
  }
  bool present() const { return node_ && node_.IsMap(); }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail_here(const std::string& key, const std::string& message) const {
    fail(file_, key.empty() ? path_ : field(key), message);
  }
  void allow(std::initializer_list<const char*> keys) const {
    if (!present()) return;
    std::set<std::string> known(keys.begin(), keys.end());
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (!known.count(k)) {
        std::string list;
        for (const auto& s : known) list += (list.empty() ? "" : ", ") + s;
        fail_here(k, "unknown field (expected one of: " + list + ")");
      }
    }
  }
  YAML::Node get(const std::string& key) const { return yaml_child(node_, key); }
  bool has(const std::string& key) const {
    const auto n = get(key);
    return n && !n.IsNull();
  }

  double number(const std::string& key, double fallback) const {
    const YAML::Node n = get(key);
    if (!n || n.IsNull()) return fallback;
    return to_number(n, key);
  }
  double to_number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail_here(key, "expected a number");
    const std::string s = n.Scalar();
    const std::optional<double> v = parse_finite(s);
    if (!v) fail_here(key, "expected a number, got '" + s + "'");
    return *v;
  }
  double positive(const std::string& key, double fallback) const {
    const double v = number(key, fallback);
    if (!(v > 0.0)) fail_here(key, "expected a positive number");
    return v;
  }
  double non_negative(const std::string& key, double fallback) const {
    const double v = number(key, fallback);
    if (!(v >= 0.0)) fail_here(key, "expected a number >= 0");
    return v;
  }
  std::uint64_t count(const std::string& key, std::uint64_t fallback, std::uint64_t min = 0) const {
    const YAML::Node n = get(key);
    if (!n || n.IsNull()) return fallback;
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || v < 0) fail_here(key, "expected a whole number >= 0");
    if (std::uint64_t(v) < min) fail_here(key, "expected at least " + std::to_string(min));
    return std::uint64_t(v);
  }
  bool flag(const std::string& key, bool fallback) const {
    const YAML::Node n = get(key);
    if (!n || n.IsNull()) return fallback;
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
    fail_here(key, "expected true or false");
  }
  std::string text(const std::string& key, const std::string& fallback) const {
    const YAML::Node n = get(key);
    if (!n || n.IsNull()) return fallback;
    if (!n.IsScalar()) fail_here(key, "expected text");
    return n.Scalar();
  }
  std::string choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> options) const {
    const std::string v = text(key, fallback);
    std::string list;
    for (const char* o : options) {
      if (v == o) return v;
      list += (list.empty() ? "" : ", ") + std::string(o);
    }
    fail_here(key, "expected one of " + list + ", got '" + v + "'");
  }
  // An enum named by text: `parse` turns the chosen text into its value.
  template <class E, class Parse>
  E option(const std::string& key, const char* fallback, std::initializer_list<const char*> options,
           Parse&& parse) const {
    return *parse(choice(key, fallback, options));
  }
  std::vector<double> numbers(const std::string& key) const {
    const YAML::Node n = get(key);
    if (!n || n.IsNull()) return {};
    if (!n.IsSequence()) fail_here(key, "expected a list of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(to_number(n[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }
  Section sub(const std::string& key) const { return Section(get(key), field(key), file_); }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& file_;
};

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
  std::filesystem::path out = p;
  if (out.is_relative()) out = base / out;
  return out.lexically_normal();
}

PluginSpec parse_plugin(const Section& s, const std::filesystem::path& base) {
  s.allow({"plugin", "name", "library", "options", "pddl_action"});
  PluginSpec u;
  u.plugin = s.text("plugin", "");
  if (u.plugin.empty()) s.fail_here("plugin", "missing, expected a plugin template name (see taws plugins)");
  u.name = s.text("name", u.plugin);
  if (s.has("library")) u.library = resolve(base, s.text("library", ""));
  const YAML::Node options = s.get("options");
  if (options && !options.IsNull() && !options.IsMap()) s.fail_here("options", "expected a mapping");
  u.options = value_from_yaml(options);
  u.where = s.file() + ": " + s.path();
  u.pddl_action = s.text("pddl_action", "do_" + u.plugin);
  for (char c : u.pddl_action) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) {
      s.fail_here("pddl_action", "expected a PDDL name (letters, digits, '_', '-')");
    }
  }
  return u;
}

void parse_robot(const Section& top, RunOptions& run) {
  const Section robot = top.sub("robot");
  if (!robot.present()) top.fail_here("robot", "missing, expected {start: [x, y], radius, speed}");
  robot.allow({"name", "start", "radius", "speed", "unknown_is_free"});
  run.robot.name = robot.text("name", "kenny");
  run.robot.start = robot.numbers("start");
  if (run.robot.start.empty()) robot.fail_here("start", "missing, expected [x, y] (metres) or a configuration");
  run.robot.radius = robot.non_negative("radius", 0.0);
  run.robot.speed = robot.positive("speed", 1.0);
  run.robot.unknown_is_free = robot.flag("unknown_is_free", false);
}

void parse_roadmap(const Section& top, const std::filesystem::path& base, RunOptions& run) {
  const Section rm = top.sub("roadmap");
  rm.allow({"strategy", "nodes", "seed", "casting_distance", "min_separation", "connect_radius", "attempts", "k",
            "connect", "sampler", "cache", "apsp", "memory_budget_mib", "densify_nodes", "densify_draws"});
  RoadmapOptions& o = run.roadmap;
  o.strategy = rm.option<RoadmapStrategy>("strategy", "expansion", {"expansion", "batch"}, parse_roadmap_strategy);
  const std::uint64_t nodes = rm.count("nodes", 1000, 1);
  const std::uint64_t seed = rm.count("seed", 1);
  o.expansion.nodes = nodes;
  o.expansion.seed = seed;
  o.expansion.casting_distance = rm.positive("casting_distance", o.expansion.casting_distance);
  o.expansion.min_separation = rm.non_negative("min_separation", o.expansion.min_separation);
  o.expansion.connect_radius = rm.positive("connect_radius", o.expansion.connect_radius);
  o.expansion.attempts = rm.count("attempts", o.expansion.attempts);
  o.batch.nodes = nodes;
  o.batch.seed = seed;
  o.batch.k = rm.count("k", o.batch.k, 1);
  o.batch.radius = o.expansion.connect_radius;
  o.batch.connect = rm.option<ConnectRule>("connect", "knn", {"knn", "radius"}, parse_connect_rule);
  o.batch.sampler = rm.option<SampleSequence>("sampler", "uniform", {"uniform", "halton"}, parse_sample_sequence);
  if (rm.has("cache")) run.roadmap_cache = resolve(base, rm.text("cache", ""));
  run.apsp = parse_apsp_method(rm.choice("apsp", "auto", {"auto", "dijkstra", "floyd-warshall"}));
  run.memory_budget_mib = rm.positive("memory_budget_mib", 4096);
  run.densify.nodes = rm.count("densify_nodes", run.densify.nodes);
  run.densify.draws = rm.count("densify_draws", run.densify.draws);
  // Refuse a roadmap that cannot fit before any map is read (densification adds nodes too).
  const std::uint64_t degree = o.strategy == RoadmapStrategy::batch && o.batch.connect == ConnectRule::k_nearest
                                   ? o.batch.k
                                   : kRadiusDegreeEstimate;
  if (const std::string why = roadmap_size_problem(nodes + run.densify.nodes, run.robot.start.size(), degree);
      !why.empty()) {
    rm.fail_here("nodes", why);
  }
}

void parse_plugins(const Section& top, const std::filesystem::path& base, RunOptions& run) {
  if (top.has("collision")) run.collision = parse_plugin(top.sub("collision"), base);
  if (run.map.empty() && !run.collision)
    top.fail_here("map", "missing, expected a ROS map YAML (or a collision plugin)");
  if (!run.map.empty() && run.collision)
    top.fail_here("collision", "give either a map or a collision plugin, not both");

  const Section plugins = top.sub("plugins");
  plugins.allow({"paths", "call_limit"});
  run.plugins.calls.call_limit = plugins.non_negative("call_limit", run.plugins.calls.call_limit);
  if (const YAML::Node paths = plugins.get("paths"); paths && !paths.IsNull()) {
    if (!paths.IsSequence()) plugins.fail_here("paths", "expected a list of folders or files");
    for (const auto& p : paths) run.plugins.paths.push_back(resolve(base, p.Scalar()));
  }
  const auto plugin_list = [&](const char* key, std::vector<PluginSpec>& out) {
    const YAML::Node list = top.get(key);
    if (!list || list.IsNull()) return;
    if (!list.IsSequence()) top.fail_here(key, "expected a list of {plugin, name, options}");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Section s(list[i], std::string(key) + "[" + std::to_string(i) + "]", top.file());
      out.push_back(parse_plugin(s, base));
      if (!names.insert(out.back().name).second) s.fail_here("name", "two instances named '" + out.back().name + "'");
    }
  };
  plugin_list("activities", run.activities);
  plugin_list("preferences", run.preferences);
  if (run.activities.empty()) top.fail_here("activities", "missing, expected at least one activity plugin");
}

void parse_task(const Section& top, TaskSpec& spec) {
  const Section task = top.sub("task");
  if (!task.present()) top.fail_here("task", "missing, expected {groups: [...]}");
  task.allow({"groups", "precedence", "durations"});
  const YAML::Node groups = task.get("groups");
  if (!groups || !groups.IsSequence() || groups.size() == 0)
    task.fail_here("groups", "expected a non-empty list of groups");
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const Section g(groups[i], "task.groups[" + std::to_string(i) + "]", top.file());
    g.allow({"name", "activities", "at_least"});
    TaskGroupSpec group;
    group.name = g.text("name", "group_" + std::to_string(i));
    const YAML::Node acts = g.get("activities");
    if (!acts || !acts.IsSequence() || acts.size() == 0)
      g.fail_here("activities", "expected a non-empty list of activity ids");
    for (const auto& a : acts) {
      if (!a.IsScalar()) g.fail_here("activities", "expected activity ids");
      group.activities.push_back(a.Scalar());
    }
    if (g.has("at_least")) {
      const auto k = g.count("at_least", 0);
      if (k > group.activities.size()) {
        g.fail_here("at_least", "is " + std::to_string(k) + " but the group lists only " +
                                    std::to_string(group.activities.size()) + " activities");
      }
      group.at_least = static_cast<std::uint32_t>(k);
    }
    spec.groups.push_back(std::move(group));
  }
  if (const YAML::Node prec = task.get("precedence"); prec && !prec.IsNull()) {
    if (!prec.IsSequence()) task.fail_here("precedence", "expected a list of [before, after] pairs");
    for (std::size_t i = 0; i < prec.size(); ++i) {
      const YAML::Node p = prec[i];
      if (!p.IsSequence() || p.size() != 2 || !p[0].IsScalar() || !p[1].IsScalar()) {
        task.fail_here("precedence[" + std::to_string(i) + "]", "expected [before, after] activity ids");
      }
      spec.precedence.emplace_back(p[0].Scalar(), p[1].Scalar());
    }
  }
  const Section durations = task.sub("durations");
  if (durations.present()) {
    for (const auto& kv : task.get("durations")) {
      const std::string id = kv.first.Scalar();
      const double v = durations.to_number(kv.second, id);
      if (v < 0) durations.fail_here(id, "expected a duration >= 0 seconds");
      spec.durations.emplace_back(id, v);
    }
  }
}

void parse_sampler(const Section& top, SamplerOptions& o) {
  const Section smp = top.sub("sampler");
  smp.allow({"separation_radius", "suppression", "score_activities", "enable_threshold", "uniform_fallback", "seed"});
  o.separation_radius = smp.non_negative("separation_radius", o.separation_radius);
  o.suppression = smp.non_negative("suppression", o.suppression);
  if (o.suppression > 1.0) smp.fail_here("suppression", "expected a factor in [0, 1]");
  o.score_activities =
      smp.option<ScoredActivities>("score_activities", "task", {"task", "all"}, parse_scored_activities);
  o.enable_threshold = smp.non_negative("enable_threshold", 0.0);
  if (o.enable_threshold >= 1.0) smp.fail_here("enable_threshold", "expected a value in [0, 1)");
  o.uniform_fallback = smp.flag("uniform_fallback", false);
  o.seed = smp.count("seed", 1);
}

void parse_anytime(const Section& top, AnytimeOptions& o) {
  const Section any = top.sub("anytime");
  any.allow({"initial_size", "step", "call_limit", "time_limit", "stop_when_optimal", "stagnation_calls", "max_calls",
             "refine", "refine_share"});
  o.initial_size = any.count("initial_size", 1, 1);
  o.step = any.count("step", 4, 1);
  o.call_limit = any.positive("call_limit", 10.0);
  o.time_limit = any.positive("time_limit", 600.0);
  o.stop_when_optimal = any.flag("stop_when_optimal", true);
  o.stagnation_calls = any.count("stagnation_calls", o.stagnation_calls);
  o.max_calls = any.count("max_calls", 0);
  o.refine = any.flag("refine", true);
  o.refine_share = any.non_negative("refine_share", 0.05);
  if (o.refine_share >= 1.0) any.fail_here("refine_share", "expected a fraction in [0, 1)");
}

// planner.options of an external planner: pddl (temporal|classical|numeric), grace (s), keep_files (dir).
void parse_planner_options(const Section& pl, const std::filesystem::path& base, PlannerOptions& o) {
  const YAML::Node opt = pl.get("options");
  if (!opt || opt.IsNull()) return;
  if (!opt.IsMap()) pl.fail_here("options", "expected a mapping");
  for (const auto& kv : opt) {
    const std::string key = kv.first.Scalar();
    const std::string field = "options." + key;
    const std::string value = kv.second.IsScalar() ? kv.second.Scalar() : "";
    if (key == "pddl") {
      o.flavour = parse_pddl_flavour(value);
      if (!o.flavour) pl.fail_here(field, "expected temporal, classical or numeric, got '" + value + "'");
    } else if (key == "grace") {
      const std::optional<double> grace = parse_finite(value);
      if (!grace || !(*grace >= 0)) pl.fail_here(field, "expected seconds >= 0");
      o.grace_seconds = *grace;
    } else if (key == "keep_files") {
      if (value.empty()) pl.fail_here(field, "expected a folder");
      o.keep_dir = std::filesystem::path(value).is_relative() ? base / value : std::filesystem::path(value);
    } else {
      pl.fail_here(field, "unknown field (expected one of: grace, keep_files, pddl)");
    }
  }
}

void parse_planner(const Section& top, const std::filesystem::path& base, PlannerOptions& o) {
  const Section pl = top.sub("planner");
  pl.allow({"embedded", "external", "command", "options"});
  if (!pl.has("external")) return;
  o.kind = PlannerKind::external;
  o.preset =
      *parse_planner_preset(pl.choice("external", "", {"popf", "optic", "lpg", "fast-downward", "enhsp", "custom"}));
  o.command = pl.text("command", "");
  if (o.command.empty()) pl.fail_here("command", "missing: the planner binary or a command template");
  o.command = resolve_planner_command(o.preset, o.command, base);
  parse_planner_options(pl, base, o);
}

void parse_outputs(const Section& top, const std::filesystem::path& base, Scenario& sc) {
  const Section wps = top.sub("waypoints");
  wps.allow({"file", "mode"});
  if (wps.present()) {
    if (!wps.has("file")) wps.fail_here("file", "missing, expected a ROSPlan waypoint file (wp0: [x, y, theta])");
    sc.run.waypoints.file = resolve(base, wps.text("file", ""));
    sc.run.waypoints.mode = wps.option<WaypointMode>("mode", "force", {"force", "only"}, parse_waypoint_mode);
  }
  const Section out = top.sub("output");
  out.allow({"json", "svg", "plan"});
  if (out.has("json")) sc.output.json = resolve(base, out.text("json", ""));
  if (out.has("svg")) sc.output.svg = resolve(base, out.text("svg", ""));
  if (out.has("plan")) sc.output.plan = resolve(base, out.text("plan", ""));
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::filesystem::path& file) {
  const std::string name = file.string();
  YAML::Node root;
  try {
    root = load_yaml_text(text);
  } catch (const YAML::Exception& e) {
    fail(name, "", "invalid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root.IsMap()) fail(name, "", "expected a scenario mapping (map, robot, roadmap, activities, task, ...)");
  Scenario sc;
  sc.file = file;
  sc.base_dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  RunOptions& run = sc.run;
  run.origin = name;
  run.base_dir = sc.base_dir;
  const Section top(root, "", name);
  top.allow({"map", "robot", "roadmap", "collision", "plugins", "activities", "preferences", "task", "sampler",
             "anytime", "planner", "waypoints", "output", "device"});
  if (top.has("map")) run.map = resolve(sc.base_dir, top.text("map", ""));
  run.device = top.option<DeviceRequest>("device", "auto", {"cpu", "cuda", "auto"}, parse_device_request);
  parse_robot(top, run);
  parse_roadmap(top, sc.base_dir, run);
  parse_plugins(top, sc.base_dir, run);
  parse_task(top, run.task);
  parse_sampler(top, run.sampler);
  parse_anytime(top, run.anytime);
  parse_planner(top, sc.base_dir, run.planner);
  parse_outputs(top, sc.base_dir, sc);
  return sc;
}

Scenario load_scenario(const std::filesystem::path& file) {
  return parse_scenario(read_file(file, input_limit::yaml), file);
}

namespace {

// A scalar as YAML must read it back: text that would read as another type (or as nothing) is quoted.
void emit_value(YAML::Emitter& out, const Value& v) {
  switch (v.kind()) {
    case Value::Kind::null:
      out << YAML::Null;
      return;
    case Value::Kind::scalar: {
      const bool plain = v.type() != Value::Type::text || (Value::plain(v.text()).type() == Value::Type::text &&
                                                           !v.text().empty() && v.text() != "~" && v.text() != "null");
      if (plain)
        out << v.text();
      else
        out << YAML::DoubleQuoted << v.text();
      return;
    }
    case Value::Kind::list:
      out << YAML::Flow << YAML::BeginSeq;
      for (const Value& item : v.items()) emit_value(out, item);
      out << YAML::EndSeq;
      return;
    case Value::Kind::map:
      out << YAML::BeginMap;
      for (const auto& [k, item] : v.entries()) {
        out << YAML::Key << k << YAML::Value;
        emit_value(out, item);
      }
      out << YAML::EndMap;
      return;
  }
}

void emit_numbers(YAML::Emitter& out, const std::vector<double>& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double x : v) out << format_double(x);
  out << YAML::EndSeq;
}

void emit_plugin(YAML::Emitter& out, const PluginSpec& p, bool activity) {
  out << YAML::BeginMap << YAML::Key << "plugin" << YAML::Value << p.plugin;
  out << YAML::Key << "name" << YAML::Value << p.instance_name();
  if (!p.library.empty()) out << YAML::Key << "library" << YAML::Value << p.library.string();
  if (activity) out << YAML::Key << "pddl_action" << YAML::Value << p.action();
  if (!p.options.is_null()) {
    out << YAML::Key << "options" << YAML::Value;
    emit_value(out, p.options);
  }
  out << YAML::EndMap;
}

template <class T>
void key(YAML::Emitter& out, const char* k, const T& v) {
  out << YAML::Key << k << YAML::Value << v;
}
void key(YAML::Emitter& out, const char* k, double v) {
  out << YAML::Key << k << YAML::Value << format_double(v);
}
void key(YAML::Emitter& out, const char* k, bool v) {
  out << YAML::Key << k << YAML::Value << (v ? "true" : "false");
}

void emit_robot_and_roadmap(YAML::Emitter& out, const RunOptions& r) {
  if (!r.map.empty()) key(out, "map", r.map.string());
  key(out, "device", std::string(to_string(r.device)));
  out << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
  key(out, "name", r.robot.name);
  out << YAML::Key << "start" << YAML::Value;
  emit_numbers(out, r.robot.start);
  key(out, "radius", r.robot.radius);
  key(out, "speed", r.robot.speed);
  key(out, "unknown_is_free", r.robot.unknown_is_free);
  out << YAML::EndMap;
  const RoadmapOptions& rm = r.roadmap;
  out << YAML::Key << "roadmap" << YAML::Value << YAML::BeginMap;
  key(out, "strategy", std::string(to_string(rm.strategy)));
  key(out, "nodes", std::to_string(rm.nodes()));
  key(out, "seed", std::to_string(rm.strategy == RoadmapStrategy::expansion ? rm.expansion.seed : rm.batch.seed));
  key(out, "min_separation", rm.expansion.min_separation);
  key(out, "casting_distance", rm.expansion.casting_distance);
  key(out, "connect_radius", rm.expansion.connect_radius);
  key(out, "attempts", std::to_string(rm.expansion.attempts));
  key(out, "k", std::to_string(rm.batch.k));
  key(out, "connect", std::string(to_string(rm.batch.connect)));
  key(out, "sampler", std::string(to_string(rm.batch.sampler)));
  if (!r.roadmap_cache.empty()) key(out, "cache", r.roadmap_cache.string());
  key(out, "apsp", std::string(to_string(r.apsp)));
  key(out, "memory_budget_mib", r.memory_budget_mib);
  key(out, "densify_nodes", std::to_string(r.densify.nodes));
  key(out, "densify_draws", std::to_string(r.densify.draws));
  out << YAML::EndMap;
}

void emit_plugins_and_task(YAML::Emitter& out, const RunOptions& r) {
  if (r.collision) {
    out << YAML::Key << "collision" << YAML::Value;
    emit_plugin(out, *r.collision, false);
  }
  out << YAML::Key << "plugins" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "paths" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& p : r.plugins.paths) out << p.string();
  out << YAML::EndSeq;
  key(out, "call_limit", r.plugins.calls.call_limit);
  out << YAML::EndMap;
  out << YAML::Key << "activities" << YAML::Value << YAML::BeginSeq;
  for (const PluginSpec& p : r.activities) emit_plugin(out, p, true);
  out << YAML::EndSeq;
  if (!r.preferences.empty()) {
    out << YAML::Key << "preferences" << YAML::Value << YAML::BeginSeq;
    for (const PluginSpec& p : r.preferences) emit_plugin(out, p, false);
    out << YAML::EndSeq;
  }
  out << YAML::Key << "task" << YAML::Value << YAML::BeginMap << YAML::Key << "groups" << YAML::Value << YAML::BeginSeq;
  for (const TaskGroupSpec& g : r.task.groups) {
    out << YAML::BeginMap;
    key(out, "name", g.name);
    out << YAML::Key << "activities" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const std::string& a : g.activities) out << a;
    out << YAML::EndSeq;
    if (g.at_least) key(out, "at_least", std::to_string(*g.at_least));
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (!r.task.precedence.empty()) {
    out << YAML::Key << "precedence" << YAML::Value << YAML::BeginSeq;
    for (const auto& [b, a] : r.task.precedence) out << YAML::Flow << YAML::BeginSeq << b << a << YAML::EndSeq;
    out << YAML::EndSeq;
  }
  if (!r.task.durations.empty()) {
    out << YAML::Key << "durations" << YAML::Value << YAML::BeginMap;
    for (const auto& [id, d] : r.task.durations) key(out, id.c_str(), d);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void emit_search(YAML::Emitter& out, const RunOptions& r) {
  const SamplerOptions& s = r.sampler;
  out << YAML::Key << "sampler" << YAML::Value << YAML::BeginMap;
  key(out, "separation_radius", s.separation_radius);
  key(out, "suppression", s.suppression);
  key(out, "score_activities", std::string(to_string(s.score_activities)));
  key(out, "enable_threshold", s.enable_threshold);
  key(out, "uniform_fallback", s.uniform_fallback);
  key(out, "seed", std::to_string(s.seed));
  out << YAML::EndMap;
  const AnytimeOptions& a = r.anytime;
  out << YAML::Key << "anytime" << YAML::Value << YAML::BeginMap;
  key(out, "initial_size", std::to_string(a.initial_size));
  key(out, "step", std::to_string(a.step));
  key(out, "call_limit", a.call_limit);
  key(out, "time_limit", a.time_limit);
  key(out, "stop_when_optimal", a.stop_when_optimal);
  key(out, "stagnation_calls", std::to_string(a.stagnation_calls));
  key(out, "max_calls", std::to_string(a.max_calls));
  key(out, "refine", a.refine);
  key(out, "refine_share", a.refine_share);
  out << YAML::EndMap;
  if (r.planner.kind == PlannerKind::external) {
    const PlannerOptions& p = r.planner;
    out << YAML::Key << "planner" << YAML::Value << YAML::BeginMap;
    key(out, "external", std::string(to_string(p.preset)));
    key(out, "command", p.command);
    out << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
    if (p.flavour) key(out, "pddl", std::string(to_string(*p.flavour)));
    key(out, "grace", p.grace_seconds);
    if (!p.keep_dir.empty()) key(out, "keep_files", p.keep_dir.string());
    out << YAML::EndMap << YAML::EndMap;
  }
  if (!r.waypoints.file.empty()) {
    out << YAML::Key << "waypoints" << YAML::Value << YAML::BeginMap;
    key(out, "file", r.waypoints.file.string());
    key(out, "mode", std::string(to_string(r.waypoints.mode)));
    out << YAML::EndMap;
  }
}

}  // namespace

std::string scenario_yaml(const Scenario& sc) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  emit_robot_and_roadmap(out, sc.run);
  emit_plugins_and_task(out, sc.run);
  emit_search(out, sc.run);
  if (!sc.output.json.empty() || !sc.output.svg.empty() || !sc.output.plan.empty()) {
    out << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
    if (!sc.output.json.empty()) key(out, "json", sc.output.json.string());
    if (!sc.output.svg.empty()) key(out, "svg", sc.output.svg.string());
    if (!sc.output.plan.empty()) key(out, "plan", sc.output.plan.string());
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace {

// Every string in a plugin's options that names an existing regular file (relative to the scenario).
void add_option_files(const Value& v, const std::filesystem::path& base, const std::string& role, RunFiles& files) {
  if (v.is_scalar()) {
    if (v.text().empty() || v.text().size() > 4096) return;
    std::filesystem::path p = v.text();
    if (p.is_relative()) p = base / p;
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) files.add_input(p, role);
    return;
  }
  for (const Value& item : v.items()) add_option_files(item, base, role, files);
  for (const auto& [key, item] : v.entries()) add_option_files(item, base, role + "." + key, files);
}

void add_plugin_inputs(const PluginSpec& spec, const std::filesystem::path& base, RunFiles& files) {
  const std::string role = spec.instance_name() + ".options";
  if (!spec.library.empty()) files.add_input(spec.library, spec.instance_name() + ".library");
  add_option_files(spec.options, base, role, files);
}

}  // namespace

void add_scenario_inputs(const Scenario& sc, RunFiles& files) {
  files.add_input(sc.file, "scenario");
  if (!sc.run.map.empty()) {
    files.add_input(sc.run.map, "map");
    try {
      // The image the map names; a map that does not parse is reported when it is loaded.
      const RosMap map = parse_ros_map_yaml(read_file(sc.run.map, input_limit::yaml), sc.run.map);
      files.add_input(map.image_path, "map image");
    } catch (const Error&) {
    }
  }
  files.add_input(sc.run.waypoints.file, "waypoints.file");
  if (sc.run.collision) add_plugin_inputs(*sc.run.collision, sc.base_dir, files);
  for (const PluginSpec& p : sc.run.activities) add_plugin_inputs(p, sc.base_dir, files);
  for (const PluginSpec& p : sc.run.preferences) add_plugin_inputs(p, sc.base_dir, files);
}

}  // namespace taws
