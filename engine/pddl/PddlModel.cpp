#include "taws/pddl/PddlModel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <unordered_set>

#include "taws/core/Error.h"
#include "taws/core/Parse.h"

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
  } else if (h == "forall" || h == "exists" || h == "imply" || h == "or" || h == "when" || h == "increase" ||
             h == "decrease" || h == "assign" || h == "=" || h == ">=" || h == "<=" || h == ">" || h == "<") {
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
  const std::optional<double> v = parse_finite(e.atom);
  if (!v) fail(where, what, "expected a number, got '" + e.atom + "'");
  return *v;
}

// An (action template, object) pair the template can take.
struct ActivityRef {
  std::size_t tmpl;
  std::string object;
};

// Reads one task stage by stage; the stages share the problem's indexes.
class PddlReader {
 public:
  PddlReader(const PddlDomain& domain, const PddlProblem& problem, const std::string& where, PddlTask& out)
      : domain_(domain), problem_(problem), where_(where), out_(out) {}

  void read(double cost_scale);

 private:
  std::vector<std::string> objects_of(const std::string& type) const;
  static std::string key(const std::string& predicate, const std::vector<std::string>& args);
  bool has_fact(const std::string& predicate, const std::vector<std::string>& args) const;
  std::optional<ActivityId> activity_of(const std::string& object) const;
  RequirementGroup& group(const std::string& name);

  void read_start();
  void read_travel(const PddlAction& go);
  Template read_template(const PddlAction& a) const;
  void list_activities();
  void add_activities();
  void read_enabled();
  void read_membership();
  void read_goal();
  void read_goal_part(const Sexpr& g, const std::set<std::string>& done_predicates);
  void read_groups_and_precedence();

  const PddlDomain& domain_;
  const PddlProblem& problem_;
  const std::string& where_;
  PddlTask& out_;
  double scale_ = 1.0;
  // Facts as "predicate arg arg" keys: problems with every waypoint pair listed are large.
  std::unordered_set<std::string> fact_keys_;
  std::map<std::string, WaypointId> wp_index_;
  std::vector<Template> templates_;
  std::vector<ActivityRef> acts_;
  std::map<std::string, std::vector<ActivityId>> members_;  // order -> its activities
  std::map<std::string, std::size_t> group_index_;
};

// Objects by type (subtypes included), in declaration order.
std::vector<std::string> PddlReader::objects_of(const std::string& type) const {
  std::vector<std::string> list;
  for (const auto& [n, t] : problem_.objects)
    if (domain_.is_subtype(t, type)) list.push_back(n);
  return list;
}

std::string PddlReader::key(const std::string& predicate, const std::vector<std::string>& args) {
  std::string k = predicate;
  for (const auto& x : args) k.append(" ").append(x);
  return k;
}

bool PddlReader::has_fact(const std::string& predicate, const std::vector<std::string>& args) const {
  return fact_keys_.count(key(predicate, args)) > 0;
}

std::optional<ActivityId> PddlReader::activity_of(const std::string& object) const {
  const PddlNames& names = out_.names;
  for (std::size_t a = 0; a < acts_.size(); ++a)
    if (names.objects[a] == object) return ActivityId(a);
  return std::nullopt;
}

RequirementGroup& PddlReader::group(const std::string& name) {
  TaskModel& m = out_.model;
  auto [it, fresh] = group_index_.emplace(name, m.goal.size());
  if (fresh) {
    m.goal.push_back({name, {}, 0});
    out_.names.groups.push_back(name);
  }
  return m.goal[it->second];
}

void PddlReader::read(double cost_scale) {
  PddlNames& names = out_.names;
  names.domain_name = domain_.name;
  names.problem_name = problem_.name;

  const PddlAction* go = domain_.action(kGoto);
  if (!go) fail(where_, "domain", std::string("expected a ") + kGoto + " action (ROSPlan conventions)");
  // Seconds in temporal and numeric domains; integer cost units in classical ones (no fluents).
  const bool seconds =
      go->durative || domain_.has_requirement(":fluents") || domain_.has_requirement(":numeric-fluents");
  scale_ = seconds ? 1.0 : cost_scale;

  for (const auto& f : problem_.facts) fact_keys_.insert(key(f.predicate, f.args));

  read_start();
  read_travel(*go);
  // Activity templates: every other action acting on (robot, waypoint, object[, order]).
  for (const PddlAction& a : domain_.actions) {
    if (a.name == kGoto) continue;
    templates_.push_back(read_template(a));
  }
  list_activities();
  add_activities();
  read_enabled();
  read_membership();
  read_goal();
  read_groups_and_precedence();
  try {
    validate_model(out_.model);
  } catch (const Error& e) {
    fail(where_, "", std::string("the task read from PDDL is inconsistent: ") + e.what());
  }
}

