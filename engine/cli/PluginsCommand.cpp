// taws plugins: list every plugin library on the search path (explicit
// --path entries, TAWS_PLUGIN_PATH, the built-in folder; never the current
// directory) with its templates, their kinds and options, and the libraries
// that fail to load with their error. `taws plugins describe LIB.so` does the
// same for one file. Text by default, --json for machines.
//
// For plugin authors: `taws plugins check LIB.so [--options FILE] [--map M]`
// runs the conformance checks on every template of a library (exit status 1
// when one fails), and `taws plugins eval LIB.so TEMPLATE (--at X,Y | --grid)`
// prints an instance's values at configurations or over a grid of the map,
// or draws them (--svg FILE).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/Commands.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Parse.h"
#include "taws/core/Yaml.h"
#include "taws/map/MapIO.h"
#include "taws/map/OccupancyGrid.h"
#include "taws/plugins/PluginCheck.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/PluginOptions.h"
#include "taws/report/MapDrawing.h"
#include "taws/report/Svg.h"

namespace taws::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kLibraryExtension = ".so";
constexpr const char* kIndent = "  ";

struct PluginsOptions {
  std::vector<std::string> paths;
  bool json = false;
  std::string describe_file;
  bool describe_json = false;
  // check and eval
  std::string library;
  std::string options_file;  // YAML: {TEMPLATE: {options}}
  std::string map;           // ROS map YAML; default: the built-in check scene
  bool check_json = false;
  std::string template_name;
  std::vector<std::string> at;  // "x,y"
  bool grid = false;
  double step = 0.0;  // metres; 0: 60 cells across the map
  std::string function;
  std::string svg;
};

// The scene of checks and probes without --map: 10 m x 10 m at 5 cm with a
// wall at x in [6, 6.2), y in [2, 8) that blocks some lines of sight.
constexpr std::uint32_t kCheckCells = 200;
constexpr double kCheckResolution = 0.05;
constexpr std::uint32_t kWallX0 = 120, kWallX1 = 124, kWallY0 = 40, kWallY1 = 160;
constexpr double kGridCellsAcross = 60.0;

std::string str(const char* s) {
  return s ? std::string(s) : std::string();
}

// One entry of the search path and where it came from.
struct SearchEntry {
  fs::path path;
  std::string source;  // "--path", "TAWS_PLUGIN_PATH" or "built-in"
};

// The registry's search path, labelled. PluginRegistry lists the explicit
// paths first, then TAWS_PLUGIN_PATH, then the built-in folder.
std::vector<SearchEntry> labelled_search_path(const PluginRegistry& registry, std::size_t explicit_count) {
  const auto& search = registry.search_path();
  const fs::path builtin = PluginRegistry::builtin_folder();
  std::vector<SearchEntry> out;
  for (std::size_t i = 0; i < search.size(); ++i) {
    std::string source = "TAWS_PLUGIN_PATH";
    if (i < explicit_count)
      source = "--path";
    else if (i + 1 == search.size() && !builtin.empty() && search[i] == builtin)
      source = "built-in";
    out.push_back({search[i], source});
  }
  return out;
}

