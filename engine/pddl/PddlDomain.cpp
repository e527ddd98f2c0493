#include "taws/pddl/PddlDomain.h"

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/pddl/PddlProblem.h"

namespace taws {

namespace {

Sexpr empty_and(std::size_t line) {
  Sexpr e;
  e.is_list = true;
  e.line = line;
  Sexpr a;
  a.atom = "and";
  a.line = line;
  e.items.push_back(a);
  return e;
}

std::vector<PddlParameter> parameters_of(const Sexpr& list, std::size_t first, const std::string& name) {
  std::vector<PddlParameter> out;
  for (auto& [n, t] : parse_typed_list(list.items, first, name)) {
    if (n.empty() || n[0] != '?') sexpr_error(name, list, "expected a variable (?name), got '" + n + "'");
    out.push_back({n, t});
  }
  return out;
}

// (name ?a ?b - t) skeletons; functions may be followed by "- number".
std::vector<PddlSignature> signatures_of(const Sexpr& section, const std::string& name, bool functions) {
  std::vector<PddlSignature> out;
  for (std::size_t i = 1; i < section.items.size(); ++i) {
    const Sexpr& s = section.items[i];
    if (!s.is_list) {
      if (functions && s.is_atom("-") && i + 1 < section.items.size()) {
        ++i;  // the function's value type ("number")
        continue;
      }
      sexpr_error(name, s,
                  std::string("expected a ") + (functions ? "function" : "predicate") + " declaration (name ?args)");
    }
    if (s.items.empty()) sexpr_error(name, s, "empty declaration");
    PddlSignature sig;
    sig.name = sexpr_atom(s.items[0], name, "a name");
    sig.parameters = parameters_of(s, 1, name);
    out.push_back(std::move(sig));
  }
  return out;
}

PddlAction action_of(const Sexpr& e, const std::string& name) {
  PddlAction a;
  a.durative = e.head() == ":durative-action";
  a.line = e.line;
  if (e.items.size() < 2) sexpr_error(name, e, "an action without a name");
  a.name = sexpr_atom(e.items[1], name, "an action name");
  a.condition = empty_and(e.line);
  a.effect = empty_and(e.line);
  for (std::size_t i = 2; i < e.items.size(); ++i) {
    const std::string& key = sexpr_atom(e.items[i], name, "an action keyword (:parameters, ...)");
    if (i + 1 >= e.items.size()) sexpr_error(name, e.items[i], "'" + key + "' without a value");
    const Sexpr& value = e.items[++i];
    if (key == ":parameters") {
      if (!value.is_list) sexpr_error(name, value, "expected (:parameters (?x - type ...))");
      a.parameters = parameters_of(value, 0, name);
    } else if (key == ":duration" && a.durative) {
      a.duration = value;
    } else if ((key == ":precondition" && !a.durative) || (key == ":condition" && a.durative)) {
      a.condition = value;
    } else if (key == ":effect") {
      a.effect = value;
    } else {
      sexpr_error(name, e.items[i - 1], "unknown keyword '" + key + "' in action '" + a.name + "'");
    }
  }
  if (a.durative && !a.duration) sexpr_error(name, e, "durative action '" + a.name + "' has no :duration");
  return a;
}

}  // namespace

std::optional<std::size_t> PddlAction::parameter(std::string_view n) const {
  for (std::size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i].name == n) return i;
  return std::nullopt;
}

const PddlAction* PddlDomain::action(std::string_view n) const {
  for (const auto& a : actions)
    if (a.name == n) return &a;
  return nullptr;
}

const PddlSignature* PddlDomain::predicate(std::string_view n) const {
  for (const auto& p : predicates)
    if (p.name == n) return &p;
  return nullptr;
}

const PddlSignature* PddlDomain::function(std::string_view n) const {
  for (const auto& f : functions)
    if (f.name == n) return &f;
  return nullptr;
}

bool PddlDomain::has_requirement(std::string_view r) const {
  for (const auto& x : requirements)
    if (x == r) return true;
  return false;
}

bool PddlDomain::is_subtype(const std::string& type, const std::string& ancestor) const {
  std::string t = type;
  // Bounded walk: a type cycle in a bad file must not hang the reader.
  for (std::size_t step = 0; step <= types.size(); ++step) {
    if (t == ancestor) return true;
    std::string parent;
    for (const auto& [child, p] : types)
      if (child == t) parent = p;
    if (parent.empty() || parent == t) return ancestor == "object";
    t = parent;
  }
  return false;
}

PddlDomain parse_pddl_domain(const std::string& text, const std::string& name) {
  const std::vector<Sexpr> top = parse_sexprs(text, name);
  if (top.size() != 1 || top[0].head() != "define")
    fail(name, "", "not a PDDL domain: expected one (define (domain NAME) ...) expression");
  const Sexpr& def = top[0];
  if (def.items.size() < 2 || def.items[1].head() != "domain")
    fail(name, "", "not a PDDL domain: expected (define (domain NAME) ...)");
  PddlDomain d;
  for (std::size_t i = 1; i < def.items.size(); ++i) {
    const Sexpr& sec = def.items[i];
    if (!sec.is_list || sec.items.empty()) sexpr_error(name, sec, "expected a (:section ...)");
    const std::string& h = sec.head();
    if (h == "domain") {
      if (sec.items.size() != 2) sexpr_error(name, sec, "expected (domain NAME)");
      d.name = sexpr_atom(sec.items[1], name, "a domain name");
    } else if (h == ":requirements") {
      for (std::size_t j = 1; j < sec.items.size(); ++j)
        d.requirements.push_back(sexpr_atom(sec.items[j], name, "a requirement"));
    } else if (h == ":types") {
      d.types = parse_typed_list(sec.items, 1, name);
    } else if (h == ":constants") {
      d.constants = parse_typed_list(sec.items, 1, name);
    } else if (h == ":predicates") {
      d.predicates = signatures_of(sec, name, false);
    } else if (h == ":functions") {
      d.functions = signatures_of(sec, name, true);
    } else if (h == ":action" || h == ":durative-action") {
      d.actions.push_back(action_of(sec, name));
    } else if (h == ":process" || h == ":event" || h == ":derived") {
      sexpr_error(name, sec, "'" + h + "' (PDDL+ / derived predicates) is not supported");
    } else {
      sexpr_error(name, sec, "unknown domain section '" + h + "'");
    }
  }
  if (d.name.empty()) fail(name, "", "PDDL domain has no (domain NAME)");
  return d;
}

PddlDomain load_pddl_domain(const std::string& path) {
  return parse_pddl_domain(read_file(path), path);
}

}  // namespace taws
