#include "taws/plugins/PluginOptions.h"

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "taws/core/Error.h"
#include "taws/core/Files.h"
#include "taws/core/Format.h"
#include "taws/core/Yaml.h"

namespace taws {

namespace {

// Caps whatever a plugin declares: a list or records file of millions of
// entries is refused with a message instead of exhausting memory later.
constexpr std::size_t kMaxRecords = std::size_t(1) << 20;
constexpr std::size_t kMaxListValues = std::size_t(1) << 24;
constexpr std::uintmax_t kMaxRecordsFileBytes = std::uintmax_t(256) << 20;

std::string str(const char* s) {
  return s ? std::string(s) : std::string();
}
bool bounded(double lo, double hi) {
  return !(lo == 0.0 && hi == 0.0);
}

// Prefix for messages: "WHERE: plugin 'NAME': option 'OPT'[: record I (ID)][: field 'F']".
struct Context {
  std::string where, plugin, option, record, field;
  [[noreturn]] void fail(const std::string& message) const {
    std::string s = "plugin '" + plugin + "'";
    if (!option.empty()) s += ": option '" + option + "'";
    if (!record.empty()) s += ": " + record;
    if (!field.empty()) s += ": field '" + field + "'";
    throw Error(format_location(where, "", s + ": " + message));
  }
};

std::string describe_node(const Value& n) {
  return describe(n);
}

// A default as the plugin declares it: YAML text ("0.5", "[1, 2]", "name").
Value parse_default(const char* text) {
  return value_from_yaml(load_yaml_text(text));
}

bool parse_bool(const Value& n, const Context& c) {
  if (n.is_scalar()) {
    const std::string s = n.text();
    if (s == "true" || s == "True" || s == "yes" || s == "on" || s == "1") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off" || s == "0") return false;
  }
  c.fail("expected true or false, got " + describe_node(n));
}

double parse_real(const Value& n, const Context& c) {
  if (!n.is_scalar()) c.fail("expected a number, got " + describe_node(n));
  const std::string s = n.text();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) c.fail("expected a number, got '" + s + "'");
  if (!std::isfinite(v)) c.fail("expected a finite number, got '" + s + "'");
  return v;
}

std::int64_t parse_int(const Value& n, const Context& c) {
  if (!n.is_scalar()) c.fail("expected an integer, got " + describe_node(n));
  const std::string s = n.text();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE) c.fail("expected an integer, got '" + s + "'");
  return v;
}

void check_range(double v, double lo, double hi, const Context& c) {
  if (bounded(lo, hi) && (v < lo || v > hi)) {
    c.fail("value " + format_double(v) + " is outside [" + format_double(lo) + ", " + format_double(hi) + "]");
  }
}

// The shape of a nested list: the length at each level ({} for a number).
std::vector<std::size_t> shape_of(const Value& n) {
  if (!n.is_list()) return {};
  std::vector<std::size_t> s{n.size()};
  if (n.size() > 0) {
    const std::vector<std::size_t> inner = shape_of(n[0]);
    s.insert(s.end(), inner.begin(), inner.end());
  }
  return s;
}

std::string shape_text(const std::vector<std::size_t>& shape) {
  if (shape.empty()) return "a number";
  std::string s = "a list of " + std::to_string(shape[0]);
  for (std::size_t k = 1; k < shape.size(); ++k) s += (k == 1 ? " lists of " : " of ") + std::to_string(shape[k]);
  return s;
}

// Row by row; every row of a nested list has the shape of the first (a
// ragged list like [[1, 2], [3]] is refused, not flattened).
void flatten(const Value& n, std::vector<double>& out, const Context& c, const std::string& path = "") {
  if (n.is_list()) {
    const std::vector<std::size_t> first = n.size() ? shape_of(n[0]) : std::vector<std::size_t>{};
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string here = path + "[" + std::to_string(i) + "]";
      if (i > 0 && shape_of(n[i]) != first) {
        c.fail("a ragged nested list: element " + here + " is " + shape_text(shape_of(n[i])) + ", element " + path +
               "[0] is " + shape_text(first) + " (every row must have the same length)");
      }
      flatten(n[i], out, c, here);
    }
  } else {
    out.push_back(parse_real(n, c));
  }
}

