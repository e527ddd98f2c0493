/*
 * taws plugin SDK — C++ helpers over plugin.h for plugin authors.
 *
 * Optional and header-only; NOT part of the ABI. It uses nothing but
 * <taws/plugin.h> and the C++ standard library (C++20), compiles entirely
 * into the plugin, and nothing declared here ever crosses the C boundary: the
 * host only sees the C structs, function pointers and statuses of plugin.h.
 * The built-in plugins are written with it.
 *
 * The pieces, in the order a plugin uses them:
 *
 *   negotiate()         the body of taws_plugin_entry: ABI version check and
 *                       the host API entries the plugin needs;
 *   create_instance()   the body of a create() callback: argument checks, a
 *                       C++ factory run under guarded(), *instance set;
 *   OptionReader,       typed reads of option values and record fields whose
 *   Record              messages name the option, the record and the field;
 *   Failure, fail()     a failure with the status to return;
 *   guarded()           runs a callback body so that no exception escapes and
 *                       every failure becomes a status + api->set_error;
 *   check_evaluate(),   checks of the batches and arguments of evaluate and
 *   check_batch()       the collision callbacks;
 *   primitive::*,       host-evaluated score primitives: builders of
 *   ScoreDeclaration,   taws_primitive, an instance's declaration and the
 *   declared_primitives score_primitives entry that hands it to the host;
 *   TAWS_SDK_*          TAWS_HAS_FIELD-based struct-size checks.
 *
 * Messages. The host puts "<kind> plugin '<template>' (instance '<name>',
 * <library path>): " in front of every error message a plugin writes, so a
 * plugin's messages start at the problem, e.g. "option 'instances': record 1
 * (b): field 'std_dev': must be > 0, got 0". Log messages (api->log) get no
 * such prefix; see instance_label().
 *
 * Typical use:
 *
 *   #include <taws/plugin.hpp>
 *   namespace sdk = taws::sdk;
 *
 *   taws_status create(const taws_create_args* args, void** instance) noexcept {
 *     return sdk::create_instance(args, instance, kApiNeeded, [&](const taws_create_args& a) {
 *       const sdk::OptionReader options(a);
 *       auto self = std::make_unique<Mine>();
 *       self->api = a.api;
 *       self->radius = options.real("radius");
 *       if (!(self->radius > 0.0)) options.fail("radius", "must be > 0");
 *       return self;
 *     });
 *   }
 *
 *   taws_status evaluate(const taws_evaluate_args* args) noexcept {
 *     if (!sdk::call_args_ok(args)) return TAWS_STATUS_INVALID_ARGUMENT;
 *     const auto& self = *static_cast<const Mine*>(args->instance);
 *     return sdk::guarded(self.api, args->error, "evaluate", [&] {
 *       if (!sdk::check_evaluate(*args, 1, 2)) return;  // nothing to compute
 *       ...
 *     });
 *   }
 *
 *   extern "C" TAWS_PLUGIN_EXPORT taws_status
 *   taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** library) {
 *     return sdk::negotiate(query, library, kLibrary, kApiNeeded);
 *   }
 */
#ifndef TAWS_PLUGIN_HPP
#define TAWS_PLUGIN_HPP

#include <taws/plugin.h>

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

/* ------------------------------------------------- struct-size checks -- */

/* TAWS_HAS_FIELD with the struct type deduced from the pointer (and no
 * old-style cast): true when the struct `*ptr`, written with ptr->struct_size
 * bytes, contains `field`. */
#define TAWS_SDK_HAS_FIELD(ptr, field) \
  ((ptr)->struct_size >= offsetof(std::remove_cvref_t<decltype(*(ptr))>, field) + sizeof((ptr)->field))

/* Writes `value` to ptr->field only when the caller's struct has that field
 * (an older, shorter struct gets only the fields it has). */
