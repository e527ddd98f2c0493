#pragma once
// A PDDL domain as far as the engine needs one: requirements, types,
// constants, predicate and function declarations, and (durative) actions with
// their parameters, duration, condition and effect kept as S-expressions.
// Good enough to read the reference domain_turtlebot_demo.pddl, its classical
// form and what PddlWriter writes; PDDL+ processes, events and derived
// predicates are refused with a message.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "taws/pddl/Sexpr.h"

namespace taws {

struct PddlParameter {
  std::string name;  // with its '?'
  std::string type;  // "object" when untyped
};

struct PddlSignature {
  std::string name;
  std::vector<PddlParameter> parameters;
};

struct PddlAction {
  std::string name;
  bool durative = false;
  std::vector<PddlParameter> parameters;
  std::optional<Sexpr> duration;  // durative: the (= ?duration ...) constraint
  Sexpr condition;                // :precondition or :condition ("(and)" when absent)
  Sexpr effect;                   // "(and)" when absent
  std::size_t line = 0;

  // The index of the parameter named `name` ("?from"), if any.
  std::optional<std::size_t> parameter(std::string_view name) const;
};

struct PddlDomain {
  std::string name;
  std::vector<std::string> requirements;                   // ":strips", ...
  std::vector<std::pair<std::string, std::string>> types;  // (type, parent type)
  std::vector<std::pair<std::string, std::string>> constants;
  std::vector<PddlSignature> predicates;
  std::vector<PddlSignature> functions;
  std::vector<PddlAction> actions;

  const PddlAction* action(std::string_view name) const;
  const PddlSignature* predicate(std::string_view name) const;
  const PddlSignature* function(std::string_view name) const;
  bool has_requirement(std::string_view requirement) const;
  // True when `type` is `ancestor` or derives from it.
  bool is_subtype(const std::string& type, const std::string& ancestor) const;
};

// Throws Error("NAME: line L: ...") on anything that is not a PDDL domain this reader handles.
PddlDomain parse_pddl_domain(const std::string& text, const std::string& name);
PddlDomain load_pddl_domain(const std::string& path);

}  // namespace taws
