#include "taws/pddl/PddlModel.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <unordered_set>

#include "taws/core/Error.h"

namespace taws {

namespace {

constexpr const char* kGoto = "goto_waypoint";

struct Literal {
  const Sexpr* atom = nullptr;  // (predicate args...)
  bool positive = true;
};

// Conjunctive parts of a condition or effect: through and / at start / at end /
// over all / not; quantified parts and numeric effects are left out.
void literals(const Sexpr& e, bool positive, std::vector<Literal>& out) {
  if (!e.is_list || e.items.empty()) return;
  const std::string& h = e.head();
  if (h == "and") {
    for (std::size_t i = 1; i < e.items.size(); ++i) literals(e.items[i], positive, out);
  } else if ((h == "at" || h == "over") && e.items.size() == 3 && !e.items[1].is_list) {
    literals(e.items[2], positive, out);
  } else if (h == "not" && e.items.size() == 2) {
    literals(e.items[1], !positive, out);
  } else if (h == "forall" || h == "exists" || h == "imply" || h == "or" || h == "when" ||
             h == "increase" || h == "decrease" || h == "assign" || h == "=" || h == ">=" ||
             h == "<=" || h == ">" || h == "<") {
    // Not a plain fact.
  } else if (!h.empty()) {
    out.push_back({&e, positive});
  }
}

// The (increase (FUNCTION args) VALUE) parts of an effect.
void increases(const Sexpr& e, std::vector<const Sexpr*>& out) {
  if (!e.is_list || e.items.empty()) return;
  const std::string& h = e.head();
  if (h == "and") {
    for (std::size_t i = 1; i < e.items.size(); ++i) increases(e.items[i], out);
  } else if (h == "at" && e.items.size() == 3) {
    increases(e.items[2], out);
  } else if (h == "increase" && e.items.size() == 3 && e.items[1].is_list) {
    out.push_back(&e);
  }
}

bool args_are(const Sexpr& atom, std::initializer_list<const std::string*> params) {
  if (atom.items.size() != params.size() + 1) return false;
  std::size_t i = 1;
  for (const std::string* p : params) {
    if (atom.items[i].is_list || atom.items[i].atom != *p) return false;
    ++i;
  }
  return true;
}

struct Template {
  const PddlAction* action = nullptr;
  std::size_t wp = 0, obj = 0;
  std::optional<std::size_t> group;
  std::string available, pending, done, group_predicate;
  // Duration: a constant, or a function of the object.
  std::optional<double> constant;
  std::string function;
};

double number_atom(const Sexpr& e, const std::string& where, const std::string& what) {
  if (e.is_list) fail(where, what, "expected a number, got " + to_string(e));
  char* end = nullptr;
  const double v = std::strtod(e.atom.c_str(), &end);
  if (e.atom.empty() || end != e.atom.c_str() + e.atom.size() || !std::isfinite(v))
    fail(where, what, "expected a number, got '" + e.atom + "'");
  return v;
}

}  // namespace

PddlTask model_from_pddl(const PddlDomain& domain, const PddlProblem& problem,
                         const std::string& where, double cost_scale) {
  PddlTask out;
  TaskModel& m = out.model;
  PddlNames& names = out.names;
  names.domain_name = domain.name;
  names.problem_name = problem.name;

  const PddlAction* go = domain.action(kGoto);
  if (!go)
    fail(where, "domain", std::string("expected a ") + kGoto + " action (ROSPlan conventions)");
  // Seconds in temporal and numeric domains; integer cost units in classical ones (no fluents).
  const bool seconds = go->durative || domain.has_requirement(":fluents") ||
                       domain.has_requirement(":numeric-fluents");
  const double scale = seconds ? 1.0 : cost_scale;

  // Objects by type (subtypes included), in declaration order.
  const auto objects_of = [&](const std::string& type) {
    std::vector<std::string> list;
    for (const auto& [n, t] : problem.objects)
      if (domain.is_subtype(t, type)) list.push_back(n);
    return list;
  };
  // Facts as "predicate arg arg" keys: problems with every waypoint pair listed are large.
  std::unordered_set<std::string> fact_keys;
  const auto key = [](const std::string& predicate, const std::vector<std::string>& args) {
    std::string k = predicate;
    for (const auto& x : args) k.append(" ").append(x);
    return k;
  };
  for (const auto& f : problem.facts) fact_keys.insert(key(f.predicate, f.args));
  const auto has_fact = [&](const std::string& predicate, const std::vector<std::string>& args) {
    return fact_keys.count(key(predicate, args)) > 0;
  };

  // The robot and its start.
  const auto at = problem.facts_of("robot_at");
  if (at.size() != 1 || at[0].args.size() != 2)
    fail(where, "init",
         "expected exactly one (robot_at ROBOT WAYPOINT) fact, got " + std::to_string(at.size()));
  names.robot = at[0].args[0];
  std::vector<std::string> wps = objects_of("waypoint");
  const auto start = std::find(wps.begin(), wps.end(), at[0].args[1]);
  if (start == wps.end())
    fail(where, "init", "robot_at: '" + at[0].args[1] + "' is not a waypoint object");
  std::rotate(wps.begin(), start,
              start + 1);  // the start becomes waypoint 0, the others keep their order
  names.waypoints = wps;
  const std::size_t k = wps.size();
  std::map<std::string, WaypointId> wp_index;
  for (std::size_t i = 0; i < k; ++i) wp_index[wps[i]] = WaypointId(i);

  // Travel times; with a reachable predicate on goto, only the pairs it lists.
  std::vector<Literal> go_condition;
  literals(go->condition, true, go_condition);
  bool need_reachable = false;
  for (const Literal& l : go_condition)
    need_reachable = need_reachable || l.atom->head() == "reachable";
  m.travel.assign(k * k, std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < k; ++i) m.travel[i * k + i] = 0.0f;
  for (const PddlFluent& f : problem.fluents) {
    if (f.function != "distance" || f.args.size() != 2) continue;
    const auto a = wp_index.find(f.args[0]), b = wp_index.find(f.args[1]);
    if (a == wp_index.end() || b == wp_index.end())
      fail(where, "init",
           "(distance " + f.args[0] + " " + f.args[1] + "): not two waypoint objects");
    if (f.value < 0)
      fail(where, "init", "(distance " + f.args[0] + " " + f.args[1] + ") is negative");
    if (a->second == b->second) continue;
    if (need_reachable && !has_fact("reachable", {f.args[0], f.args[1]})) continue;
    m.travel[std::size_t(a->second) * k + b->second] = static_cast<float>(f.value / scale);
  }

  // Activity templates: every other action acting on (robot, waypoint, object[, order]).
  std::vector<Template> templates;
  for (const PddlAction& a : domain.actions) {
    if (a.name == kGoto) continue;
    Template t;
    t.action = &a;
    std::optional<std::size_t> wp, obj;
    for (std::size_t i = 0; i < a.parameters.size(); ++i) {
      const std::string& type = a.parameters[i].type;
      if (domain.is_subtype(type, "robot") || domain.is_subtype(type, "count")) continue;
      if (domain.is_subtype(type, "waypoint")) {
        if (!wp) wp = i;
      } else if (domain.is_subtype(type, "order")) {
        if (!t.group) t.group = i;
      } else if (!obj) {
        obj = i;
      }
    }
    if (!wp || !obj)
      fail(where, "domain",
           "action '" + a.name +
               "': expected parameters (robot, waypoint, object[, order]) as in inspect_doughnut");
    t.wp = *wp;
    t.obj = *obj;
    const std::string& pw = a.parameters[t.wp].name;
    const std::string& po = a.parameters[t.obj].name;
    std::vector<Literal> cond, eff;
    literals(a.condition, true, cond);
    literals(a.effect, true, eff);
    for (const Literal& l : cond) {
      if (!l.positive) continue;
      if (t.available.empty() && args_are(*l.atom, {&pw, &po})) t.available = l.atom->head();
      if (t.group && t.group_predicate.empty() &&
          args_are(*l.atom, {&po, &a.parameters[*t.group].name}))
        t.group_predicate = l.atom->head();
      if (args_are(*l.atom, {&po})) {
        for (const Literal& e : eff)
          if (!e.positive && e.atom->head() == l.atom->head() && args_are(*e.atom, {&po}))
            t.pending = l.atom->head();
      }
    }
    for (const Literal& e : eff)
      if (e.positive && t.done.empty() && args_are(*e.atom, {&po})) t.done = e.atom->head();
    if (t.available.empty())
      fail(where, "domain",
           "action '" + a.name + "': no condition (P " + pw + " " + po +
               ") saying where it can be done");
    // Duration: durative (= ?duration X); classical (increase (total-cost) X).
    const Sexpr* value = nullptr;
    if (a.durative) {
      const Sexpr& d = *a.duration;
      if (d.head() != "=" || d.items.size() != 3)
        fail(where, "domain", "action '" + a.name + "': expected (= ?duration X)");
      value = &d.items[2];
    } else {
      std::vector<const Sexpr*> inc;
      increases(a.effect, inc);
      for (const Sexpr* e : inc)
        if (e->items[1].head() == "total-cost") value = &e->items[2];
    }
    if (!value) {
      t.constant = 0.0;
    } else if (!value->is_list) {
      t.constant = number_atom(*value, where, "action '" + a.name + "' duration") / scale;
    } else if (value->items.size() == 2 && args_are(*value, {&po})) {
      t.function = value->head();
    } else {
      fail(where, "domain",
           "action '" + a.name + "': expected a number or (FUNCTION " + po +
               ") as its duration, got " + to_string(*value));
    }
    templates.push_back(std::move(t));
  }

  // Activities: (template, object) pairs the template can take.
  struct ActivityRef {
    std::size_t tmpl;
    std::string object;
  };
  std::vector<ActivityRef> acts;
  for (std::size_t ti = 0; ti < templates.size(); ++ti) {
    const Template& t = templates[ti];
    for (const std::string& o : objects_of(t.action->parameters[t.obj].type)) {
      if (!t.pending.empty() && !has_fact(t.pending, {o})) continue;
      if (!t.group_predicate.empty()) {
        bool grouped = false;
        for (const auto& f : problem.facts)
          grouped =
              grouped || (f.predicate == t.group_predicate && f.args.size() == 2 && f.args[0] == o);
        if (!grouped) continue;
      }
      acts.push_back({ti, o});
    }
  }
  // Model order = the objects' declaration order (what the writer keeps).
  std::map<std::string, std::size_t> declared;
  for (std::size_t i = 0; i < problem.objects.size(); ++i)
    declared.emplace(problem.objects[i].first, i);
  std::stable_sort(acts.begin(), acts.end(), [&](const ActivityRef& a, const ActivityRef& b) {
    return declared[a.object] < declared[b.object];
  });
  const std::size_t n = acts.size();

  std::map<std::size_t, std::size_t> action_index;  // template -> names.actions index
  for (std::size_t a = 0; a < n; ++a) {
    const Template& t = templates[acts[a].tmpl];
    double duration = t.constant.value_or(0.0);
    if (!t.constant) {
      bool found = false;
      for (const PddlFluent& f : problem.fluents) {
        if (f.function == t.function && f.args.size() == 1 && f.args[0] == acts[a].object) {
          duration = f.value / scale;
          found = true;
        }
      }
      if (!found)
        fail(where, "init",
             "no (= (" + t.function + " " + acts[a].object + ") VALUE) for its duration");
    }
    m.activities.push_back({acts[a].object, t.action->name + " " + acts[a].object, duration});
    names.objects.push_back(acts[a].object);
    auto [it, fresh] = action_index.emplace(acts[a].tmpl, names.actions.size());
    if (fresh) {
      PddlActionNames an;
      an.action = t.action->name;
      an.type = t.action->parameters[t.obj].type;
      an.available = t.available;
      an.constant_duration = t.constant.has_value();
      an.duration = duration;
      an.duration_function = t.function;
      names.actions.push_back(std::move(an));
    }
    names.actions[it->second].activities.push_back(ActivityId(a));
    names.action_of.push_back(it->second);
  }
  if (!templates.empty()) {
    names.pending = templates[0].pending;
    names.done = templates[0].done;
    names.activity_type = templates[0].action->parameters[templates[0].obj].type;
  }
  const auto activity_of = [&](const std::string& object) -> std::optional<ActivityId> {
    for (std::size_t a = 0; a < n; ++a)
      if (names.objects[a] == object) return ActivityId(a);
    return std::nullopt;
  };

  // Where each activity can be done: one pass over the facts.
  std::map<std::pair<std::string, std::string>, std::vector<ActivityId>>
      by_availability;  // (predicate, object)
  for (std::size_t a = 0; a < n; ++a)
    by_availability[{templates[acts[a].tmpl].available, acts[a].object}].push_back(ActivityId(a));
  m.enabled.assign(k, {});
  for (const auto& f : problem.facts) {
    if (f.args.size() != 2) continue;
    const auto it = by_availability.find({f.predicate, f.args[1]});
    if (it == by_availability.end()) continue;
    const auto w = wp_index.find(f.args[0]);
    if (w == wp_index.end())
      fail(where, "init", "(" + f.predicate + " " + f.args[0] + " ...): not a waypoint object");
    m.enabled[w->second].insert(m.enabled[w->second].end(), it->second.begin(), it->second.end());
  }
  for (auto& list : m.enabled) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  m.may_dwell.assign(k, 1);
  m.penalty_rate.assign(k, 0.0);

  // Order membership.
  std::map<std::string, std::vector<ActivityId>> members;
  for (std::size_t a = 0; a < n; ++a) {
    const Template& t = templates[acts[a].tmpl];
    if (t.group_predicate.empty()) continue;
    for (const auto& f : problem.facts)
      if (f.predicate == t.group_predicate && f.args.size() == 2 && f.args[0] == acts[a].object)
        members[f.args[1]].push_back(ActivityId(a));
  }
  std::map<std::string, std::size_t> group_index;
  const auto group = [&](const std::string& name) -> RequirementGroup& {
    auto [it, fresh] = group_index.emplace(name, m.goal.size());
    if (fresh) {
      m.goal.push_back({name, {}, 0});
      names.groups.push_back(name);
    }
    return m.goal[it->second];
  };
  // The goal.
  std::vector<const Sexpr*> parts;
  if (problem.goal.head() == "and") {
    for (std::size_t i = 1; i < problem.goal.items.size(); ++i)
      parts.push_back(&problem.goal.items[i]);
  } else if (problem.goal.is_list && !problem.goal.items.empty()) {
    parts.push_back(&problem.goal);
  }
  std::set<std::string> done_predicates;
  for (const Template& t : templates)
    if (!t.done.empty()) done_predicates.insert(t.done);
  for (const Sexpr* g : parts) {
    const std::string& h = g->head();
    if (h == ">=" && g->items.size() == 3 && g->items[1].is_list && g->items[1].items.size() == 2 &&
        !g->items[1].items[1].is_list) {
      const std::string& order = g->items[1].items[1].atom;
      RequirementGroup& rg = group(order);
      rg.activities = members[order];
      const double kneed = number_atom(g->items[2], where, "goal");
      if (kneed < 0 || kneed != std::floor(kneed))
        fail(where, "goal", "expected a whole count in " + to_string(*g));
      rg.at_least = static_cast<std::uint32_t>(kneed);
    } else if (done_predicates.count(h) && g->items.size() == 2 && !g->items[1].is_list) {
      const auto a = activity_of(g->items[1].atom);
      if (!a)
        fail(where, "goal",
             to_string(*g) + ": '" + g->items[1].atom + "' is not an activity any action can do");
      std::string order = "goal";
      for (const auto& [o, list] : members)
        if (std::find(list.begin(), list.end(), *a) != list.end()) order = o;
      RequirementGroup& rg = group(order);
      rg.activities.push_back(*a);
      ++rg.at_least;
    } else if (h == "order_count" && g->items.size() == 3) {
      // Counter objects: count the count_step links from the initial count to the goal's.
      const std::string& order = g->items[1].atom;
      std::string c;
      for (const auto& f : problem.facts_of("order_count"))
        if (f.args.size() == 2 && f.args[0] == order) c = f.args[1];
      std::uint32_t steps = 0;
      while (c != g->items[2].atom && steps <= problem.facts.size()) {
        std::string next;
        for (const auto& f : problem.facts_of("count_step"))
          if (f.args.size() == 3 && f.args[0] == order && f.args[1] == c && f.args[2] != c)
            next = f.args[2];
        if (next.empty()) fail(where, "goal", to_string(*g) + ": no count_step chain leads there");
        c = next;
        ++steps;
      }
      RequirementGroup& rg = group(order);
      rg.activities = members[order];
      rg.at_least = steps;
    } else {
      fail(where, "goal",
           "expected (>= (order_complete ORDER) K), (DONE OBJECT) or (order_count ORDER N) parts, "
           "got " +
               to_string(*g));
    }
  }
  names.group_of.assign(n, -1);
  for (std::size_t g = 0; g < m.goal.size(); ++g)
    for (ActivityId a : m.goal[g].activities) names.group_of[a] = int(g);
  for (std::size_t a = 0; a < n; ++a) {
    if (names.group_of[a] >= 0) continue;
    for (const auto& [o, list] : members)
      if (std::find(list.begin(), list.end(), ActivityId(a)) != list.end()) names.ungrouped = o;
  }
  for (const auto& f : problem.facts_of("before")) {
    if (f.args.size() != 2) continue;
    const auto b = activity_of(f.args[0]), a = activity_of(f.args[1]);
    if (b && a) m.precedence.push_back({*b, *a});
  }
  try {
    validate_model(m);
  } catch (const Error& e) {
    fail(where, "", std::string("the task read from PDDL is inconsistent: ") + e.what());
  }
  return out;
}

}  // namespace taws
