// taws plugins: list every plugin library on the search path (explicit
// --path entries, TAWS_PLUGIN_PATH, the built-in folder; never the current
// directory) with its templates, their kinds and options, and the libraries
// that fail to load with their error. `taws plugins describe LIB.so` does the
// same for one file. Text by default, --json for machines.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/Commands.h"
#include "taws/core/Error.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/PluginOptions.h"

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
};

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

  if (o.json) {
    json path = json::array(), libs = json::array(), failed = json::array();
    for (const SearchEntry& e : entries) path.push_back({{"path", e.path.string()}, {"source", e.source}});
    for (const auto& lib : libraries) libs.push_back(library_json(lib));
    for (const auto& [file, error] : failures) failed.push_back({{"path", file.string()}, {"error", error}});
    std::cout << json{{"search_path", path}, {"libraries", libs}, {"failures", failed}}.dump(2) << std::endl;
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
  return {sub, [o, describe] { return describe->parsed() ? run_describe(*o) : run_list(*o); }};
}

}  // namespace taws::cli