#define TAWS_SDK_SET_FIELD(ptr, field, value)                   \
  do {                                                          \
    if (TAWS_SDK_HAS_FIELD(ptr, field)) (ptr)->field = (value); \
  } while (0)

/* True when the host API table `api` is non-null, covers the entry `entry`
 * (its struct_size) and that entry is set. */
#define TAWS_SDK_API_HAS(api, entry) ((api) != nullptr && TAWS_SDK_HAS_FIELD(api, entry) && (api)->entry != nullptr)

/* The size of a struct `type` up to and including `field`: what struct_size
 * must at least be for the field to be there. For negotiate()'s api_needed,
 * TAWS_SDK_SIZE_THROUGH(taws_host_api, <last entry the plugin calls>). */
#define TAWS_SDK_SIZE_THROUGH(type, field) (offsetof(type, field) + sizeof(type::field))

namespace taws::sdk {

/* A struct of plugin.h zero-initialised with its struct_size set, e.g.
 * `auto info = sized<taws_map_info>();` before calling api->map_info. */
template <class T>
constexpr T sized() noexcept {
  T t{};
  t.struct_size = static_cast<std::uint32_t>(sizeof(T));
  return t;
}

/* The number of entries of a C array, as the uint32_t counts of the tables
 * (option_count, field_count, ..._template_count). */
template <class T, std::size_t N>
constexpr std::uint32_t count_of(const T (&)[N]) noexcept {
  return static_cast<std::uint32_t>(N);
}

/* ----------------------------------------------------------- failures -- */

/* A failure inside the plugin and the status to return for it; its message
 * goes to api->set_error as it is (the host prefixes plugin and instance).
 * Thrown and caught inside the module by guarded(); it never crosses the C
 * boundary. */
class Failure : public std::runtime_error {
 public:
  Failure(taws_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  taws_status status() const noexcept { return status_; }

 private:
  taws_status status_;
};

/* A host call that takes a taws_error (segments_clear, read_grid) failed and
 * has already written its message: guarded() returns `status` and writes
 * nothing. Not a std::exception, so that a catch (std::exception&) in plugin
 * code does not swallow it. Throw it with check_host(). */
class HostFailure {
 public:
  explicit HostFailure(taws_status status) noexcept : status_(status) {}
  taws_status status() const noexcept { return status_; }

