#include "taws/pddl/PlanParser.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "taws/core/Error.h"

namespace taws {

namespace {

constexpr const char* kGoto = "goto_waypoint";

// Lines that mean "this problem has no plan", lower case.
constexpr const char* kUnsolvableMarks[] = {
    "problem unsolvable",                                // POPF, OPTIC: ";; Problem unsolvable!"
    "search stopped without finding a solution",         // Fast Downward
    "completely explored state space",                   // Fast Downward: "-- no solution!"
    "problem detected as unsolvable",                    // ENHSP
    "goals of the planning problem can not be reached",  // LPG-td
    "problem proven unsolvable",
};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::optional<double> read_number(std::string_view& s) {
  s = trim(s);
  std::string buf(s.substr(0, std::min<std::size_t>(s.size(), 64)));
  char* end = nullptr;
  const double v = std::strtod(buf.c_str(), &end);
  if (end == buf.c_str() || !std::isfinite(v)) return std::nullopt;
  s.remove_prefix(std::size_t(end - buf.c_str()));
  return v;
}

// "(name arg ...)" at the front of `s`; consumes it.
bool read_action(std::string_view& s, PlanAction& a) {
  s = trim(s);
  if (s.empty() || s.front() != '(') return false;
  const std::size_t close = s.find(')');
  if (close == std::string_view::npos) return false;
  const std::string_view inside = s.substr(1, close - 1);
  if (inside.find('(') != std::string_view::npos) return false;
  std::vector<std::string> tokens;
  std::size_t i = 0;
  while (i < inside.size()) {
    while (i < inside.size() && std::isspace(static_cast<unsigned char>(inside[i]))) ++i;
    const std::size_t b = i;
    while (i < inside.size() && !std::isspace(static_cast<unsigned char>(inside[i]))) ++i;
    if (i > b) tokens.push_back(lower(inside.substr(b, i - b)));
  }
  if (tokens.empty()) return false;
  a.name = tokens[0];
  a.args.assign(tokens.begin() + 1, tokens.end());
  s.remove_prefix(close + 1);
  return true;
}

// What may follow an action: nothing, a comment, or "[d]" / "[D:d; C:c]".
bool read_tail(std::string_view s, PlanAction& a) {
  s = trim(s);
  if (s.empty() || s.front() == ';') return true;
  if (s.front() != '[') return false;
  const std::size_t close = s.find(']');
  if (close == std::string_view::npos) return false;
  std::string_view inside = trim(s.substr(1, close - 1));
  if (inside.size() >= 2 && (inside[0] == 'D' || inside[0] == 'd') && inside[1] == ':') inside.remove_prefix(2);
  const auto d = read_number(inside);
  if (!d) return false;
  a.duration = *d;
  const std::string_view rest = trim(s.substr(close + 1));
  return rest.empty() || rest.front() == ';';
}

std::optional<PlanAction> timed_line(std::string_view line, std::size_t number) {
  PlanAction a;
  a.line = number;
  std::string_view s = trim(line);
  if (s.empty() || !(std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '.')) return std::nullopt;
  const auto t = read_number(s);
  if (!t || *t < 0) return std::nullopt;
  s = trim(s);
  if (s.empty() || s.front() != ':') return std::nullopt;
  s.remove_prefix(1);
  if (!read_action(s, a) || !read_tail(s, a)) return std::nullopt;
  a.start = *t;
  return a;
}

std::optional<PlanAction> sequential_line(std::string_view line, std::size_t number) {
  PlanAction a;
  a.line = number;
  std::string_view s = line;
  if (!read_action(s, a) || !read_tail(s, a)) return std::nullopt;
  a.duration.reset();  // a sequential plan carries no times
  return a;
}

template <typename F>
void for_each_line(std::string_view text, F&& f) {
  std::size_t pos = 0, number = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    f(line, ++number);
    pos = end + 1;
  }
}

}  // namespace

PlannerOutput parse_planner_output(std::string_view text) {
  PlannerOutput out;
  bool in_block = false;
  for_each_line(text, [&](std::string_view line, std::size_t number) {
    if (auto a = timed_line(line, number)) {
      if (!in_block) out.plans.emplace_back();
      in_block = true;
      out.plans.back().actions.push_back(std::move(*a));
      out.plans.back().at_end = true;
      return;
    }
    if (!trim(line).empty() && !out.plans.empty()) out.plans.back().at_end = false;
    in_block = false;
    if (out.unsolvable.empty()) {
      const std::string l = lower(line);
      for (const char* mark : kUnsolvableMarks)
        if (l.find(mark) != std::string::npos) out.unsolvable = std::string(trim(line));
    }
  });
  return out;
}

std::vector<PlanAction> parse_plan_file(std::string_view text, const std::string& name) {
  std::vector<PlanAction> out;
  for_each_line(text, [&](std::string_view line, std::size_t number) {
    const std::string_view s = trim(line);
    if (s.empty() || s.front() == ';') return;
    if (auto a = timed_line(s, number)) {
      out.push_back(std::move(*a));
    } else if (auto b = sequential_line(s, number)) {
      out.push_back(std::move(*b));
    } else {
      fail(name, "",
           "line " + std::to_string(number) +
               ": expected a plan line 'T: (action args) [D]' or '(action args)', got '" +
               std::string(s.substr(0, 80)) + "'");
    }
  });
  return out;
}

PlanText read_plan_text(std::string_view text, const std::string& name) {
  PlanText out;
  try {
    out.actions = parse_plan_file(text, name);
  } catch (const Error&) {
    PlannerOutput printed = parse_planner_output(text);
    if (printed.plans.empty()) throw;
    out.printed_plans = printed.plans.size();
    out.actions = std::move(printed.plans.back().actions);
  }
  return out;
}

