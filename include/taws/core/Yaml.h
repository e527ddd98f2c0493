#pragma once
// yaml-cpp's const operator[] yields an invalid ("zombie") node for a missing
// key, which throws when tested; look keys up without creating one.
#include <yaml-cpp/yaml.h>

#include <string>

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

}  // namespace taws
