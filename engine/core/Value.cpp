#include "taws/core/Value.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "taws/core/Format.h"

namespace taws {

Value::Value(double d) : kind_(Kind::scalar), type_(Type::real), text_(format_double(d)) {}

Value Value::plain(std::string text) {
  Value v(std::move(text));
  const std::string& s = v.text_;
  if (s == "true" || s == "false") {
    v.type_ = Type::boolean;
  } else if (!s.empty()) {
    long long i = 0;
    const char* end = s.data() + s.size();
    const char* begin = s.data() + (s[0] == '+' ? 1 : 0);
    if (auto r = std::from_chars(begin, end, i); r.ec == std::errc() && r.ptr == end) {
      v.type_ = Type::integer;
    } else {
      char* stop = nullptr;
      const double d = std::strtod(s.c_str(), &stop);
      if (stop == s.c_str() + s.size() && std::isfinite(d)) v.type_ = Type::real;
    }
  }
  return v;
}

Value Value::list(std::vector<Value> items) {
  Value v;
  v.kind_ = Kind::list;
  v.items_ = std::move(items);
  return v;
}

Value Value::map(std::vector<std::pair<std::string, Value>> entries) {
  Value v;
  v.kind_ = Kind::map;
  v.entries_ = std::move(entries);
  return v;
}

const Value* Value::find(std::string_view key) const {
  for (const auto& [k, v] : entries_)
    if (k == key) return &v;
  return nullptr;
}

Value& Value::set(std::string key, Value value) {
  if (kind_ == Kind::null) kind_ = Kind::map;
  for (auto& [k, v] : entries_) {
    if (k == key) {
      v = std::move(value);
      return v;
    }
  }
  entries_.emplace_back(std::move(key), std::move(value));
  return entries_.back().second;
}

Value& Value::push_back(Value value) {
  if (kind_ == Kind::null) kind_ = Kind::list;
  items_.push_back(std::move(value));
  return items_.back();
}

bool operator==(const Value& a, const Value& b) {
  return a.kind_ == b.kind_ && a.type_ == b.type_ && a.text_ == b.text_ && a.items_ == b.items_ &&
         a.entries_ == b.entries_;
}

std::string describe(const Value& v) {
  switch (v.kind()) {
    case Value::Kind::null:
      return "nothing";
    case Value::Kind::scalar:
      return "'" + v.text() + "'";
    case Value::Kind::list:
      return "a list";
    case Value::Kind::map:
      return "a mapping";
  }
  return "nothing";
}

}  // namespace taws