 private:
  taws_status status_;
};

/* Throws Failure(INVALID_ARGUMENT, message): a bad option value or call. */
[[noreturn]] inline void fail(const std::string& message) {
  throw Failure(TAWS_STATUS_INVALID_ARGUMENT, message);
}
/* Throws Failure(status, message). */
[[noreturn]] inline void fail(taws_status status, const std::string& message) {
  throw Failure(status, message);
}
/* Passes on the failure of a host call that wrote its own message (see
 * HostFailure); does nothing when `status` is TAWS_STATUS_OK. */
inline void check_host(taws_status status) {
  if (status != TAWS_STATUS_OK) throw HostFailure(status);
}

/* The shortest text that reads back as `v`, for messages ("0.3", "1e-05"). */
inline std::string format_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/* Writes "<where>: <message>" (just the message when `where` is null or
 * empty) to `error` through api->set_error. Does nothing without an error
 * handle or a set_error entry; never throws and never allocates. */
inline void report(const taws_host_api* api, taws_error* error, const char* where, const char* message) noexcept {
  if (!error || !message || !TAWS_SDK_API_HAS(api, set_error)) return;
  if (where && *where) {
    api->set_error(error, "%s: %s", where, message);
  } else {
    api->set_error(error, "%s", message);
  }
}
inline void report(const taws_host_api* api, taws_error* error, const char* message) noexcept {
  report(api, error, nullptr, message);
}

/* Runs `body` so that no exception escapes a C callback, and returns the
 * callback's status. `body` takes no argument and returns void (success is
 * TAWS_STATUS_OK) or a taws_status (returned as it is; a non-OK status
 * returned this way must have been described already, e.g. by the host).
 *   Failure           its status (ERROR if it says OK) and its message;
 *   HostFailure       its status (ERROR if it says OK), no message (the host wrote it);
 *   std::bad_alloc    TAWS_STATUS_OUT_OF_MEMORY, "<where>: out of memory";
 *   std::exception    TAWS_STATUS_ERROR, "<where>: <what()>";
 *   anything else     TAWS_STATUS_ERROR, "<where>: unknown exception".
 * `where` (may be null) names the callback for the unexpected exceptions, e.g.
 * "create" or "check_motions"; Failure messages are written unprefixed. */
template <class Body>
taws_status guarded(const taws_host_api* api, taws_error* error, const char* where, Body&& body) noexcept {
  try {
    if constexpr (std::is_void_v<std::invoke_result_t<Body&>>) {
      body();
      return TAWS_STATUS_OK;
    } else {
      return static_cast<taws_status>(body());
    }
  } catch (const HostFailure& e) {
    return e.status() == TAWS_STATUS_OK ? TAWS_STATUS_ERROR : e.status();
  } catch (const Failure& e) {
    report(api, error, e.what());
    return e.status() == TAWS_STATUS_OK ? TAWS_STATUS_ERROR : e.status();
  } catch (const std::bad_alloc&) {
    report(api, error, where, "out of memory");
    return TAWS_STATUS_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    report(api, error, where, e.what());
    return TAWS_STATUS_ERROR;
  } catch (...) {
    report(api, error, where, "unknown exception");
    return TAWS_STATUS_ERROR;
  }
}

/* ---------------------------------------------------- the host API table -- */

/* True when the host API table covers its first `needed` bytes (struct_size)
 * and every entry within them is set. `needed` is usually
 * TAWS_SDK_SIZE_THROUGH(taws_host_api, <the last entry the plugin calls>). */
inline bool api_provides(const taws_host_api* api, std::size_t needed) noexcept {
  // The list below names every entry; status_name must still be the last one.
  static_assert(TAWS_SDK_SIZE_THROUGH(taws_host_api, status_name) == sizeof(taws_host_api),
                "taws_host_api grew: list its new entries in taws::sdk::api_provides()");
  if (!api || api->struct_size < needed) return false;
#define TAWS_SDK_ENTRY_SET_(entry) (offsetof(taws_host_api, entry) >= needed || api->entry != nullptr)
  return TAWS_SDK_ENTRY_SET_(set_error) && TAWS_SDK_ENTRY_SET_(log) && TAWS_SDK_ENTRY_SET_(option_bool) &&
         TAWS_SDK_ENTRY_SET_(option_int) && TAWS_SDK_ENTRY_SET_(option_real) && TAWS_SDK_ENTRY_SET_(option_string) &&
         TAWS_SDK_ENTRY_SET_(option_real_list) && TAWS_SDK_ENTRY_SET_(record_count) &&
         TAWS_SDK_ENTRY_SET_(record_bool) && TAWS_SDK_ENTRY_SET_(record_int) && TAWS_SDK_ENTRY_SET_(record_real) &&
         TAWS_SDK_ENTRY_SET_(record_string) && TAWS_SDK_ENTRY_SET_(record_real_list) && TAWS_SDK_ENTRY_SET_(map_info) &&
         TAWS_SDK_ENTRY_SET_(segments_clear) && TAWS_SDK_ENTRY_SET_(read_grid) && TAWS_SDK_ENTRY_SET_(option_get) &&
         TAWS_SDK_ENTRY_SET_(status_name);
#undef TAWS_SDK_ENTRY_SET_
}

/* The whole of taws_plugin_entry:
 *   - INVALID_ARGUMENT when `query` is null or truncated, or `library` is null;
 *   - ABI_MISMATCH, with "<library name> was built for taws plugin ABI version
 *     X, the host speaks version Y", when the host's version differs;
 *   - UNSUPPORTED, with a message, when the host API table lacks an entry among
 *     its first `api_needed` bytes (see api_provides());
 *   - otherwise OK with *library = &provided.
 * *library stays null on failure. */
inline taws_status negotiate(const taws_plugin_query* query, const taws_plugin_library** library,
                             const taws_plugin_library& provided, std::size_t api_needed) noexcept {
  if (library) *library = nullptr;
  if (!query || !library || !TAWS_SDK_HAS_FIELD(query, error)) return TAWS_STATUS_INVALID_ARGUMENT;
  const char* name = provided.name ? provided.name : "this plugin library";
  if (query->host_abi_version != TAWS_ABI_VERSION) {
    if (query->error && TAWS_SDK_API_HAS(query->api, set_error)) {
      query->api->set_error(query->error, "%s was built for taws plugin ABI version %u, the host speaks version %u",
                            name, unsigned(TAWS_ABI_VERSION), unsigned(query->host_abi_version));
    }
    return TAWS_STATUS_ABI_MISMATCH;
  }
  if (!api_provides(query->api, api_needed)) {
    report(query->api, query->error, name, "the host API table lacks functions this plugin needs");
    return TAWS_STATUS_UNSUPPORTED;
  }
  *library = &provided;
  return TAWS_STATUS_OK;
}

/* ------------------------------------------------------------ callbacks -- */

/* True when the create() arguments can be used at all: both pointers, a
 * struct that reaches `error`, options, and a host API table that provides its
 * first `api_needed` bytes (see api_provides()). */
inline bool create_args_ok(const taws_create_args* args, void** instance, std::size_t api_needed) noexcept {
  return args && instance && TAWS_SDK_HAS_FIELD(args, error) && args->options && api_provides(args->api, api_needed);
}

/* The body of a create() callback: checks the arguments (create_args_ok;
 * INVALID_ARGUMENT without a message when they are unusable), sets *instance
 * to null, runs `make(args)` under guarded(args->api, args->error, "create")
 * and on success stores the std::unique_ptr<T> it returns in *instance. The
 * template's destroy is then destroy_instance<T>. */
template <class Make>
taws_status create_instance(const taws_create_args* args, void** instance, std::size_t api_needed,
                            Make&& make) noexcept {
  if (!create_args_ok(args, instance, api_needed)) return TAWS_STATUS_INVALID_ARGUMENT;
  *instance = nullptr;
  return guarded(args->api, args->error, "create", [&] {
    auto made = make(*args);
    if (!made) fail(TAWS_STATUS_ERROR, "create made no instance");
    *instance = made.release();
  });
}

/* A destroy callback for instances made by create_instance(). */
template <class T>
void destroy_instance(void* instance) noexcept {
  delete static_cast<T*>(instance);
}

/* True when the arguments of evaluate, check_points or check_motions can be
 * used at all: non-null, reaching `error`, with an instance. */
template <class Args>
bool call_args_ok(const Args* args) noexcept {
  return args && TAWS_SDK_HAS_FIELD(args, error) && args->instance;
}

/* Checks a batch of configurations: present and not truncated, of dimension
 * `dimension` (exact) or at least `dimension` (!exact), with the axes
 * 0 .. dimension - 1 present when it has configurations. Throws Failure
 * (INVALID_ARGUMENT) with "<what>: ..." otherwise, `what` naming the batch,
 * e.g. "check_motions: from". */
inline void check_batch(const taws_batch* b, std::uint32_t dimension, bool exact, const std::string& what) {
  if (!b || !TAWS_SDK_HAS_FIELD(b, axes)) fail(what + ": missing or truncated batch");
  if (exact ? b->dimension != dimension : b->dimension < dimension) {
    fail(what + ": configurations have " + std::to_string(b->dimension) + " coordinates, expected " +
         (exact ? "" : "at least ") + std::to_string(dimension));
  }
  if (b->count == 0) return;
  if (!b->axes) fail(what + ": batch without coordinates");
  for (std::uint32_t d = 0; d < dimension; ++d) {
    if (!b->axes[d]) fail(what + ": batch without coordinate " + std::to_string(d));
  }
}

/* Checks the arguments of an activity or preference evaluate call, for an
 * instance with `function_count` functions that reads the first
 * `min_dimension` coordinates: a batch of dimension >= min_dimension, functions
 * first .. first + count - 1 among them, the axes, the output array and its
 * stride. Throws Failure (INVALID_ARGUMENT) with "evaluate called ..."
 * otherwise. Returns false when there is nothing to compute (no function or no
 * configuration), true otherwise. */
inline bool check_evaluate(const taws_evaluate_args& a, std::uint64_t function_count, std::uint32_t min_dimension) {
  const taws_batch* b = a.batch;
  if (!b || !TAWS_SDK_HAS_FIELD(b, axes)) fail("evaluate called without a batch");
  if (b->dimension < min_dimension) {
    fail("evaluate called with a batch of dimension " + std::to_string(b->dimension) + ", expected at least " +
         std::to_string(min_dimension));
  }
  if (a.first > function_count || a.count > function_count - a.first) {
    fail("evaluate called for functions " + std::to_string(a.first) + " .. " + std::to_string(a.first + a.count) +
         " of " + std::to_string(function_count));
  }
  if (a.count == 0 || b->count == 0) return false;
  if (!b->axes) fail("evaluate called with a batch without axes");
  for (std::uint32_t d = 0; d < min_dimension; ++d) {
    if (!b->axes[d]) fail("evaluate called with a batch missing axis " + std::to_string(d));
  }
  if (!a.out) fail("evaluate called without an output array");
  if (a.count > 1 && a.out_stride < b->count) {
    fail("evaluate called with out_stride " + std::to_string(a.out_stride) + " < batch count " +
         std::to_string(b->count));
  }
  return true;
}

/* The configuration space as the host describes it (api->map_info); throws
 * Failure with the host's status when it cannot. */
inline taws_map_info map_info(const taws_create_args& args) {
  auto info = sized<taws_map_info>();
  if (!TAWS_SDK_API_HAS(args.api, map_info)) {
    fail(TAWS_STATUS_UNSUPPORTED, "the host cannot describe the configuration space");
  }
  const taws_status s = args.api->map_info(args.host, &info);
  if (s != TAWS_STATUS_OK) fail(s, "the host could not describe the configuration space");
  return info;
}
/* The dimension of the configuration space (map_info). */
inline std::uint32_t space_dimension(const taws_create_args& args) {
  return map_info(args).dimension;
}

/* "plugin '<template>' (instance '<name>')", for log messages: api->log does
 * not say which plugin logs, unlike the host's prefix of error messages. */
inline std::string instance_label(const char* template_name, const taws_create_args& args) {
  std::string s = std::string("plugin '") + (template_name ? template_name : "") + "'";
  if (args.instance_name && *args.instance_name) s += std::string(" (instance '") + args.instance_name + "')";
  return s;
}

/* api->log(host, level, message) when the host has a log entry; never throws. */
inline void log(const taws_host_api* api, const taws_host* host, taws_log_level level, const char* message) noexcept {
  if (message && TAWS_SDK_API_HAS(api, log)) api->log(host, level, message);
}

/* --------------------------------------------------------------- options -- */

class OptionReader;

/* One record of a RECORDS option (OptionReader::record()). Reads its fields
 * and builds messages "option '<option>': record <index> (<label>): field
 * '<field>': ...", the label being the record's name once set_label() was
 * called (records are numbered from 0). Valid while its OptionReader is. */
class Record {
 public:
  Record(const taws_host_api* api, const taws_options* options, const char* option, std::uint64_t index)
      : api_(api), options_(options), option_(option ? option : ""), index_(index) {}

