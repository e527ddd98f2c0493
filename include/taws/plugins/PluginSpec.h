#pragma once
// One plugin instance as a run asks for it: the template, the instance's
// name, where to find the library, and its options as a value tree, checked
// against the plugin's own declarations when the instance is created.
#include <filesystem>
#include <string>

#include "taws/core/Value.h"

namespace taws {

struct PluginSpec {
  std::string plugin;             // template name, e.g. "ring"
  std::string name;               // instance name (empty: the template name)
  std::filesystem::path library;  // optional explicit library file (else the search path)
  Value options;                  // validated against the plugin's declarations
  std::string where;              // names the instance in messages ("scenario.yaml: activities[2]")
  std::string pddl_action;        // activity plugins: the PDDL action of their activities (empty: do_<plugin>)

  const std::string& instance_name() const { return name.empty() ? plugin : name; }
  std::string action() const { return pddl_action.empty() ? "do_" + plugin : pddl_action; }
};

}  // namespace taws