// A search path entry's libraries: a folder's *.so files in name order, or
// the entry itself (a file, or something missing, which then fails to load).
std::vector<fs::path> libraries_in(const fs::path& entry) {
  std::error_code ec;
  if (!fs::is_directory(entry, ec)) return {entry};
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(entry, ec)) {
    if (e.path().extension() == kLibraryExtension) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The templates of a library, in table order: activities, preferences, back ends.
std::vector<PluginTemplateRef> templates_of(const std::shared_ptr<PluginLibrary>& lib) {
  const taws_plugin_library& t = lib->table();
  std::vector<PluginTemplateRef> out;
  for (std::uint32_t i = 0; i < t.activity_template_count; ++i)
    out.push_back({lib, PluginKind::activity, t.activity_templates[i]});
  for (std::uint32_t i = 0; i < t.preference_template_count; ++i)
    out.push_back({lib, PluginKind::preference, t.preference_templates[i]});
  for (std::uint32_t i = 0; i < t.collision_backend_count; ++i)
    out.push_back({lib, PluginKind::collision, t.collision_backends[i]});
  return out;
}

bool bounded(double lo, double hi) {
  return !(lo == 0.0 && hi == 0.0);
}

json field_json(const taws_field_decl& f) {
  json j = {{"name", str(f.name)},
            {"type", to_string(f.type)},
            {"required", f.default_value == nullptr},
            {"help", str(f.help)}};
  if (f.default_value) j["default"] = f.default_value;
  if (bounded(f.min_value, f.max_value)) j["bounds"] = {f.min_value, f.max_value};
  return j;
}

json option_json(const taws_option_decl& d) {
  json j = {{"name", str(d.name)},
            {"type", to_string(d.type)},
            {"required", !d.default_value},
            {"help", str(d.help)},
            {"text", describe_option(d)}};
  if (d.default_value) j["default"] = d.default_value;
  // For lists and records the bounds are on their length.
  if (bounded(d.min_value, d.max_value)) j["bounds"] = {d.min_value, d.max_value};
  if (d.choices) {
    json choices = json::array();
    std::string all = d.choices;
    for (std::size_t pos = 0; pos <= all.size();) {
      const std::size_t bar = all.find('|', pos);
      choices.push_back(all.substr(pos, bar == std::string::npos ? std::string::npos : bar - pos));
      if (bar == std::string::npos) break;
      pos = bar + 1;
    }
    j["choices"] = choices;
  }
  if (d.type == TAWS_OPTION_RECORDS) {
    json fields = json::array();
    for (std::uint32_t f = 0; f < d.field_count && d.fields; ++f) fields.push_back(field_json(d.fields[f]));
    j["fields"] = fields;
    if (d.default_key) j["default_key"] = d.default_key;
  }
  return j;
}

json library_json(const std::shared_ptr<PluginLibrary>& lib) {
  json templates = json::array();
  for (const PluginTemplateRef& ref : templates_of(lib)) {
    json options = json::array();
    for (std::uint32_t i = 0; i < ref.option_count(); ++i) options.push_back(option_json(ref.options()[i]));
    templates.push_back({{"kind", to_string(ref.kind)},
                         {"name", ref.name()},
                         {"description", ref.description()},
                         {"serial", (ref.flags() & TAWS_FLAG_SERIAL) != 0},
                         {"options", options}});
  }
  return {{"path", lib->path().string()},
          {"name", lib->name()},
          {"version", lib->version()},
          {"description", lib->description()},
          {"abi_version", lib->table().abi_version},
          {"templates", templates}};
}

void print_library(std::ostream& out, const std::shared_ptr<PluginLibrary>& lib) {
  out << lib->path().string() << "\n";
  out << kIndent << lib->name() << (lib->version().empty() ? "" : " " + lib->version());
  if (!lib->description().empty()) out << ": " << lib->description();
  out << "\n";
  const auto templates = templates_of(lib);
  if (templates.empty()) out << kIndent << "(no templates)\n";
  for (const PluginTemplateRef& ref : templates) {
    out << kIndent << to_string(ref.kind) << " '" << ref.name() << "'";
    if (ref.flags() & TAWS_FLAG_SERIAL) out << " (serial)";
    if (!ref.description().empty()) out << ": " << ref.description();
    out << "\n";
    if (ref.option_count() == 0) out << kIndent << kIndent << "no options\n";
    for (std::uint32_t i = 0; i < ref.option_count(); ++i) {
      out << kIndent << kIndent << describe_option(ref.options()[i]) << "\n";
    }
  }
}

int run_list(const PluginsOptions& o) {
  PluginSearchOptions search;
  for (const auto& p : o.paths) search.paths.emplace_back(p);
  PluginRegistry registry(search);
  const std::vector<SearchEntry> entries = labelled_search_path(registry, o.paths.size());

  // Load each file once, even when two entries reach it.
  std::vector<std::shared_ptr<PluginLibrary>> libraries;
  std::vector<std::pair<fs::path, std::string>> failures;
  std::vector<fs::path> seen;
  for (const SearchEntry& entry : entries) {
    for (const fs::path& file : libraries_in(entry.path)) {
      std::error_code ec;
      const fs::path absolute = fs::absolute(file, ec);
      if (std::find(seen.begin(), seen.end(), absolute) != seen.end()) continue;
      seen.push_back(absolute);
      try {
        libraries.push_back(registry.load(file));
      } catch (const Error& e) {
        failures.emplace_back(file, e.what());
      }
    }
  }

  // The same template name in several libraries: the first on the path is used.
  const std::vector<PluginNameClash> clashes = name_clashes(libraries);
  if (o.json) {
    json path = json::array(), libs = json::array(), failed = json::array(), clashed = json::array();
    for (const SearchEntry& e : entries) path.push_back({{"path", e.path.string()}, {"source", e.source}});
    for (const auto& lib : libraries) libs.push_back(library_json(lib));
    for (const auto& [file, error] : failures) failed.push_back({{"path", file.string()}, {"error", error}});
    for (const PluginNameClash& c : clashes) {
      json files = json::array();
      for (const fs::path& f : c.libraries) files.push_back(f.string());
      clashed.push_back({{"kind", to_string(c.kind)}, {"name", c.name}, {"libraries", files}});
    }
    std::cout << json{{"search_path", path}, {"libraries", libs}, {"failures", failed}, {"clashes", clashed}}.dump(2)
              << std::endl;
    return kExitOk;
  }
  std::cout << "Search path (explicit --path, TAWS_PLUGIN_PATH, built-in; never the current "
               "directory):\n";
  if (entries.empty()) std::cout << kIndent << "(empty)\n";
  for (const SearchEntry& e : entries) std::cout << kIndent << e.path.string() << " (" << e.source << ")\n";
  for (const auto& lib : libraries) {
    std::cout << "\n";
    print_library(std::cout, lib);
  }
  if (!clashes.empty()) {
    std::cout << "\nTemplate names offered by more than one library (the first on the search path is used):\n";
    for (const PluginNameClash& c : clashes) std::cout << kIndent << describe(c) << "\n";
  }
  if (!failures.empty()) {
    std::cout << "\nLibraries that failed to load:\n";
    for (const auto& [file, error] : failures) std::cout << kIndent << error << "\n";
  }
  if (libraries.empty() && failures.empty()) std::cout << "\nNo plugin libraries found.\n";
  return kExitOk;
}

int run_describe(const PluginsOptions& o) {
  // Only this file: no search path at all.
  PluginRegistry registry(PluginSearchOptions{{}, false, false});
  const auto lib = registry.load(o.describe_file);  // throws Error naming the file and the problem
  if (o.json || o.describe_json) {
    std::cout << library_json(lib).dump(2) << std::endl;
  } else {
    print_library(std::cout, lib);
  }
  return kExitOk;
}

// The map of the scene, owned here because the checker keeps a reference.
struct Scene {
  OccupancyGrid grid;
  std::unique_ptr<GridCollisionChecker> checker;
  std::unique_ptr<PluginHost> host;
};

std::unique_ptr<Scene> make_scene(const PluginsOptions& o) {
  auto scene = std::make_unique<Scene>();
  fs::path base = fs::current_path();
  if (!o.map.empty()) {
    scene->grid = load_ros_map(o.map).grid;
  } else {
    scene->grid = OccupancyGrid(kCheckCells, kCheckCells, kCheckResolution, {});
    for (std::uint32_t y = 0; y < kCheckCells; ++y)
      for (std::uint32_t x = 0; x < kCheckCells; ++x) {
        const bool wall = x >= kWallX0 && x < kWallX1 && y >= kWallY0 && y < kWallY1;
        scene->grid.set(x, y, wall ? CellState::occupied : CellState::free);
      }
  }
  if (!o.options_file.empty()) base = fs::absolute(o.options_file).parent_path();
  scene->checker = std::make_unique<GridCollisionChecker>(scene->grid);
  scene->host = std::make_unique<PluginHost>(scene->checker.get(), base);
  return scene;
}

// {TEMPLATE: {options}} from --options (null without one).
Value read_options_file(const std::string& file) {
  if (file.empty()) return Value();
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    fail(file, "", "cannot read the options file");
  } catch (const YAML::Exception& e) {
    fail(file, "", "invalid YAML: " + e.msg);
  }
  Value v = value_from_yaml(doc);
  if (!v.is_null() && !v.is_map()) fail(file, "", "expected a mapping of template names to their options");
  return v;
}

