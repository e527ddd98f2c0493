#pragma once
// YAML helpers. yaml-cpp's const operator[] yields an invalid ("zombie") node
// for a missing key, which throws when tested; look keys up without creating
// one. Values (core/Value.h) convert to and from YAML nodes.
#include <yaml-cpp/yaml.h>

#include <string>

#include "taws/core/Value.h"

namespace taws {

// The value under `key`, or an undefined node (which tests false) when absent.
inline YAML::Node yaml_child(const YAML::Node& map, const std::string& key) {
  if (map && map.IsMap()) {
    for (const auto& kv : map) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
    }
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

// YAML::Load that also refuses a mapping giving one key twice (yaml-cpp keeps
// the first silently): throws YAML::ParserException "duplicate key 'K'" at the
// repeat's line, so every reader reports it as the invalid YAML it is.
YAML::Node load_yaml_text(const std::string& text);

// A node as a Value: null (undefined, ~, empty) -> null; a quoted scalar ->
// text; a plain scalar -> typed by its text (Value::plain); sequences -> lists;
// mappings -> maps in file order (keys by their text).
Value value_from_yaml(const YAML::Node& node);
// The value as a node (scalars plain unless they are text that would read back as another type).
YAML::Node value_to_yaml(const Value& value);

}  // namespace taws