OptionScalar parse_scalar(taws_option_type type, const Value& n, double lo, double hi, const char* choices,
                          const std::filesystem::path& base_dir, const Context& c) {
  switch (type) {
    case TAWS_OPTION_BOOL:
      return parse_bool(n, c);
    case TAWS_OPTION_INT: {
      const std::int64_t v = parse_int(n, c);
      check_range(double(v), lo, hi, c);
      return v;
    }
    case TAWS_OPTION_REAL: {
      const double v = parse_real(n, c);
      check_range(v, lo, hi, c);
      return v;
    }
    case TAWS_OPTION_STRING: {
      if (!n.is_scalar()) c.fail("expected text, got " + describe_node(n));
      const std::string s = n.text();
      if (choices) {
        std::string all = choices;
        std::set<std::string> allowed;
        std::stringstream ss(all);
        for (std::string item; std::getline(ss, item, '|');) allowed.insert(item);
        if (!allowed.count(s)) c.fail("expected one of " + all + ", got '" + s + "'");
      }
      return s;
    }
    case TAWS_OPTION_PATH: {
      if (!n.is_scalar() || n.text().empty()) c.fail("expected a file name, got " + describe_node(n));
      std::filesystem::path p = n.text();
      if (p.is_relative()) p = base_dir / p;
      std::error_code ec;
      if (!std::filesystem::exists(p, ec)) c.fail("file not found: " + p.string());
      return p.lexically_normal().string();
    }
    case TAWS_OPTION_REAL_LIST: {
      if (!n.is_list()) c.fail("expected a list of numbers, got " + describe_node(n));
      std::vector<double> v;
      flatten(n, v, c);
      if (v.size() > kMaxListValues) {
        c.fail("expected at most " + std::to_string(kMaxListValues) + " numbers, got " + std::to_string(v.size()));
      }
      if (bounded(lo, hi) && (double(v.size()) < lo || double(v.size()) > hi)) {
        c.fail("expected " + format_double(lo) + " to " + format_double(hi) + " numbers, got " +
               std::to_string(v.size()));
      }
      return v;
    }
    case TAWS_OPTION_RECORDS:
      break;
  }
  c.fail("unsupported option type");
}