MappedPlan map_plan(const std::vector<PlanAction>& actions, const TaskModel& model, const PddlNames& names,
                    bool use_times) {
  MappedPlan out;
  const auto refuse = [&](const PlanAction& a, const std::string& why) {
    out.ok = false;
    out.error = "plan line " + std::to_string(a.line) + " (" + a.name + "): " + why;
    return out;
  };
  const bool timed =
      use_times && std::all_of(actions.begin(), actions.end(), [](const PlanAction& a) { return a.start.has_value(); });
  std::vector<PlanStep> steps;
  for (const PlanAction& a : actions) {
    PlanStep step;
    if (a.args.size() < 3)
      return refuse(a, "expected at least 3 arguments (robot, waypoint, ...), got " + std::to_string(a.args.size()));
    if (a.args[0] != names.robot)
      return refuse(a, "robot '" + a.args[0] + "' is not the task's robot '" + names.robot + "'");
    const auto from = names.waypoint(a.args[1]);
    if (!from) return refuse(a, "'" + a.args[1] + "' is not a waypoint of the task");
    if (a.name == kGoto) {
      const auto to = names.waypoint(a.args[2]);
      if (!to) return refuse(a, "'" + a.args[2] + "' is not a waypoint of the task");
      step.kind = PlanStep::Kind::go;
      step.from = *from;
      step.to = *to;
      step.duration = double(model.travel_time(*from, *to));
    } else {
      const auto action = names.action(a.name);
      if (!action) return refuse(a, "unknown action (the task's actions: goto_waypoint and its activity templates)");
      std::optional<ActivityId> found;
      std::string other;
      for (std::size_t i = 0; i < names.objects.size(); ++i) {
        if (names.objects[i] != a.args[2]) continue;
        if (names.action_of[i] == *action)
          found = ActivityId(i);
        else
          other = names.actions[names.action_of[i]].action;
      }
      if (!found && !other.empty())
        return refuse(a, "'" + a.args[2] + "' is done by action " + other + ", not " + a.name);
      if (!found) return refuse(a, "'" + a.args[2] + "' is not an activity of the task");
      // The order argument (part_of ?x ?o in the domain), when the action prints one.
      const std::string& order = names.group_object(*found);
      if (a.args.size() > 3 && !order.empty() && a.args[3] != order) {
        bool member = false;
        for (std::size_t g = 0; g < model.goal.size() && g < names.groups.size(); ++g)
          if (names.groups[g] == a.args[3])
            member = member || std::find(model.goal[g].activities.begin(), model.goal[g].activities.end(), *found) !=
                                   model.goal[g].activities.end();
        if (!member) return refuse(a, "'" + a.args[2] + "' is part of " + order + ", not '" + a.args[3] + "'");
      }
      step.kind = PlanStep::Kind::act;
      step.from = step.to = *from;
      step.activity = *found;
      step.duration = model.activities[*found].duration;
    }
    if (timed) {
      step.start = *a.start;
      if (a.duration) step.duration = *a.duration;
    }
    steps.push_back(step);
  }
  if (!timed) {
    out.plan = evaluate_plan(model, std::move(steps));
  } else {
    std::stable_sort(steps.begin(), steps.end(),
                     [](const PlanStep& x, const PlanStep& y) { return x.start < y.start; });
    out.plan.duration = steps.empty() ? 0.0 : steps.back().start + steps.back().duration;
    for (const PlanStep& s : steps)
      if (s.kind == PlanStep::Kind::act)
        out.plan.penalty += model.activities[s.activity].duration * model.penalty_rate[s.to];
    out.plan.steps = std::move(steps);
  }
  out.ok = true;
  return out;
}

std::string write_timed_plan(const Plan& plan, const PddlNames& names) {
  std::string out;
  char num[64];
  const auto fixed3 = [&](double v) {
    std::snprintf(num, sizeof num, "%.3f", v);
    return std::string(num);
  };
  // Starts follow the rounded durations, so rounding never makes neighbours overlap.
  const auto round3 = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  double end = 0.0;
  for (const PlanStep& s : plan.steps) {
    const double start = std::max(round3(s.start), end);
    end = start + round3(s.duration);
    std::string action;
    if (s.kind == PlanStep::Kind::go) {
      action = "(goto_waypoint " + names.robot + " " + names.waypoints[s.from] + " " + names.waypoints[s.to] + ")";
    } else {
      action = "(" + names.actions[names.action_of[s.activity]].action + " " + names.robot + " " +
               names.waypoints[s.to] + " " + names.objects[s.activity];
      if (!names.group_object(s.activity).empty()) action += " " + names.group_object(s.activity);
      action += ")";
    }
    out += fixed3(start) + ": " + action + "  [" + fixed3(s.duration) + "]\n";
  }
  return out;
}

ExternalPlanCheck check_external_plan(const std::vector<PlanAction>& actions, const TaskModel& model,
                                      const PddlNames& names, bool use_times, double tolerance) {
  ExternalPlanCheck out;
  MappedPlan mapped = map_plan(actions, model, names, use_times);
  if (!mapped.ok) {
    out.reason = mapped.error;
    return out;
  }
  const PlanCheck check = validate_plan(model, mapped.plan, tolerance);
  if (!check.valid) {
    out.reason = check.reason;
    return out;
  }
  out.valid = true;
  out.plan = evaluate_plan(model, std::move(mapped.plan.steps));
  return out;
}

}  // namespace taws
