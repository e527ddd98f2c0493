#pragma once
// A PDDL problem as written by ROSPlan-style generators: typed objects, an
// initial state of facts and numeric fluents, a goal formula, an optional metric.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "taws/pddl/Sexpr.h"

namespace taws {

struct PddlAtom {
  std::string predicate;
  std::vector<std::string> args;
  bool operator==(const PddlAtom&) const = default;
};

struct PddlFluent {
  std::string function;
  std::vector<std::string> args;
  double value = 0.0;
};

struct PddlProblem {
  std::string name;
  std::string domain;
  std::vector<std::pair<std::string, std::string>> objects;  // (name, type)
  std::vector<PddlAtom> facts;                               // positive initial facts
  std::vector<PddlFluent> fluents;                           // (= (f args) value) initial values
  Sexpr goal;                                                // the :goal formula as written
  std::optional<Sexpr> metric;

  std::vector<std::string> objects_of_type(const std::string& type) const;
  std::vector<PddlAtom> facts_of(const std::string& predicate) const;
};

// Throws Error("NAME: line L: ...") on anything that is not a PDDL problem.
PddlProblem parse_pddl_problem(const std::string& text, const std::string& name);
PddlProblem load_pddl_problem(const std::string& path);

// Typed lists "a b - t c - u d" (untyped names get type "object").
std::vector<std::pair<std::string, std::string>> parse_typed_list(const std::vector<Sexpr>& items, std::size_t first,
                                                                  const std::string& name);

}  // namespace taws
