#include "taws/plugins/PluginLoader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <set>

#include "taws/core/Error.h"
#include "taws/core/Log.h"
#include "taws/plugins/PluginHost.h"

namespace taws {

namespace {

std::string str(const char* s) {
  return s ? std::string(s) : std::string();
}

template <class T>
bool covers(const T* p, std::size_t needed) {
  return p && p->struct_size >= needed;
}

// Field offsets every version-1 table must reach.
constexpr std::size_t kLibraryV1 = offsetof(taws_plugin_library, collision_backend_count) + sizeof(std::uint32_t);
constexpr std::size_t kActivityV1 = offsetof(taws_activity_template, evaluate) + sizeof(void*);
constexpr std::size_t kPreferenceV1 = offsetof(taws_preference_template, evaluate) + sizeof(void*);
constexpr std::size_t kCollisionV1 = offsetof(taws_collision_backend, distances) + sizeof(void*);

// The template's evaluate, or, when it has none, its score_primitives entry
// (plugin.h: a template may leave evaluate to the host's evaluation of the
// primitives its instances declare).
template <class Template>
bool evaluates(const Template* t) {
  return t->evaluate || (TAWS_HAS_FIELD(t, Template, score_primitives) && t->score_primitives);
}

}  // namespace

const char* to_string(taws_status status) {
  switch (status) {
    case TAWS_STATUS_OK:
      return "TAWS_STATUS_OK";
    case TAWS_STATUS_ERROR:
      return "TAWS_STATUS_ERROR";
    case TAWS_STATUS_INVALID_ARGUMENT:
      return "TAWS_STATUS_INVALID_ARGUMENT";
    case TAWS_STATUS_UNSUPPORTED:
      return "TAWS_STATUS_UNSUPPORTED";
    case TAWS_STATUS_ABI_MISMATCH:
      return "TAWS_STATUS_ABI_MISMATCH";
    case TAWS_STATUS_OUT_OF_MEMORY:
      return "TAWS_STATUS_OUT_OF_MEMORY";
    case TAWS_STATUS_RANGE_MIN_:
    case TAWS_STATUS_RANGE_MAX_:
      break;
  }
  return "unknown status";
}

std::string call_failure(const std::string& callback, taws_status status, const std::string& message) {
  if (!message.empty()) return callback + " failed: " + message;
  std::string text = callback;
  text.append(" failed (").append(to_string(status));
  if (std::strcmp(to_string(status), "unknown status") == 0) text.append(" ").append(std::to_string(int(status)));
  return text.append(", and the plugin gave no message)");
}

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::activity:
      return "activity";
    case PluginKind::preference:
      return "preference";
    case PluginKind::collision:
      return "collision";
  }
  return "?";
}