  const char* option() const noexcept { return option_; }
  std::uint64_t index() const noexcept { return index_; }
  /* The name shown in parentheses after the index, e.g. the record's `name`. */
  void set_label(std::string label) { label_ = std::move(label); }
  const std::string& label() const noexcept { return label_; }

  /* "option 'O': record I (LABEL)" (without " (LABEL)" while there is none). */
  std::string where() const {
    std::string s = std::string("option '") + option_ + "': record " + std::to_string(index_);
    if (!label_.empty()) s += " (" + label_ + ")";
    return s;
  }
  /* where() + ": field 'F'". */
  std::string where(const std::string& field) const { return where() + ": field '" + field + "'"; }
  /* Throw Failure(INVALID_ARGUMENT) with where() or where(field), ": ", message. */
  [[noreturn]] void fail(const std::string& message) const { sdk::fail(where() + ": " + message); }
  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    sdk::fail(where(field) + ": " + message);
  }

  /* The field's value (validated by the host against its declaration,
   * defaults filled in). A host refusal (an undeclared field or the wrong
   * type: a bug of the plugin) throws Failure(ERROR) naming the field. */
  bool boolean(const char* field) const {
    std::int32_t v = 0;
    check(api_->record_bool(options_, option_, index_, field, &v), field);
    return v != 0;
  }
  std::int64_t integer(const char* field) const {
    std::int64_t v = 0;
    check(api_->record_int(options_, option_, index_, field, &v), field);
    return v;
  }
  double real(const char* field) const {
    double v = 0.0;
    check(api_->record_real(options_, option_, index_, field, &v), field);
    return v;
  }
  std::string string(const char* field) const {
    const char* v = nullptr;
    check(api_->record_string(options_, option_, index_, field, &v), field);
    return v ? std::string(v) : std::string();
  }
  /* The numbers of a REAL_LIST field; they live as long as the options (the
   * plugin instance). */
  std::span<const double> real_list(const char* field) const {
    const double* v = nullptr;
    std::uint64_t n = 0;
    check(api_->record_real_list(options_, option_, index_, field, &v, &n), field);
    if (n && !v) sdk::fail(TAWS_STATUS_ERROR, where(field) + ": the host returned no values");
    return {v, static_cast<std::size_t>(n)};
  }