int run_check(const PluginsOptions& o) {
  PluginRegistry registry(PluginSearchOptions{{}, false, false});
  const auto lib = registry.load(o.library);
  const auto scene = make_scene(o);
  PluginCheckOptions options;
  options.options = read_options_file(o.options_file);
  options.where = o.options_file.empty() ? std::string("defaults") : o.options_file;
  const std::vector<PluginCheckResult> results = check_plugin_library(lib, *scene->host, options);
  std::size_t failed = 0;
  for (const PluginCheckResult& r : results) failed += r.outcome == PluginCheckResult::Outcome::failed ? 1 : 0;
  if (o.check_json) {
    json checks = json::array();
    for (const PluginCheckResult& r : results) {
      checks.push_back(
          {{"subject", r.subject}, {"check", r.check}, {"outcome", to_string(r.outcome)}, {"detail", r.detail}});
    }
    std::cout << json{{"library", lib->path().string()}, {"checks", checks}, {"failed", failed}}.dump(2) << std::endl;
  } else {
    std::cout << lib->path().string() << ": " << lib->name() << (lib->version().empty() ? "" : " " + lib->version())
              << "\n";
    std::string subject;
    for (const PluginCheckResult& r : results) {
      if (r.subject != subject) std::cout << kIndent << (subject = r.subject) << "\n";
      std::string outcome = to_string(r.outcome);
      outcome.resize(8, ' ');
      std::cout << kIndent << kIndent << outcome << r.check << (r.detail.empty() ? "" : ": " + r.detail) << "\n";
    }
    std::cout << results.size() << " checks, " << failed << " failed\n";
  }
  return failed ? kExitFailure : kExitOk;
}