std::shared_ptr<PluginLibrary> PluginLibrary::open(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) fail(name, "", "plugin library not found");
  if (std::filesystem::is_directory(file, ec)) fail(name, "", "is a directory, expected a plugin library (.so)");
  // dlopen() of a FIFO would wait for a writer forever; of a device, read it.
  if (!std::filesystem::is_regular_file(file, ec))
    fail(name, "", "is not a regular file, expected a plugin library (.so)");
  // Never rely on the loader's search: a bare name would search LD_LIBRARY_PATH
  // and the current directory.
  const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
  dlerror();
  void* handle = ::dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    fail(name, "", "cannot load plugin library (not a shared object for this system?): " + str(why));
  }
  std::shared_ptr<PluginLibrary> lib(new PluginLibrary);
  lib->path_ = absolute;
  lib->handle_ = handle;
  dlerror();
  void* sym = ::dlsym(handle, TAWS_PLUGIN_ENTRY_SYMBOL);
  if (!sym) fail(name, "", std::string("not a taws plugin: no exported ") + TAWS_PLUGIN_ENTRY_SYMBOL + " entry point");
  auto entry = reinterpret_cast<taws_plugin_entry_fn>(sym);

  PluginError error;
  taws_plugin_query query{};
  query.struct_size = sizeof query;
  query.host_abi_version = TAWS_ABI_VERSION;
  query.api = PluginHost::api();
  query.error = error.handle();
  const taws_plugin_library* table = nullptr;
  taws_status status = TAWS_STATUS_ERROR;
  try {
    status = entry(&query, &table);
  } catch (...) {
    fail(name, "", "plugin entry point threw an exception across the C boundary");
  }
  if (status == TAWS_STATUS_ABI_MISMATCH) {
    fail(name, "",
         "plugin ABI version mismatch: this taws speaks version " + std::to_string(TAWS_ABI_VERSION) +
             (error.message().empty() ? "" : " (" + error.message() + ")"));
  }
  if (status != TAWS_STATUS_OK) {
    fail(name, "", "plugin " + call_failure("initialisation", status, error.message()));
  }
  if (!covers(table, kLibraryV1)) fail(name, "", "plugin returned no library table or a truncated one");
  if (table->abi_version != TAWS_ABI_VERSION) {
    fail(name, "",
         "plugin ABI version mismatch: the library was built for version " + std::to_string(table->abi_version) +
             ", this taws speaks version " + std::to_string(TAWS_ABI_VERSION));
  }
  if (!table->name || !*table->name) fail(name, "", "plugin library table has no name");
  const auto bad = [&](const std::string& what) { fail(name, "", "malformed plugin table: " + what); };
  if (table->activity_template_count && !table->activity_templates) bad("activity template list missing");
  if (table->preference_template_count && !table->preference_templates) bad("preference template list missing");
  if (table->collision_backend_count && !table->collision_backends) bad("collision back end list missing");
  std::set<std::string> names;
  for (std::uint32_t i = 0; i < table->activity_template_count; ++i) {
    const auto* t = table->activity_templates[i];
    if (!covers(t, kActivityV1) || !t->name || !t->create || !t->destroy || !t->activity_count || !t->activity_info ||
        !evaluates(t)) {
      bad("activity template " + std::to_string(i) + " is incomplete");
    }
    if (!names.insert("a:" + str(t->name)).second) bad("two activity templates named '" + str(t->name) + "'");
    if (t->option_count && !t->options) bad("template '" + str(t->name) + "' has no option list");
  }
  for (std::uint32_t i = 0; i < table->preference_template_count; ++i) {
    const auto* t = table->preference_templates[i];
    if (!covers(t, kPreferenceV1) || !t->name || !t->create || !t->destroy || !t->preference_count ||
        !t->preference_info || !evaluates(t)) {
      bad("preference template " + std::to_string(i) + " is incomplete");
    }
    if (!names.insert("p:" + str(t->name)).second) bad("two preference templates named '" + str(t->name) + "'");
    if (t->option_count && !t->options) bad("template '" + str(t->name) + "' has no option list");
  }
  for (std::uint32_t i = 0; i < table->collision_backend_count; ++i) {
    const auto* t = table->collision_backends[i];
    if (!covers(t, kCollisionV1) || !t->name || !t->create || !t->destroy || !t->space_info || !t->check_points ||
        !t->check_motions) {
      bad("collision back end " + std::to_string(i) + " is incomplete");
    }
    if (!names.insert("c:" + str(t->name)).second) bad("two collision back ends named '" + str(t->name) + "'");
    if (t->option_count && !t->options) bad("back end '" + str(t->name) + "' has no option list");
  }
  lib->table_ = table;
  return lib;
}

PluginLibrary::~PluginLibrary() {
  if (handle_) ::dlclose(handle_);
}

std::string PluginLibrary::name() const {
  return str(table_->name);
}
std::string PluginLibrary::version() const {
  return str(table_->version);
}
std::string PluginLibrary::description() const {
  return str(table_->description);
}

const taws_activity_template* PluginLibrary::find_activity_template(const std::string& n) const {
  for (std::uint32_t i = 0; i < table_->activity_template_count; ++i)
    if (n == table_->activity_templates[i]->name) return table_->activity_templates[i];
  return nullptr;
}
const taws_preference_template* PluginLibrary::find_preference_template(const std::string& n) const {
  for (std::uint32_t i = 0; i < table_->preference_template_count; ++i)
    if (n == table_->preference_templates[i]->name) return table_->preference_templates[i];
  return nullptr;
}
const taws_collision_backend* PluginLibrary::find_collision_backend(const std::string& n) const {
  for (std::uint32_t i = 0; i < table_->collision_backend_count; ++i)
    if (n == table_->collision_backends[i]->name) return table_->collision_backends[i];
  return nullptr;
}