 private:
  void check(taws_status s, const char* field) const {
    if (s != TAWS_STATUS_OK) {
      sdk::fail(TAWS_STATUS_ERROR, where(field) + ": the host could not read it (status " + std::to_string(s) + ")");
    }
  }

  const taws_host_api* api_;
  const taws_options* options_;
  const char* option_;
  std::uint64_t index_;
  std::string label_;
};

/* Read access to the validated options of one instance (the host has checked
 * types, bounds, choices and required values, and filled in defaults). Every
 * message names the option: "option 'O': ...". A host refusal (an undeclared
 * option or the wrong type: a bug of the plugin) throws Failure(ERROR).
 * Valid during create(); strings are copied, lists live as long as the
 * options handle (the plugin instance). */
class OptionReader {
 public:
  explicit OptionReader(const taws_create_args& args) : api_(args.api), options_(args.options) {}

  /* "option 'O'". */
  static std::string where(const std::string& option) { return "option '" + option + "'"; }
  /* Throw Failure(INVALID_ARGUMENT) with "option 'O': " + message. */
  [[noreturn]] static void fail(const std::string& option, const std::string& message) {
    sdk::fail(where(option) + ": " + message);
  }

  bool boolean(const char* name) const {
    std::int32_t v = 0;
    check(api_->option_bool(options_, name, &v), name);
    return v != 0;
  }
  std::int64_t integer(const char* name) const {
    std::int64_t v = 0;
    check(api_->option_int(options_, name, &v), name);
    return v;
  }
  double real(const char* name) const {
    double v = 0.0;
    check(api_->option_real(options_, name, &v), name);
    return v;
  }
  /* STRING and PATH options (a PATH comes resolved against the scenario). */
  std::string string(const char* name) const {
    const char* v = nullptr;
    check(api_->option_string(options_, name, &v), name);
    return v ? std::string(v) : std::string();
  }
  std::span<const double> real_list(const char* name) const {
    const double* v = nullptr;
    std::uint64_t n = 0;
    check(api_->option_real_list(options_, name, &v, &n), name);
    if (n && !v) sdk::fail(TAWS_STATUS_ERROR, where(name) + ": the host returned no values");
    return {v, static_cast<std::size_t>(n)};
  }
  /* The number of records of a RECORDS option. */
  std::uint64_t record_count(const char* name) const {
    std::uint64_t n = 0;
    check(api_->record_count(options_, name, &n), name);
    return n;
  }
  /* Record `index` of the RECORDS option `name` (0 <= index < record_count). */
  Record record(const char* name, std::uint64_t index) const { return Record(api_, options_, name, index); }