std::pair<double, double> parse_point(const std::string& text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) fail("--at", "", "expected X,Y, got '" + text + "'");
  const auto x = parse_finite(text.substr(0, comma)), y = parse_finite(text.substr(comma + 1));
  if (!x || !y) fail("--at", "", "expected two numbers X,Y, got '" + text + "'");
  return {*x, *y};
}

// White (0) to dark green (1), as #rrggbb.
std::string value_colour(float v) {
  const double t = std::isfinite(v) ? std::clamp(double(v), 0.0, 1.0) : 0.0;
  const auto channel = [t](double from, double to) { return int(std::lround(from + (to - from) * t)); };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", channel(255, 0), channel(255, 109), channel(255, 44));
  return buf;
}

int run_eval(const PluginsOptions& o) {
  if (o.at.empty() == !o.grid) fail("taws plugins eval", "", "give --at X,Y (repeatable) or --grid");
  if (!o.svg.empty() && !o.grid) fail("taws plugins eval", "--svg", "draws a --grid");
  PluginRegistry registry(PluginSearchOptions{{}, false, false});
  const auto lib = registry.load(o.library);
  const bool activity = lib->find_activity_template(o.template_name) != nullptr;
  if (!activity && !lib->find_preference_template(o.template_name)) {
    fail(o.library, "", "provides no activity or preference template named '" + o.template_name + "'");
  }
  const auto scene = make_scene(o);
  const Value all = read_options_file(o.options_file);
  const Value* given = all.is_map() ? all.find(o.template_name) : nullptr;
  const Value options = given ? *given : Value();
  const std::string where =
      (o.options_file.empty() ? std::string("defaults") : o.options_file) + ": " + o.template_name;
  const PluginTemplateRef ref =
      registry.find(activity ? PluginKind::activity : PluginKind::preference, o.template_name, o.library);
  std::unique_ptr<ScoringPlugin> plugin;
  std::vector<std::string> ids;
  if (activity) {
    auto a = std::make_unique<ActivityPlugin>(ref, o.template_name, options, *scene->host, where);
    for (const auto& i : a->activities()) ids.push_back(i.id);
    plugin = std::move(a);
  } else {
    auto p = std::make_unique<PreferencePlugin>(ref, o.template_name, options, *scene->host, where);
    for (const auto& i : p->preferences()) ids.push_back(i.id);
    plugin = std::move(p);
  }
  const OccupancyGrid& g = scene->grid;
  std::vector<double> q;
  double step = o.step;
  const double x0 = g.origin().x, y0 = g.origin().y;
  const double w = g.width() * g.resolution(), h = g.height() * g.resolution();
  std::size_t columns = 0, rows = 0;
  if (o.grid) {
    if (step <= 0) step = std::max(w, h) / kGridCellsAcross;
    columns = std::size_t(std::ceil(w / step));
    rows = std::size_t(std::ceil(h / step));
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < columns; ++c) q.insert(q.end(), {x0 + (c + 0.5) * step, y0 + (r + 0.5) * step});
  } else {
    for (const std::string& text : o.at) {
      const auto [x, y] = parse_point(text);
      q.insert(q.end(), {x, y});
    }
  }
  const std::size_t n = q.size() / 2, f = plugin->function_count();
  std::vector<float> values(f * n);
  plugin->evaluate(q, 2, 0, f, values.data(), n);
  std::size_t shown = 0;
  if (!o.function.empty()) {
    const auto it = std::find(ids.begin(), ids.end(), o.function);
    if (it == ids.end()) fail("--function", "", "the instance has no function '" + o.function + "'");
    shown = std::size_t(it - ids.begin());
  }
  if (!o.svg.empty()) {
    Svg svg = make_map_canvas(g);
    draw_map(svg, g, nullptr);
    svg.begin_group("values");
    for (std::size_t i = 0; i < n; ++i) {
      const double cx = q[2 * i], cy = q[2 * i + 1];
      svg.rect(cx - step / 2, cy - step / 2, cx + step / 2, cy + step / 2, value_colour(values[shown * n + i]), 0.7);
    }
    svg.end_group();
    svg.text(x0 + 0.02 * w, y0 + 0.97 * h, o.template_name + ": " + ids[shown] + " (white 0, green 1)", 14.0,
             "#000000");
    write_file_atomic(o.svg, svg.str());
    std::cout << "wrote " << o.svg << " (" << ids[shown] << ", " << n << " cells of " << format_double(step) << " m)\n";
    return kExitOk;
  }
  std::cout << "x\ty";
  for (const std::string& id : ids) std::cout << "\t" << id;
  std::cout << "\n";
  for (std::size_t i = 0; i < n; ++i) {
    std::cout << format_double(q[2 * i]) << "\t" << format_double(q[2 * i + 1]);
    for (std::size_t j = 0; j < f; ++j) std::cout << "\t" << format_double(values[j * n + i]);
    std::cout << "\n";
  }
  return kExitOk;
}

}  // namespace

