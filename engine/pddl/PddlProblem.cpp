#include "taws/pddl/PddlProblem.h"

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Parse.h"

namespace taws {

namespace {

double number_of(const Sexpr& e, const std::string& name) {
  const std::string& s = sexpr_atom(e, name, "a number");
  const std::optional<double> v = parse_finite(s);
  if (!v) sexpr_error(name, e, "expected a number, got '" + s + "'");
  return *v;
}

PddlAtom atom_fact(const Sexpr& e, const std::string& name) {
  if (!e.is_list || e.items.empty()) sexpr_error(name, e, "expected a fact (predicate args...)");
  PddlAtom a;
  a.predicate = sexpr_atom(e.items[0], name, "a predicate name");
  for (std::size_t i = 1; i < e.items.size(); ++i) a.args.push_back(sexpr_atom(e.items[i], name, "an object name"));
  return a;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> parse_typed_list(const std::vector<Sexpr>& items, std::size_t first,
                                                                  const std::string& name) {
  std::vector<std::pair<std::string, std::string>> out;
  std::vector<std::string> pending;
  for (std::size_t i = first; i < items.size(); ++i) {
    const std::string& s = sexpr_atom(items[i], name, "a name");
    if (s == "-") {
      if (i + 1 >= items.size()) sexpr_error(name, items[i], "'-' without a type");
      const std::string& type = sexpr_atom(items[i + 1], name, "a type name");
      if (pending.empty()) sexpr_error(name, items[i], "a type with no names before it");
      for (auto& p : pending) out.emplace_back(std::move(p), type);
      pending.clear();
      ++i;
    } else {
      pending.push_back(s);
    }
  }
  for (auto& p : pending) out.emplace_back(std::move(p), "object");
  return out;
}

std::vector<std::string> PddlProblem::objects_of_type(const std::string& type) const {
  std::vector<std::string> out;
  for (const auto& [n, t] : objects)
    if (t == type) out.push_back(n);
  return out;
}

std::vector<PddlAtom> PddlProblem::facts_of(const std::string& predicate) const {
  std::vector<PddlAtom> out;
  for (const auto& f : facts)
    if (f.predicate == predicate) out.push_back(f);
  return out;
}

PddlProblem parse_pddl_problem(const std::string& text, const std::string& name) {
  const std::vector<Sexpr> top = parse_sexprs(text, name);
  if (top.size() != 1 || top[0].head() != "define") {
    fail(name, "", "not a PDDL problem: expected one (define (problem NAME) ...) expression");
  }
  const Sexpr& def = top[0];
  if (def.items.size() < 2 || def.items[1].head() != "problem") {
    fail(name, "", "not a PDDL problem: expected (define (problem NAME) ...)");
  }
  PddlProblem p;
  bool have_goal = false;
  for (std::size_t i = 1; i < def.items.size(); ++i) {
    const Sexpr& sec = def.items[i];
    if (!sec.is_list || sec.items.empty()) sexpr_error(name, sec, "expected a (:section ...)");
    const std::string& h = sec.head();
    if (h == "problem") {
      if (sec.items.size() != 2) sexpr_error(name, sec, "expected (problem NAME)");
      p.name = sexpr_atom(sec.items[1], name, "a problem name");
    } else if (h == ":domain") {
      if (sec.items.size() != 2) sexpr_error(name, sec, "expected (:domain NAME)");
      p.domain = sexpr_atom(sec.items[1], name, "a domain name");
    } else if (h == ":objects") {
      auto objs = parse_typed_list(sec.items, 1, name);
      p.objects.insert(p.objects.end(), objs.begin(), objs.end());
    } else if (h == ":init") {
      for (std::size_t j = 1; j < sec.items.size(); ++j) {
        const Sexpr& f = sec.items[j];
        if (f.head() == "=") {
          if (f.items.size() != 3 || !f.items[1].is_list || f.items[1].items.empty()) {
            sexpr_error(name, f, "expected (= (function args) value)");
          }
          PddlFluent fl;
          const PddlAtom head = atom_fact(f.items[1], name);
          fl.function = head.predicate;
          fl.args = head.args;
          fl.value = number_of(f.items[2], name);
          p.fluents.push_back(std::move(fl));
        } else if (f.head() == "not") {
          // Negative initial facts are the default under the closed-world assumption.
        } else if (f.head() == "at" && f.items.size() == 3 && !f.items[1].is_list) {
          sexpr_error(name, f, "timed initial literals are not supported");
        } else {
          p.facts.push_back(atom_fact(f, name));
        }
      }
    } else if (h == ":goal") {
      if (sec.items.size() != 2) sexpr_error(name, sec, "expected (:goal FORMULA)");
      p.goal = sec.items[1];
      have_goal = true;
    } else if (h == ":metric") {
      p.metric = sec;
    } else if (h == ":requirements" || h == ":constraints") {
      // Accepted and ignored: the engine's task model decides what it supports.
    } else {
      sexpr_error(name, sec, "unknown problem section '" + h + "'");
    }
  }
  if (p.name.empty()) fail(name, "", "PDDL problem has no (problem NAME)");
  if (p.domain.empty()) fail(name, "", "PDDL problem has no (:domain NAME)");
  if (!have_goal) fail(name, "", "PDDL problem has no (:goal ...)");
  return p;
}

PddlProblem load_pddl_problem(const std::string& path) {
  return parse_pddl_problem(read_file(path), path);
}

}  // namespace taws