std::vector<OptionRecord> parse_records(const taws_option_decl& d, const Value& value,
                                        const std::filesystem::path& base_dir, Context c) {
  Value loaded;  // the records of a file
  const Value* list = &value;
  if (value.is_map()) {
    // {file: PATH, key: KEY}
    const Value* file = value.find("file");
    if (!file || !file->is_scalar()) c.fail("expected a list of records or {file: PATH, key: KEY}");
    for (const auto& [k, v] : value.entries()) {
      if (k != "file" && k != "key") c.fail("unknown key '" + k + "' (expected file and key)");
    }
    std::filesystem::path path = file->text();
    if (path.is_relative()) path = base_dir / path;
    const Value* key_node = value.find("key");
    const std::string key = key_node ? key_node->text() : str(d.default_key);
    if (key.empty()) c.fail("no key given for the records in " + path.string());
    std::error_code size_error;
    if (const auto bytes = std::filesystem::file_size(path, size_error); !size_error && bytes > kMaxRecordsFileBytes) {
      c.fail("records file " + path.string() + " has " + std::to_string(bytes) + " bytes, more than the limit of " +
             std::to_string(kMaxRecordsFileBytes));
    }
    std::string text;
    try {
      text = read_file(path, kMaxRecordsFileBytes);  // a regular file only, read once and bounded
    } catch (const Error& e) {
      c.fail(std::string("records file: ") + e.what());
    }
    YAML::Node doc;
    try {
      doc = load_yaml_text(text);
    } catch (const YAML::Exception& e) {
      c.fail(path.string() + ": invalid YAML: " + e.msg);
    }
    const YAML::Node records = yaml_child(doc, key);
    if (!records) c.fail(path.string() + " has no key '" + key + "'");
    loaded = value_from_yaml(records);
    list = &loaded;
    c.where = path.string();
  }
  if (list->is_null()) return {};
  if (!list->is_list()) c.fail("expected a list of records, got " + describe_node(*list));
  if (list->size() > kMaxRecords) {
    c.fail("expected at most " + std::to_string(kMaxRecords) + " records, got " + std::to_string(list->size()));
  }
  if (bounded(d.min_value, d.max_value) && (double(list->size()) < d.min_value || double(list->size()) > d.max_value)) {
    c.fail("expected " + format_double(d.min_value) + " to " + format_double(d.max_value) + " records, got " +
           std::to_string(list->size()));
  }
  std::vector<OptionRecord> out;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const Value& rec = (*list)[i];
    Context rc = c;
    rc.record = "record " + std::to_string(i);
    if (const Value* n = rec.find("name"); n && n->is_scalar()) rc.record += " (" + n->text() + ")";
    if (!rec.is_map()) rc.fail("expected a mapping of fields, got " + describe_node(rec));
    for (const auto& [k, field_value] : rec.entries()) {
      bool known = false;
      for (std::uint32_t f = 0; f < d.field_count; ++f) known = known || k == str(d.fields[f].name);
      if (!known) {
        std::string names;
        for (std::uint32_t f = 0; f < d.field_count; ++f) names += (f ? ", " : "") + str(d.fields[f].name);
        rc.fail("unknown field '" + k + "' (known: " + names + ")");
      }
    }
    OptionRecord r;
    for (std::uint32_t f = 0; f < d.field_count; ++f) {
      const taws_field_decl& fd = d.fields[f];
      Context fc = rc;
      fc.field = str(fd.name);
      const Value* given = rec.find(fd.name);
      Value v = given ? *given : Value();
      if (v.is_null()) {
        if (!fd.default_value) fc.fail("missing (required)");
        v = parse_default(fd.default_value);
      }
      r.fields[fd.name] = parse_scalar(fd.type, v, fd.min_value, fd.max_value, nullptr, base_dir, fc);
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

const char* to_string(taws_option_type type) {
  switch (type) {
    case TAWS_OPTION_BOOL:
      return "bool";
    case TAWS_OPTION_INT:
      return "int";
    case TAWS_OPTION_REAL:
      return "real";
    case TAWS_OPTION_STRING:
      return "string";
    case TAWS_OPTION_PATH:
      return "path";
    case TAWS_OPTION_REAL_LIST:
      return "real list";
    case TAWS_OPTION_RECORDS:
      return "records";
  }
  return "?";
}

PluginOptions PluginOptions::parse(const taws_option_decl* decls, std::uint32_t count, const Value& values,
                                   const std::string& plugin, const std::string& where,
                                   const std::filesystem::path& base_dir) {
  Context c{where, plugin, "", "", ""};
  if (!values.is_null() && !values.is_map()) c.fail("options must be a mapping of name: value");
  if (values.is_map()) {
    for (const auto& [k, given] : values.entries()) {
      bool known = false;
      for (std::uint32_t i = 0; i < count; ++i) known = known || k == str(decls[i].name);
      if (!known) {
        std::string names;
        for (std::uint32_t i = 0; i < count; ++i) names += (i ? ", " : "") + str(decls[i].name);
        c.fail("unknown option '" + k + "'" + (names.empty() ? " (it takes none)" : " (known: " + names + ")"));
      }
    }
  }
  PluginOptions out;
  for (std::uint32_t i = 0; i < count; ++i) {
    const taws_option_decl& d = decls[i];
    Context oc = c;
    oc.option = str(d.name);
    const Value* given = values.find(d.name);
    Value v = given ? *given : Value();
    if (v.is_null()) {
      if (!d.default_value) oc.fail("missing (required)");
      try {
        v = parse_default(d.default_value);
      } catch (const YAML::Exception&) {
        oc.fail("the plugin declares an invalid default '" + str(d.default_value) + "'");
      }
    }
    OptionValue value;
    value.type = d.type;
    if (d.type == TAWS_OPTION_RECORDS) {
      value.records = parse_records(d, v, base_dir, oc);
    } else {
      value.scalar = parse_scalar(d.type, v, d.min_value, d.max_value, d.choices, base_dir, oc);
    }
    out.values_[d.name] = std::move(value);
  }
  return out;
}

const OptionValue* PluginOptions::find(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

std::string describe_option(const taws_option_decl& d) {
  std::string s = str(d.name) + " (" + to_string(d.type);
  if (d.default_value)
    s += ", default " + str(d.default_value);
  else
    s += ", required";
  if (bounded(d.min_value, d.max_value)) {
    s += std::string(d.type == TAWS_OPTION_REAL_LIST || d.type == TAWS_OPTION_RECORDS ? ", length " : ", range ") +
         "[" + format_double(d.min_value) + ", " + format_double(d.max_value) + "]";
  }
  if (d.choices) s += ", one of " + str(d.choices);
  s += ")";
  if (d.help) s += ": " + str(d.help);
  if (d.type == TAWS_OPTION_RECORDS) {
    s += " — fields:";
    for (std::uint32_t f = 0; f < d.field_count; ++f) {
      const taws_field_decl& fd = d.fields[f];
      s += std::string(f ? ", " : " ") + str(fd.name) + " (" + to_string(fd.type) +
           (fd.default_value ? ", default " + str(fd.default_value) : std::string(", required"));
      if (bounded(fd.min_value, fd.max_value)) {
        s += std::string(fd.type == TAWS_OPTION_REAL_LIST ? ", length " : ", range ") + "[" +
             format_double(fd.min_value) + ", " + format_double(fd.max_value) + "]";
      }
      s += ")";
    }
    if (d.default_key) s += "; from a file: {file: PATH, key: " + str(d.default_key) + "}";
  }
  return s;
}

}  // namespace taws
