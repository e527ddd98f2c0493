#pragma once
// Loading plugin libraries: dlopen(RTLD_NOW | RTLD_LOCAL) from explicit paths,
// TAWS_PLUGIN_PATH and the built-in plugin folder (never the current directory
// implicitly), version negotiation, and the lookup of templates by name.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "taws/plugin.h"

namespace taws {

// Every failure names the library file and the problem.
class PluginLibrary {
 public:
  // Throws Error: missing file, not a shared object, missing entry point, ABI
  // mismatch, failing entry point, malformed library table.
  static std::shared_ptr<PluginLibrary> open(const std::filesystem::path& file);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const taws_plugin_library& table() const { return *table_; }
  std::string name() const;
  std::string version() const;
  std::string description() const;

  const taws_activity_template* find_activity_template(const std::string& name) const;
  const taws_preference_template* find_preference_template(const std::string& name) const;
  const taws_collision_backend* find_collision_backend(const std::string& name) const;

 private:
  PluginLibrary() = default;
  std::filesystem::path path_;
  void* handle_ = nullptr;
  const taws_plugin_library* table_ = nullptr;
};

// "TAWS_STATUS_INVALID_ARGUMENT" and so on ("unknown status" for other values).
const char* to_string(taws_status status);
// What the host says of a failed call when the plugin wrote no message:
// "<callback> failed (TAWS_STATUS_ERROR, and the plugin gave no message)",
// else "<callback> failed: <message>".
std::string call_failure(const std::string& callback, taws_status status, const std::string& message);

enum class PluginKind { activity, preference, collision };
const char* to_string(PluginKind kind);

// A template found in some library (the library stays loaded while referenced).
struct PluginTemplateRef {
  std::shared_ptr<PluginLibrary> library;
  PluginKind kind = PluginKind::activity;
  const void* table = nullptr;  // taws_activity_template / taws_preference_template / taws_collision_backend
  std::string name() const;
  const taws_option_decl* options() const;
  std::uint32_t option_count() const;
  std::uint32_t flags() const;
  std::string description() const;
};

struct PluginSearchOptions {
  std::vector<std::filesystem::path> paths;  // files or folders, searched first
  bool use_environment = true;               // TAWS_PLUGIN_PATH (':'-separated folders)
  bool use_builtin = true;                   // the folder of the built-in plugins
};

// A template name that more than one library offers for one kind: the
// libraries in search order; the first is the one a lookup by name uses.
struct PluginNameClash {
  PluginKind kind = PluginKind::activity;
  std::string name;
  std::vector<std::filesystem::path> libraries;
};
// The clashes among `libraries` (given in search order).
std::vector<PluginNameClash> name_clashes(const std::vector<std::shared_ptr<PluginLibrary>>& libraries);
// "preference 'quiet_zone' is offered by A (used) and by B"
std::string describe(const PluginNameClash& clash);

class PluginRegistry {
 public:
  explicit PluginRegistry(PluginSearchOptions options = {});

  // The folders and files searched, in order.
  const std::vector<std::filesystem::path>& search_path() const { return search_; }
  // The built-in plugin folder of this installation (next to the program or build tree).
  static std::filesystem::path builtin_folder();

  // Loads (once) and returns a library by file name.
  std::shared_ptr<PluginLibrary> load(const std::filesystem::path& file);
  // The first library on the search path providing a template of that kind and
  // name, opening libraries one at a time in search order and stopping there;
  // throws Error listing what was searched (and what failed to load) when none
  // does, the search path resolved (absolute folders, missing ones marked).
  // When a library further along the path that is already open offers the
  // same name, a warning names both (the later ones are not opened for it).
  // With `library`, only that file is consulted. `where` (e.g.
  // "scenario.yaml: preferences[0]") prefixes every message.
  PluginTemplateRef find(PluginKind kind, const std::string& name, const std::filesystem::path& library = {},
                         const std::string& where = {});
  // Every library on the search path (failures are reported in `errors`).
  std::vector<std::shared_ptr<PluginLibrary>> discover(std::vector<std::string>* errors = nullptr);
  // The libraries opened so far, in the order they were opened.
  const std::vector<std::shared_ptr<PluginLibrary>>& loaded() const { return loaded_; }

 private:
  std::vector<std::filesystem::path> search_;
  std::vector<std::shared_ptr<PluginLibrary>> loaded_;
};

}  // namespace taws
