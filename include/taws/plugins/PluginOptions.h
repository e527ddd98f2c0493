#pragma once
// Option values of one plugin instance, given as a value tree (core/Value.h) and
// checked against the plugin's declarations. Implements the opaque
// taws_options handle that the host API's accessors read.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "taws/core/Value.h"
#include "taws/plugin.h"

namespace taws {

using OptionScalar = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

struct OptionRecord {
  std::map<std::string, OptionScalar> fields;
};

struct OptionValue {
  taws_option_type type = TAWS_OPTION_BOOL;
  OptionScalar scalar;                // all types but RECORDS
  std::vector<OptionRecord> records;  // RECORDS
};

class PluginOptions {
 public:
  // `plugin` and `where` (e.g. "scenario.yaml: activities[0]") appear in messages;
  // relative PATH values and record files resolve against `base_dir`.
  // Throws Error naming the plugin and option for unknown options, missing
  // required ones, wrong types, out-of-range numbers, bad choices and
  // unreadable record files.
  static PluginOptions parse(const taws_option_decl* decls, std::uint32_t count, const Value& values,
                             const std::string& plugin, const std::string& where,
                             const std::filesystem::path& base_dir);

  const OptionValue* find(const std::string& name) const;
  const std::map<std::string, OptionValue>& values() const { return values_; }

  // The opaque handle plugins receive; valid while this object lives.
  const taws_options* handle() const { return reinterpret_cast<const taws_options*>(this); }
  static const PluginOptions* from_handle(const taws_options* h) { return reinterpret_cast<const PluginOptions*>(h); }

 private:
  std::map<std::string, OptionValue> values_;
};

// "name (type, default D, range [lo, hi]): help" lines for `taws plugins`.
std::string describe_option(const taws_option_decl& decl);
const char* to_string(taws_option_type type);

}  // namespace taws