// The robot and its start.
void PddlReader::read_start() {
  PddlNames& names = out_.names;
  const auto at = problem_.facts_of("robot_at");
  if (at.size() != 1 || at[0].args.size() != 2)
    fail(where_, "init", "expected exactly one (robot_at ROBOT WAYPOINT) fact, got " + std::to_string(at.size()));
  names.robot = at[0].args[0];
  std::vector<std::string> wps = objects_of("waypoint");
  const auto start = std::find(wps.begin(), wps.end(), at[0].args[1]);
  if (start == wps.end()) fail(where_, "init", "robot_at: '" + at[0].args[1] + "' is not a waypoint object");
  std::rotate(wps.begin(), start,
              start + 1);  // the start becomes waypoint 0, the others keep their order
  names.waypoints = wps;
  for (std::size_t i = 0; i < wps.size(); ++i) wp_index_[wps[i]] = WaypointId(i);
}

// Travel times; with a reachable predicate on goto, only the pairs it lists.
void PddlReader::read_travel(const PddlAction& go) {
  TaskModel& m = out_.model;
  const std::size_t k = out_.names.waypoints.size();
  std::vector<Literal> go_condition;
  literals(go.condition, true, go_condition);
  bool need_reachable = false;
  for (const Literal& l : go_condition) need_reachable = need_reachable || l.atom->head() == "reachable";
  m.travel.assign(k * k, std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < k; ++i) m.travel[i * k + i] = 0.0f;
  for (const PddlFluent& f : problem_.fluents) {
    if (f.function != "distance" || f.args.size() != 2) continue;
    const auto a = wp_index_.find(f.args[0]), b = wp_index_.find(f.args[1]);
    if (a == wp_index_.end() || b == wp_index_.end())
      fail(where_, "init", "(distance " + f.args[0] + " " + f.args[1] + "): not two waypoint objects");
    if (f.value < 0) fail(where_, "init", "(distance " + f.args[0] + " " + f.args[1] + ") is negative");
    if (a->second == b->second) continue;
    if (need_reachable && !has_fact("reachable", {f.args[0], f.args[1]})) continue;
    m.travel[std::size_t(a->second) * k + b->second] = static_cast<float>(f.value / scale_);
  }
}

// One action's template: its parameters, predicates and duration.
Template PddlReader::read_template(const PddlAction& a) const {
  Template t;
  t.action = &a;
  std::optional<std::size_t> wp, obj;
  for (std::size_t i = 0; i < a.parameters.size(); ++i) {
    const std::string& type = a.parameters[i].type;
    if (domain_.is_subtype(type, "robot") || domain_.is_subtype(type, "count")) continue;
    if (domain_.is_subtype(type, "waypoint")) {
      if (!wp) wp = i;
    } else if (domain_.is_subtype(type, "order")) {
      if (!t.group) t.group = i;
    } else if (!obj) {
      obj = i;
    }
  }
  if (!wp || !obj)
    fail(where_, "domain",
         "action '" + a.name + "': expected parameters (robot, waypoint, object[, order]) as in inspect_doughnut");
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
    if (t.group && t.group_predicate.empty() && args_are(*l.atom, {&po, &a.parameters[*t.group].name}))
      t.group_predicate = l.atom->head();
    if (args_are(*l.atom, {&po})) {
      for (const Literal& e : eff)
        if (!e.positive && e.atom->head() == l.atom->head() && args_are(*e.atom, {&po})) t.pending = l.atom->head();
    }
  }
  for (const Literal& e : eff)
    if (e.positive && t.done.empty() && args_are(*e.atom, {&po})) t.done = e.atom->head();
  if (t.available.empty())
    fail(where_, "domain",
         "action '" + a.name + "': no condition (P " + pw + " " + po + ") saying where it can be done");
  // Duration: durative (= ?duration X); classical (increase (total-cost) X).
  const Sexpr* value = nullptr;
  if (a.durative) {
    const Sexpr& d = *a.duration;
    if (d.head() != "=" || d.items.size() != 3)
      fail(where_, "domain", "action '" + a.name + "': expected (= ?duration X)");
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
    t.constant = number_atom(*value, where_, "action '" + a.name + "' duration") / scale_;
  } else if (value->items.size() == 2 && args_are(*value, {&po})) {
    t.function = value->head();
  } else {
    fail(where_, "domain",
         "action '" + a.name + "': expected a number or (FUNCTION " + po + ") as its duration, got " +
             to_string(*value));
  }
  return t;
}

