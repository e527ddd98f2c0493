#pragma once
// A typed value tree: what plugin and planner options are, whether they come
// from a scenario file (YAML), JSON, a Python dict or C++ code. A value is
// null, a scalar, a list or a map with keys in the order given.
//
// Scalars keep their text as written (YAML's plain scalars are untyped, and
// option checks read the text the way the file spelt it) and a type: text,
// boolean, integer or real, inferred from the text of a plain scalar, exact
// for scalars made in code. Numbers made in code are written in the shortest
// form that reads back to the same value.
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace taws {

class Value {
 public:
  enum class Kind { null, scalar, list, map };
  enum class Type { text, boolean, integer, real };

  Value() = default;
  Value(std::nullptr_t) {}
  Value(bool b) : kind_(Kind::scalar), type_(Type::boolean), text_(b ? "true" : "false") {}
  template <class I, std::enable_if_t<std::is_integral_v<I> && !std::is_same_v<I, bool>, int> = 0>
  Value(I i) : kind_(Kind::scalar), type_(Type::integer), text_(std::to_string(i)) {}
  Value(double d);
  Value(const char* s) : kind_(Kind::scalar), type_(Type::text), text_(s ? s : "") {}
  Value(std::string s) : kind_(Kind::scalar), type_(Type::text), text_(std::move(s)) {}
  Value(std::string_view s) : kind_(Kind::scalar), type_(Type::text), text_(s) {}

  // A scalar typed by its text, as a plain YAML scalar is: "12" is an
  // integer, "1.5" and "1e3" reals, "true" and "false" booleans, anything else text.
  static Value plain(std::string text);
  static Value list(std::vector<Value> items = {});
  static Value map(std::vector<std::pair<std::string, Value>> entries = {});

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::null; }
  bool is_scalar() const { return kind_ == Kind::scalar; }
  bool is_list() const { return kind_ == Kind::list; }
  bool is_map() const { return kind_ == Kind::map; }
  // Scalars: the text and its type (empty text and Type::text otherwise).
  const std::string& text() const { return text_; }
  Type type() const { return type_; }

  // Lists: the items; maps: the entries (both empty for other kinds).
  const std::vector<Value>& items() const { return items_; }
  const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }
  std::size_t size() const { return kind_ == Kind::map ? entries_.size() : items_.size(); }
  const Value& operator[](std::size_t i) const { return items_[i]; }
  // Maps: the value under `key`, or nullptr.
  const Value* find(std::string_view key) const;
  // Maps: sets `key` (replacing its value, or appending the entry); a null value becomes a map first.
  Value& set(std::string key, Value value);
  // Lists: appends; a null value becomes a list first.
  Value& push_back(Value value);

  friend bool operator==(const Value& a, const Value& b);

 private:
  Kind kind_ = Kind::null;
  Type type_ = Type::text;
  std::string text_;
  std::vector<Value> items_;
  std::vector<std::pair<std::string, Value>> entries_;
};

// "nothing", "'text'", "a list" or "a mapping": how messages name a value.
std::string describe(const Value& value);

}  // namespace taws