std::string PluginTemplateRef::name() const {
  switch (kind) {
    case PluginKind::activity:
      return str(static_cast<const taws_activity_template*>(table)->name);
    case PluginKind::preference:
      return str(static_cast<const taws_preference_template*>(table)->name);
    case PluginKind::collision:
      return str(static_cast<const taws_collision_backend*>(table)->name);
  }
  return {};
}
std::string PluginTemplateRef::description() const {
  switch (kind) {
    case PluginKind::activity:
      return str(static_cast<const taws_activity_template*>(table)->description);
    case PluginKind::preference:
      return str(static_cast<const taws_preference_template*>(table)->description);
    case PluginKind::collision:
      return str(static_cast<const taws_collision_backend*>(table)->description);
  }
  return {};
}
const taws_option_decl* PluginTemplateRef::options() const {
  switch (kind) {
    case PluginKind::activity:
      return static_cast<const taws_activity_template*>(table)->options;
    case PluginKind::preference:
      return static_cast<const taws_preference_template*>(table)->options;
    case PluginKind::collision:
      return static_cast<const taws_collision_backend*>(table)->options;
  }
  return nullptr;
}
std::uint32_t PluginTemplateRef::option_count() const {
  switch (kind) {
    case PluginKind::activity:
      return static_cast<const taws_activity_template*>(table)->option_count;
    case PluginKind::preference:
      return static_cast<const taws_preference_template*>(table)->option_count;
    case PluginKind::collision:
      return static_cast<const taws_collision_backend*>(table)->option_count;
  }
  return 0;
}
std::uint32_t PluginTemplateRef::flags() const {
  switch (kind) {
    case PluginKind::activity:
      return static_cast<const taws_activity_template*>(table)->flags;
    case PluginKind::preference:
      return static_cast<const taws_preference_template*>(table)->flags;
    case PluginKind::collision:
      return static_cast<const taws_collision_backend*>(table)->flags;
  }
  return 0;
}

std::filesystem::path PluginRegistry::builtin_folder() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto dir = exe.parent_path();
    for (const auto& candidate :
         {dir / ".." / "plugins", dir / ".." / "lib" / "taws" / "plugins", dir / ".." / "lib64" / "taws" / "plugins"}) {
      if (std::filesystem::is_directory(candidate, ec)) return std::filesystem::weakly_canonical(candidate, ec);
    }
  }
#ifdef TAWS_INSTALL_PLUGIN_DIR
  if (std::filesystem::is_directory(TAWS_INSTALL_PLUGIN_DIR, ec)) return TAWS_INSTALL_PLUGIN_DIR;
#endif
#ifdef TAWS_BUILD_PLUGIN_DIR
  if (std::filesystem::is_directory(TAWS_BUILD_PLUGIN_DIR, ec)) return TAWS_BUILD_PLUGIN_DIR;
#endif
  return {};
}

PluginRegistry::PluginRegistry(PluginSearchOptions options) {
  for (auto& p : options.paths) search_.push_back(p);
  if (options.use_environment) {
    if (const char* env = std::getenv("TAWS_PLUGIN_PATH")) {
      std::string s = env;
      std::size_t pos = 0;
      while (pos <= s.size()) {
        const std::size_t colon = s.find(':', pos);
        const std::string part = s.substr(pos, colon == std::string::npos ? std::string::npos : colon - pos);
        if (!part.empty()) search_.emplace_back(part);  // empty entries do not mean "."
        if (colon == std::string::npos) break;
        pos = colon + 1;
      }
    }
  }
  if (options.use_builtin) {
    const auto builtin = builtin_folder();
    if (!builtin.empty()) search_.push_back(builtin);
  }
}

std::shared_ptr<PluginLibrary> PluginRegistry::load(const std::filesystem::path& file) {
  std::error_code ec;
  const auto absolute = std::filesystem::absolute(file, ec);
  for (const auto& lib : loaded_) {
    if (lib->path() == absolute) return lib;
  }
  auto lib = PluginLibrary::open(file);
  loaded_.push_back(lib);
  return lib;
}