 private:
  static void check(taws_status s, const char* name) {
    if (s != TAWS_STATUS_OK) {
      sdk::fail(TAWS_STATUS_ERROR,
                where(name ? name : "") + ": the host could not read it (status " + std::to_string(s) + ")");
    }
  }

  const taws_host_api* api_;
  const taws_options* options_;
};

/* ------------------------------------------- host-evaluated primitives -- */

/* Builders of taws_primitive (plugin.h, "host-evaluated score primitives"):
 * each sets struct_size, the kind, and the fields that kind reads. */
namespace primitive {

inline taws_primitive of_kind(std::uint32_t kind, std::uint32_t flags = 0) noexcept {
  auto p = sized<taws_primitive>();
  p.kind = kind;
  p.flags = flags;
  return p;
}
/* The disc d <= radius around (x, y); TAWS_PRIMITIVE_OPEN: d < radius. */
inline taws_primitive disc(double x, double y, double radius, std::uint32_t flags = 0) noexcept {
  auto p = of_kind(TAWS_PRIMITIVE_DISC, flags);
  p.x = x;
  p.y = y;
  p.radius = radius;
  return p;
}
/* inner <= d <= outer around (x, y); TAWS_PRIMITIVE_OPEN: inner < d < outer,
 * no inner bound when inner <= 0. */
inline taws_primitive annulus(double x, double y, double inner, double outer, std::uint32_t flags = 0) noexcept {
  auto p = of_kind(TAWS_PRIMITIVE_ANNULUS, flags);
  p.x = x;
  p.y = y;
  p.inner = inner;
  p.outer = outer;
  return p;
}
/* The annulus limited to bearings within angle +- arclen/2 from the centre. */
inline taws_primitive sector(double x, double y, double inner, double outer, double angle, double arclen,
                             std::uint32_t flags = 0) noexcept {
  auto p = annulus(x, y, inner, outer, flags);
  p.kind = TAWS_PRIMITIVE_SECTOR;
  p.angle = angle;
  p.arclen = arclen;
  return p;
}
/* The polygon of the vertices xy = x0, y0, x1, y1, ...; the numbers are not
 * copied and must live as long as the declaration (e.g. a REAL_LIST option). */
inline taws_primitive polygon(std::span<const double> xy) noexcept {
  auto p = of_kind(TAWS_PRIMITIVE_POLYGON);
  p.points = xy.data();
  p.point_count = static_cast<std::uint32_t>(xy.size() / 2);
  return p;
}
/* Where the straight line to (x, y) is blocked, the value becomes `blocked`. */
inline taws_primitive line_of_sight(double x, double y, std::uint32_t flags = TAWS_PRIMITIVE_EXEMPT_TARGET_CELL,
                                    float blocked = 0.0f) noexcept {
  auto p = of_kind(TAWS_PRIMITIVE_LINE_OF_SIGHT, flags);
  p.x = x;
  p.y = y;
  p.outside = blocked;
  return p;
}
/* `inside` in the region, `outside` elsewhere (hard preference: 0, 1). */
inline taws_primitive values(float inside, float outside) noexcept {
  auto p = of_kind(TAWS_PRIMITIVE_VALUES);
  p.inside = inside;
  p.outside = outside;
  return p;
}
/* 1 - epsilon in the region, 1 elsewhere. */
inline taws_primitive epsilon(double epsilon) noexcept {
  auto p = of_kind(TAWS_PRIMITIVE_EPSILON);
  p.epsilon = epsilon;
  return p;
}
/* exp(-(d - mean)^2 / (2 std_dev^2)) in the region, d the distance to (x, y); `outside` elsewhere. */
inline taws_primitive gaussian(double x, double y, double mean, double std_dev, float outside = 0.0f) noexcept {
  auto p = of_kind(TAWS_PRIMITIVE_GAUSSIAN);
  p.x = x;
  p.y = y;
  p.mean = mean;
  p.std_dev = std_dev;
  p.outside = outside;
  return p;
}
/* clamp(1 - N(d; mean, std_dev), 0, 1) in the region; `outside` elsewhere. */
inline taws_primitive normal_dip(double x, double y, double mean, double std_dev, float outside = 1.0f) noexcept {
  auto p = gaussian(x, y, mean, std_dev, outside);
  p.kind = TAWS_PRIMITIVE_NORMAL_DIP;
  return p;
}
/* 1 - epsilon exp(-s^2 / (2 std_dev^2)), s the distance to the one region. */
inline taws_primitive smooth(double epsilon, double std_dev) noexcept {
  auto p = of_kind(TAWS_PRIMITIVE_SMOOTH);
  p.epsilon = epsilon;
  p.std_dev = std_dev;
  return p;
}

}  // namespace primitive

/* The declaration of one instance: its functions' primitives, in order, and
 * the C table over them that score_primitives hands to the host. Fill it in
 * create() with add(), one call per function in the order of the instance's
 * activity_info / preference_info indices, then seal() it; the table stays
 * valid while the object lives and nothing is added. */
class ScoreDeclaration {
 public:
  void add(std::span<const taws_primitive> primitives) {
    ranges_.push_back({primitives_.size(), primitives.size()});
    primitives_.insert(primitives_.end(), primitives.begin(), primitives.end());
  }
  void add(std::initializer_list<taws_primitive> primitives) {
    add(std::span<const taws_primitive>(primitives.begin(), primitives.size()));
  }
  std::size_t size() const noexcept { return ranges_.size(); }

