#include "taws/core/Yaml.h"

namespace taws {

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