namespace {
std::vector<std::filesystem::path> libraries_in(const std::filesystem::path& entry) {
  std::error_code ec;
  if (!std::filesystem::is_directory(entry, ec)) return {entry};
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(entry, ec)) {
    if (e.path().extension() == ".so") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

PluginTemplateRef lookup(const std::shared_ptr<PluginLibrary>& lib, PluginKind kind, const std::string& name) {
  const void* t = nullptr;
  switch (kind) {
    case PluginKind::activity:
      t = lib->find_activity_template(name);
      break;
    case PluginKind::preference:
      t = lib->find_preference_template(name);
      break;
    case PluginKind::collision:
      t = lib->find_collision_backend(name);
      break;
  }
  return t ? PluginTemplateRef{lib, kind, t} : PluginTemplateRef{};
}
}  // namespace

std::vector<PluginNameClash> name_clashes(const std::vector<std::shared_ptr<PluginLibrary>>& libraries) {
  std::vector<PluginNameClash> out;
  const auto note = [&](PluginKind kind, const char* name, const std::shared_ptr<PluginLibrary>& lib) {
    for (PluginNameClash& c : out) {
      if (c.kind == kind && c.name == str(name)) {
        c.libraries.push_back(lib->path());
        return;
      }
    }
    out.push_back({kind, str(name), {lib->path()}});
  };
  for (const auto& lib : libraries) {
    const taws_plugin_library& t = lib->table();
    for (std::uint32_t i = 0; i < t.activity_template_count; ++i)
      note(PluginKind::activity, t.activity_templates[i]->name, lib);
    for (std::uint32_t i = 0; i < t.preference_template_count; ++i)
      note(PluginKind::preference, t.preference_templates[i]->name, lib);
    for (std::uint32_t i = 0; i < t.collision_backend_count; ++i)
      note(PluginKind::collision, t.collision_backends[i]->name, lib);
  }
  std::erase_if(out, [](const PluginNameClash& c) { return c.libraries.size() < 2; });
  return out;
}

std::string describe(const PluginNameClash& clash) {
  std::string s = std::string(to_string(clash.kind)) + " '" + clash.name + "' is offered by ";
  for (std::size_t i = 0; i < clash.libraries.size(); ++i) {
    s += (i == 0 ? "" : " and by ") + clash.libraries[i].string() + (i == 0 ? " (used)" : "");
  }
  return s;
}

std::vector<std::shared_ptr<PluginLibrary>> PluginRegistry::discover(std::vector<std::string>* errors) {
  std::vector<std::shared_ptr<PluginLibrary>> out;
  for (const auto& entry : search_) {
    for (const auto& file : libraries_in(entry)) {
      try {
        auto lib = load(file);
        if (std::find(out.begin(), out.end(), lib) == out.end()) out.push_back(lib);
      } catch (const Error& e) {
        if (errors) errors->push_back(e.what());
      }
    }
  }
  return out;
}

PluginTemplateRef PluginRegistry::find(PluginKind kind, const std::string& name, const std::filesystem::path& library,
                                       const std::string& where) {
  const auto prefixed = [&where](const std::string& message) {
    return where.empty() ? message : format_location(where, "", message);
  };
  if (!library.empty()) {
    std::shared_ptr<PluginLibrary> lib;
    try {
      lib = load(library);
    } catch (const Error& e) {
      throw Error(prefixed(e.what()));
    }
    PluginTemplateRef ref = lookup(lib, kind, name);
    if (!ref.table) {
      throw Error(prefixed(format_location(
          library.string(), "", "provides no " + std::string(to_string(kind)) + " plugin named '" + name + "'")));
    }
    return ref;
  }
  // One library at a time, in search order, up to the first that provides
  // the name: the libraries after it are not opened. Those already open that
  // offer the name too are a clash, and said so.
  std::vector<std::string> errors;
  PluginTemplateRef found;
  std::vector<std::filesystem::path> shadowed;
  for (const auto& entry : search_) {
    for (const auto& file : libraries_in(entry)) {
      if (found.table) {
        std::error_code ec;
        const auto absolute = std::filesystem::absolute(file, ec);
        for (const auto& lib : loaded_) {
          if (lib->path() == absolute && lib != found.library && lookup(lib, kind, name).table) {
            shadowed.push_back(lib->path());
          }
        }
        continue;
      }
      std::shared_ptr<PluginLibrary> lib;
      try {
        lib = load(file);
      } catch (const Error& e) {
        errors.push_back(e.what());
        continue;
      }
      found = lookup(lib, kind, name);
    }
  }
  if (found.table) {
    if (!shadowed.empty()) {
      PluginNameClash clash{kind, name, {found.library->path()}};
      clash.libraries.insert(clash.libraries.end(), shadowed.begin(), shadowed.end());
      log_warning(prefixed("plugin name clash: " + describe(clash) + "; give the instance a `library` to choose"));
    }
    return found;
  }
  // The search path as resolved: absolute folders, and which are missing.
  std::string searched;
  for (const auto& s : search_) {
    std::error_code ec;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(s, ec), ec);
    searched += (searched.empty() ? "" : ", ") + (resolved.empty() ? s : resolved).string();
    if (!std::filesystem::exists(resolved, ec)) searched += " (missing)";
  }
  std::string msg = "no " + std::string(to_string(kind)) + " plugin named '" + name + "' in " +
                    (searched.empty() ? std::string("an empty search path") : searched) +
                    " (give its library, or add its folder to TAWS_PLUGIN_PATH)";
  if (!errors.empty())
    msg += "; libraries that failed to load: " + errors.front() +
           (errors.size() > 1 ? " (and " + std::to_string(errors.size() - 1) + " more)" : "");
  throw Error(prefixed(msg));
}

}  // namespace taws