  /* Builds the table (no more add() after this). */
  void seal() {
    functions_.clear();
    for (const auto& [first, count] : ranges_) {
      auto f = sized<taws_score_function>();
      f.primitive_count = static_cast<std::uint32_t>(count);
      f.primitives = count ? primitives_.data() + first : nullptr;
      functions_.push_back(f);
    }
    table_ = sized<taws_score_primitives>();
    table_.version = TAWS_SCORE_PRIMITIVES_VERSION;
    table_.function_count = functions_.size();
    table_.functions = functions_.empty() ? nullptr : functions_.data();
    sealed_ = true;
  }
  /* The table, or null before seal(). */
  const taws_score_primitives* table() const noexcept { return sealed_ ? &table_ : nullptr; }

 private:
  std::vector<taws_primitive> primitives_;
  std::vector<std::pair<std::size_t, std::size_t>> ranges_;  // first, count per function
  std::vector<taws_score_function> functions_;
  taws_score_primitives table_{};
  bool sealed_ = false;
};

/* A score_primitives entry for instances of T (made by create_instance())
 * that keep their declaration in the member `Member`: hands over its table
 * (null, i.e. "nothing declared", while it is not sealed). */
template <class T, ScoreDeclaration T::*Member>
taws_status declared_primitives(void* instance, const taws_score_primitives** out, taws_error* error) noexcept {
  if (!instance || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  *out = (static_cast<const T*>(instance)->*Member).table();
  return TAWS_STATUS_OK;
}

}  // namespace taws::sdk

#endif /* TAWS_PLUGIN_HPP */
