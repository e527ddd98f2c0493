#include "taws/scenario/Scenario.h"

#include <cctype>
#include <cmath>
#include <set>

#include "taws/core/AtomicFile.h"
#include "taws/core/MemoryBudget.h"
#include "taws/core/Error.h"
#include "taws/core/Yaml.h"

namespace taws {

namespace {

// Reads one mapping, refusing keys it does not know.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& file) : node_(node), path_(std::move(path)), file_(file) {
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
  bool has(const std::string& key) const { const auto n = get(key); return n && !n.IsNull(); }

  double number(const std::string& key, double fallback) const {
    const YAML::Node n = get(key);
    if (!n || n.IsNull()) return fallback;
    return to_number(n, key);
  }
  double to_number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail_here(key, "expected a number");
    const std::string s = n.Scalar();
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) fail_here(key, "expected a number, got '" + s + "'");
    return v;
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
  std::string choice(const std::string& key, const std::string& fallback, std::initializer_list<const char*> options) const {
    const std::string v = text(key, fallback);
    std::string list;
    for (const char* o : options) {
      if (v == o) return v;
      list += (list.empty() ? "" : ", ") + std::string(o);
    }
    fail_here(key, "expected one of " + list + ", got '" + v + "'");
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

PluginUse parse_plugin(const Section& s, const std::filesystem::path& base) {
  s.allow({"plugin", "name", "library", "options", "pddl_action"});
  PluginUse u;
  u.plugin = s.text("plugin", "");
  if (u.plugin.empty()) s.fail_here("plugin", "missing, expected a plugin template name (see taws plugins)");
  u.name = s.text("name", u.plugin);
  if (s.has("library")) u.library = resolve(base, s.text("library", ""));
  u.options = s.get("options");
  if (u.options && !u.options.IsNull() && !u.options.IsMap()) s.fail_here("options", "expected a mapping");
  u.where = s.file() + ": " + s.path();
  u.pddl_action = s.text("pddl_action", "do_" + u.plugin);
  for (char c : u.pddl_action) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) {
      s.fail_here("pddl_action", "expected a PDDL name (letters, digits, '_', '-')");
    }
  }
  return u;
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::filesystem::path& file) {
  const std::string name = file.string();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(name, "", "invalid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root.IsMap()) fail(name, "", "expected a scenario mapping (map, robot, roadmap, activities, task, ...)");
  Scenario sc;
  sc.file = file;
  sc.base_dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  const Section top(root, "", name);
  top.allow({"map", "robot", "roadmap", "collision", "plugins", "activities", "preferences", "task", "sampler",
             "anytime", "planner", "waypoints", "output", "device"});

  if (top.has("map")) sc.map = resolve(sc.base_dir, top.text("map", ""));
  sc.device = top.choice("device", "auto", {"cpu", "cuda", "auto"});

  const Section robot = top.sub("robot");
  if (!robot.present()) top.fail_here("robot", "missing, expected {start: [x, y], radius, speed}");
  robot.allow({"name", "start", "radius", "speed", "unknown_is_free"});
  sc.robot_name = robot.text("name", "kenny");
  sc.start = robot.numbers("start");
  if (sc.start.empty()) robot.fail_here("start", "missing, expected [x, y] (metres) or a configuration");
  sc.robot_radius = robot.non_negative("radius", 0.0);
  sc.speed = robot.positive("speed", 1.0);
  sc.unknown_is_free = robot.flag("unknown_is_free", false);

  const Section rm = top.sub("roadmap");
  rm.allow({"strategy", "nodes", "seed", "casting_distance", "min_separation", "connect_radius", "attempts", "k",
            "connect", "sampler", "cache", "apsp", "memory_budget_mib", "densify_nodes", "densify_draws"});
  sc.strategy = rm.choice("strategy", "expansion", {"expansion", "batch"});
  const std::uint64_t nodes = rm.count("nodes", 1000, 1);
  const std::uint64_t seed = rm.count("seed", 1);
  sc.expansion.nodes = nodes;
  sc.expansion.seed = seed;
  sc.expansion.casting_distance = rm.positive("casting_distance", sc.expansion.casting_distance);
  sc.expansion.min_separation = rm.non_negative("min_separation", sc.expansion.min_separation);
  sc.expansion.connect_radius = rm.positive("connect_radius", sc.expansion.connect_radius);
  sc.expansion.attempts = rm.count("attempts", sc.expansion.attempts);
  sc.batch.nodes = nodes;
  sc.batch.seed = seed;
  sc.batch.k = rm.count("k", sc.batch.k, 1);
  sc.batch.radius = sc.expansion.connect_radius;
  const std::string connect = rm.choice("connect", "knn", {"knn", "radius"});
  sc.batch.connect = connect == "radius" ? ConnectRule::radius : ConnectRule::k_nearest;
  const std::string seq = rm.choice("sampler", "uniform", {"uniform", "halton"});
  sc.batch.sampler = seq == "halton" ? SampleSequence::halton : SampleSequence::uniform;
  if (rm.has("cache")) sc.roadmap_cache = resolve(sc.base_dir, rm.text("cache", ""));
  sc.apsp = rm.choice("apsp", "auto", {"auto", "dijkstra", "floyd-warshall"});
  sc.memory_budget_mib = rm.positive("memory_budget_mib", 4096);
  sc.densify_nodes = rm.count("densify_nodes", sc.densify_nodes);
  sc.densify_draws = rm.count("densify_draws", sc.densify_draws);
  // Refuse a roadmap that cannot fit before any map is read (densification adds nodes too).
  const std::uint64_t degree = sc.strategy == "batch" && sc.batch.connect == ConnectRule::k_nearest ? sc.batch.k
                                                                                                      : kRadiusDegreeEstimate;
  if (const std::string why = roadmap_size_problem(nodes + sc.densify_nodes, sc.start.size(), degree); !why.empty()) {
    rm.fail_here("nodes", why);
  }

  if (top.has("collision")) sc.collision = parse_plugin(top.sub("collision"), sc.base_dir);
  if (sc.map.empty() && !sc.collision) top.fail_here("map", "missing, expected a ROS map YAML (or a collision plugin)");
  if (!sc.map.empty() && sc.collision) top.fail_here("collision", "give either a map or a collision plugin, not both");

  const Section plugins = top.sub("plugins");
  plugins.allow({"paths", "call_limit"});
  sc.plugin_call_limit = plugins.non_negative("call_limit", sc.plugin_call_limit);
  if (const YAML::Node paths = plugins.get("paths"); paths && !paths.IsNull()) {
    if (!paths.IsSequence()) plugins.fail_here("paths", "expected a list of folders or files");
    for (const auto& p : paths) sc.plugin_paths.push_back(resolve(sc.base_dir, p.Scalar()));
  }

  const auto plugin_list = [&](const char* key, std::vector<PluginUse>& out) {
    const YAML::Node list = top.get(key);
    if (!list || list.IsNull()) return;
    if (!list.IsSequence()) top.fail_here(key, "expected a list of {plugin, name, options}");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Section s(list[i], std::string(key) + "[" + std::to_string(i) + "]", name);
      out.push_back(parse_plugin(s, sc.base_dir));
      if (!names.insert(out.back().name).second) s.fail_here("name", "two instances named '" + out.back().name + "'");
    }
  };
  plugin_list("activities", sc.activities);
  plugin_list("preferences", sc.preferences);
  if (sc.activities.empty()) top.fail_here("activities", "missing, expected at least one activity plugin");

  const Section task = top.sub("task");
  if (!task.present()) top.fail_here("task", "missing, expected {groups: [...]}");
  task.allow({"groups", "precedence", "durations"});
  const YAML::Node groups = task.get("groups");
  if (!groups || !groups.IsSequence() || groups.size() == 0) task.fail_here("groups", "expected a non-empty list of groups");
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const Section g(groups[i], "task.groups[" + std::to_string(i) + "]", name);
    g.allow({"name", "activities", "at_least"});
    ScenarioGroup group;
    group.name = g.text("name", "group_" + std::to_string(i));
    const YAML::Node acts = g.get("activities");
    if (!acts || !acts.IsSequence() || acts.size() == 0) g.fail_here("activities", "expected a non-empty list of activity ids");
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
    sc.task.groups.push_back(std::move(group));
  }
  if (const YAML::Node prec = task.get("precedence"); prec && !prec.IsNull()) {
    if (!prec.IsSequence()) task.fail_here("precedence", "expected a list of [before, after] pairs");
    for (std::size_t i = 0; i < prec.size(); ++i) {
      const YAML::Node p = prec[i];
      if (!p.IsSequence() || p.size() != 2 || !p[0].IsScalar() || !p[1].IsScalar()) {
        task.fail_here("precedence[" + std::to_string(i) + "]", "expected [before, after] activity ids");
      }
      sc.task.precedence.emplace_back(p[0].Scalar(), p[1].Scalar());
    }
  }
  const Section durations = task.sub("durations");
  if (durations.present()) {
    for (const auto& kv : task.get("durations")) {
      const std::string id = kv.first.Scalar();
      const double v = durations.to_number(kv.second, id);
      if (v < 0) durations.fail_here(id, "expected a duration >= 0 seconds");
      sc.task.durations.emplace_back(id, v);
    }
  }

  const Section smp = top.sub("sampler");
  smp.allow({"separation_radius", "suppression", "score_activities", "enable_threshold", "uniform_fallback", "seed"});
  sc.sampler.separation_radius = smp.non_negative("separation_radius", sc.sampler.separation_radius);
  sc.sampler.suppression = smp.non_negative("suppression", sc.sampler.suppression);
  if (sc.sampler.suppression > 1.0) smp.fail_here("suppression", "expected a factor in [0, 1]");
  sc.sampler.score_all_activities = smp.choice("score_activities", "task", {"task", "all"}) == "all";
  sc.sampler.enable_threshold = smp.non_negative("enable_threshold", 0.0);
  if (sc.sampler.enable_threshold >= 1.0) smp.fail_here("enable_threshold", "expected a value in [0, 1)");
  sc.sampler.uniform_fallback = smp.flag("uniform_fallback", false);
  sc.sampler.seed = smp.count("seed", 1);

  const Section any = top.sub("anytime");
  any.allow({"initial_size", "step", "call_limit", "time_limit", "stop_when_optimal", "stagnation_calls", "max_calls",
             "refine", "refine_share"});
  sc.anytime.initial_size = any.count("initial_size", 1, 1);
  sc.anytime.step = any.count("step", 4, 1);
  sc.anytime.call_limit = any.positive("call_limit", 10.0);
  sc.anytime.time_limit = any.positive("time_limit", 600.0);
  sc.anytime.stop_when_optimal = any.flag("stop_when_optimal", true);
  sc.anytime.stagnation_calls = any.count("stagnation_calls", sc.anytime.stagnation_calls);
  sc.anytime.max_calls = any.count("max_calls", 0);
  sc.anytime.refine = any.flag("refine", true);
  sc.anytime.refine_share = any.non_negative("refine_share", 0.05);
  if (sc.anytime.refine_share >= 1.0) any.fail_here("refine_share", "expected a fraction in [0, 1)");

  const Section pl = top.sub("planner");
  pl.allow({"embedded", "external", "command", "options"});
  if (pl.has("external")) {
    sc.planner.kind = "external";
    sc.planner.preset = pl.choice("external", "", {"popf", "optic", "lpg", "fast-downward", "enhsp", "custom"});
    sc.planner.command = pl.text("command", "");
    if (sc.planner.command.empty()) pl.fail_here("command", "missing: the planner binary or a command template");
  }
  sc.planner.options = pl.get("options");

  const Section wps = top.sub("waypoints");
  wps.allow({"file", "mode"});
  if (wps.present()) {
    if (!wps.has("file")) wps.fail_here("file", "missing, expected a ROSPlan waypoint file (wp0: [x, y, theta])");
    sc.waypoints.file = resolve(sc.base_dir, wps.text("file", ""));
    sc.waypoints.mode = wps.choice("mode", "force", {"force", "only"});
  }

  const Section out = top.sub("output");
  out.allow({"json", "svg", "plan"});
  if (out.has("json")) sc.output.json = resolve(sc.base_dir, out.text("json", ""));
  if (out.has("svg")) sc.output.svg = resolve(sc.base_dir, out.text("svg", ""));
  if (out.has("plan")) sc.output.plan = resolve(sc.base_dir, out.text("plan", ""));
  return sc;
}

Scenario load_scenario(const std::filesystem::path& file) { return parse_scenario(read_file(file), file); }

}  // namespace taws