// Activities: (template, object) pairs the template can take.
void PddlReader::list_activities() {
  for (std::size_t ti = 0; ti < templates_.size(); ++ti) {
    const Template& t = templates_[ti];
    for (const std::string& o : objects_of(t.action->parameters[t.obj].type)) {
      if (!t.pending.empty() && !has_fact(t.pending, {o})) continue;
      if (!t.group_predicate.empty()) {
        bool grouped = false;
        for (const auto& f : problem_.facts)
          grouped = grouped || (f.predicate == t.group_predicate && f.args.size() == 2 && f.args[0] == o);
        if (!grouped) continue;
      }
      acts_.push_back({ti, o});
    }
  }
  // Model order = the objects' declaration order (what the writer keeps).
  std::map<std::string, std::size_t> declared;
  for (std::size_t i = 0; i < problem_.objects.size(); ++i) declared.emplace(problem_.objects[i].first, i);
  std::stable_sort(acts_.begin(), acts_.end(),
                   [&](const ActivityRef& a, const ActivityRef& b) { return declared[a.object] < declared[b.object]; });
}

// The activities with their durations, and the action names they come from.
void PddlReader::add_activities() {
  TaskModel& m = out_.model;
  PddlNames& names = out_.names;
  std::map<std::size_t, std::size_t> action_index;  // template -> names.actions index
  for (std::size_t a = 0; a < acts_.size(); ++a) {
    const Template& t = templates_[acts_[a].tmpl];
    double duration = t.constant.value_or(0.0);
    if (!t.constant) {
      bool found = false;
      for (const PddlFluent& f : problem_.fluents) {
        if (f.function == t.function && f.args.size() == 1 && f.args[0] == acts_[a].object) {
          duration = f.value / scale_;
          found = true;
        }
      }
      if (!found) fail(where_, "init", "no (= (" + t.function + " " + acts_[a].object + ") VALUE) for its duration");
    }
    m.activities.push_back({acts_[a].object, t.action->name + " " + acts_[a].object, duration});
    names.objects.push_back(acts_[a].object);
    auto [it, fresh] = action_index.emplace(acts_[a].tmpl, names.actions.size());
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
  if (!templates_.empty()) {
    names.pending = templates_[0].pending;
    names.done = templates_[0].done;
    names.activity_type = templates_[0].action->parameters[templates_[0].obj].type;
  }
}

// Where each activity can be done: one pass over the facts.
void PddlReader::read_enabled() {
  TaskModel& m = out_.model;
  const std::size_t k = out_.names.waypoints.size();
  std::map<std::pair<std::string, std::string>, std::vector<ActivityId>> by_availability;  // (predicate, object)
  for (std::size_t a = 0; a < acts_.size(); ++a)
    by_availability[{templates_[acts_[a].tmpl].available, acts_[a].object}].push_back(ActivityId(a));
  m.enabled.assign(k, {});
  for (const auto& f : problem_.facts) {
    if (f.args.size() != 2) continue;
    const auto it = by_availability.find({f.predicate, f.args[1]});
    if (it == by_availability.end()) continue;
    const auto w = wp_index_.find(f.args[0]);
    if (w == wp_index_.end())
      fail(where_, "init", "(" + f.predicate + " " + f.args[0] + " ...): not a waypoint object");
    m.enabled[w->second].insert(m.enabled[w->second].end(), it->second.begin(), it->second.end());
  }
  for (auto& list : m.enabled) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  m.may_dwell.assign(k, 1);
  m.penalty_rate.assign(k, 0.0);
}

// Order membership.
void PddlReader::read_membership() {
  for (std::size_t a = 0; a < acts_.size(); ++a) {
    const Template& t = templates_[acts_[a].tmpl];
    if (t.group_predicate.empty()) continue;
    for (const auto& f : problem_.facts)
      if (f.predicate == t.group_predicate && f.args.size() == 2 && f.args[0] == acts_[a].object)
        members_[f.args[1]].push_back(ActivityId(a));
  }
}

// The goal.
void PddlReader::read_goal() {
  std::vector<const Sexpr*> parts;
  if (problem_.goal.head() == "and") {
    for (std::size_t i = 1; i < problem_.goal.items.size(); ++i) parts.push_back(&problem_.goal.items[i]);
  } else if (problem_.goal.is_list && !problem_.goal.items.empty()) {
    parts.push_back(&problem_.goal);
  }
  std::set<std::string> done_predicates;
  for (const Template& t : templates_)
    if (!t.done.empty()) done_predicates.insert(t.done);
  for (const Sexpr* g : parts) read_goal_part(*g, done_predicates);
}

void PddlReader::read_goal_part(const Sexpr& g, const std::set<std::string>& done_predicates) {
  const std::string& h = g.head();
  if (h == ">=" && g.items.size() == 3 && g.items[1].is_list && g.items[1].items.size() == 2 &&
      !g.items[1].items[1].is_list) {
    const std::string& order = g.items[1].items[1].atom;
    RequirementGroup& rg = group(order);
    rg.activities = members_[order];
    const double kneed = number_atom(g.items[2], where_, "goal");
    if (kneed < 0 || kneed != std::floor(kneed)) fail(where_, "goal", "expected a whole count in " + to_string(g));
    rg.at_least = static_cast<std::uint32_t>(kneed);
  } else if (done_predicates.count(h) && g.items.size() == 2 && !g.items[1].is_list) {
    const auto a = activity_of(g.items[1].atom);
    if (!a) fail(where_, "goal", to_string(g) + ": '" + g.items[1].atom + "' is not an activity any action can do");
    std::string order = "goal";
    for (const auto& [o, list] : members_)
      if (std::find(list.begin(), list.end(), *a) != list.end()) order = o;
    RequirementGroup& rg = group(order);
    rg.activities.push_back(*a);
    ++rg.at_least;
  } else if (h == "order_count" && g.items.size() == 3) {
    // Counter objects: count the count_step links from the initial count to the goal's.
    const std::string& order = g.items[1].atom;
    std::string c;
    for (const auto& f : problem_.facts_of("order_count"))
      if (f.args.size() == 2 && f.args[0] == order) c = f.args[1];
    std::uint32_t steps = 0;
    while (c != g.items[2].atom && steps <= problem_.facts.size()) {
      std::string next;
      for (const auto& f : problem_.facts_of("count_step"))
        if (f.args.size() == 3 && f.args[0] == order && f.args[1] == c && f.args[2] != c) next = f.args[2];
      if (next.empty()) fail(where_, "goal", to_string(g) + ": no count_step chain leads there");
      c = next;
      ++steps;
    }
    RequirementGroup& rg = group(order);
    rg.activities = members_[order];
    rg.at_least = steps;
  } else {
    fail(where_, "goal",
         "expected (>= (order_complete ORDER) K), (DONE OBJECT) or (order_count ORDER N) parts, "
         "got " +
             to_string(g));
  }
}

// Each activity's goal group, the order of those in none, and (before A B) precedence.
void PddlReader::read_groups_and_precedence() {
  TaskModel& m = out_.model;
  PddlNames& names = out_.names;
  const std::size_t n = acts_.size();
  names.group_of.assign(n, -1);
  for (std::size_t g = 0; g < m.goal.size(); ++g)
    for (ActivityId a : m.goal[g].activities) names.group_of[a] = int(g);
  for (std::size_t a = 0; a < n; ++a) {
    if (names.group_of[a] >= 0) continue;
    for (const auto& [o, list] : members_)
      if (std::find(list.begin(), list.end(), ActivityId(a)) != list.end()) names.ungrouped = o;
  }
  for (const auto& f : problem_.facts_of("before")) {
    if (f.args.size() != 2) continue;
    const auto b = activity_of(f.args[0]), a = activity_of(f.args[1]);
    if (b && a) m.precedence.push_back({*b, *a});
  }
}

}  // namespace

PddlTask model_from_pddl(const PddlDomain& domain, const PddlProblem& problem, const std::string& where,
                         double cost_scale) {
  PddlTask out;
  PddlReader(domain, problem, where, out).read(cost_scale);
  return out;
}

}  // namespace taws