Command add_plugins_command(CLI::App& app) {
  auto o = std::make_shared<PluginsOptions>();
  CLI::App* sub =
      app.add_subcommand("plugins", "List the plugin libraries on the search path with their templates and options");
  sub->add_option("--path", o->paths,
                  "Plugin folder or library file to search first (repeatable); then TAWS_PLUGIN_PATH, then the "
                  "built-in folder");
  sub->add_flag("--json", o->json, "Print JSON instead of text");
  CLI::App* describe = sub->add_subcommand("describe", "Describe one plugin library file");
  describe->add_option("library", o->describe_file, "The plugin library (.so)")->required();
  describe->add_flag("--json", o->describe_json, "Print JSON instead of text");

  CLI::App* check = sub->add_subcommand(
      "check", "Run the conformance checks on every template of a plugin library (exit status 1 when one fails)");
  check->add_option("library", o->library, "The plugin library (.so)")->required();
  check->add_option("--options", o->options_file, "YAML file: {TEMPLATE: {option: value, ...}, ...}");
  check->add_option("--map", o->map, "ROS map YAML of the scene (default: 10 m x 10 m with a wall)");
  check->add_flag("--json", o->check_json, "Print JSON instead of text");

  CLI::App* eval = sub->add_subcommand("eval", "Evaluate an activity or preference template at configurations");
  eval->add_option("library", o->library, "The plugin library (.so)")->required();
  eval->add_option("template", o->template_name, "The template")->required();
  eval->add_option("--options", o->options_file, "YAML file: {TEMPLATE: {option: value, ...}, ...}");
  eval->add_option("--map", o->map, "ROS map YAML of the scene (default: 10 m x 10 m with a wall)");
  eval->add_option("--at", o->at, "A configuration X,Y (repeatable)");
  eval->add_flag("--grid", o->grid, "Every cell of a grid over the map");
  eval->add_option("--step", o->step, "Grid cell size, metres (default: 60 cells across)");
  eval->add_option("--function", o->function, "The function drawn by --svg (default: the first)");
  eval->add_option("--svg", o->svg, "Draw the --grid values over the map into this SVG file");
  return {sub, [o, describe, check, eval] {
            if (describe->parsed()) return run_describe(*o);
            if (check->parsed()) return run_check(*o);
            if (eval->parsed()) return run_eval(*o);
            return run_list(*o);
          }};
}

}  // namespace taws::cli
