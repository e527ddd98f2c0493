#include "taws/core/Yaml.h"

#include <set>

namespace taws {

namespace {

// Visits at most `budget` nodes (aliases may share subtrees; a bounded walk keeps that linear).
void check_unique_keys(const YAML::Node& n, std::size_t& budget) {
  if (budget == 0) return;
  --budget;
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second) {
        throw YAML::ParserException(kv.first.Mark(), "duplicate key '" + kv.first.Scalar() + "'");
      }
      check_unique_keys(kv.second, budget);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) check_unique_keys(item, budget);
  }
}

}  // namespace

YAML::Node load_yaml_text(const std::string& text) {
  YAML::Node root = YAML::Load(text);
  std::size_t budget = std::size_t(1) << 22;
  check_unique_keys(root, budget);
  return root;
}

Value value_from_yaml(const YAML::Node& n) {
  if (!n || n.IsNull()) return Value();
  if (n.IsScalar()) return n.Tag() == "!" ? Value(n.Scalar()) : Value::plain(n.Scalar());
  if (n.IsSequence()) {
    Value out = Value::list();
    for (const auto& item : n) out.push_back(value_from_yaml(item));
    return out;
  }
  Value out = Value::map();
  // A repeated key keeps its first value, as yaml_child reads it.
  for (const auto& kv : n)
    if (!out.find(kv.first.Scalar())) out.set(kv.first.Scalar(), value_from_yaml(kv.second));
  return out;
}

YAML::Node value_to_yaml(const Value& v) {
  switch (v.kind()) {
    case Value::Kind::null:
      return YAML::Node(YAML::NodeType::Null);
    case Value::Kind::scalar:
      return YAML::Node(v.text());
    case Value::Kind::list: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const Value& item : v.items()) out.push_back(value_to_yaml(item));
      return out;
    }
    case Value::Kind::map: {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& [k, item] : v.entries()) out[k] = value_to_yaml(item);
      return out;
    }
  }
  return YAML::Node();
}

}  // namespace taws
