#include "taws/task/TaskSpec.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "taws/core/Error.h"

namespace taws {

namespace {

// Kahn's algorithm over the precedence pairs: what is left over lies on a cycle.
void check_acyclic(const std::vector<std::pair<std::size_t, std::size_t>>& pairs, const std::vector<ActivityName>& acts,
                   const std::string& origin) {
  std::vector<std::size_t> indegree(acts.size(), 0);
  std::vector<std::vector<std::size_t>> next(acts.size());
  for (const auto& [b, a] : pairs) {
    next[b].push_back(a);
    ++indegree[a];
  }
  std::vector<std::size_t> ready;
  for (std::size_t a = 0; a < acts.size(); ++a)
    if (indegree[a] == 0) ready.push_back(a);
  while (!ready.empty()) {
    const std::size_t a = ready.back();
    ready.pop_back();
    for (std::size_t n : next[a])
      if (--indegree[n] == 0) ready.push_back(n);
  }
  for (std::size_t a = 0; a < acts.size(); ++a) {
    if (indegree[a] > 0) {
      fail(origin, "task.precedence",
           "the pairs form a cycle through activity '" + acts[a].qualified_id + "' (no order can satisfy them)");
    }
  }
}

}  // namespace

ResolvedTask resolve_task(const TaskSpec& spec, const std::vector<ActivityName>& acts, const std::string& origin) {
  std::map<std::string, std::vector<std::size_t>> by_id;
  std::map<std::string, std::size_t> by_qualified;
  for (std::size_t i = 0; i < acts.size(); ++i) {
    by_id[acts[i].id].push_back(i);
    by_qualified[acts[i].qualified_id] = i;
  }
  const auto lookup = [&](const std::string& ref, const std::string& field) -> std::size_t {
    if (auto q = by_qualified.find(ref); q != by_qualified.end()) return q->second;
    const auto it = by_id.find(ref);
    if (it == by_id.end()) {
      std::string known;
      std::size_t shown = 0;
      for (const auto& [id, _] : by_id) {
        if (shown++ == 8) {
          known += ", ...";
          break;
        }
        known += (known.empty() ? "" : ", ") + id;
      }
      fail(origin, field, "unknown activity '" + ref + "' (the activity plugins provide: " + known + ")");
    }
    if (it->second.size() > 1) {
      fail(origin, field,
           "activity '" + ref + "' is provided by several plugin instances; write it as instance:" + ref);
    }
    return it->second.front();
  };
  ResolvedTask task;
  task.durations.resize(acts.size());
  for (std::size_t i = 0; i < acts.size(); ++i) task.durations[i] = acts[i].duration;
  for (const auto& [id, d] : spec.durations) {
    if (!(d >= 0.0) || !std::isfinite(d)) fail(origin, "task.durations." + id, "expected a duration >= 0 seconds");
    task.durations[lookup(id, "task.durations")] = d;
  }
  std::vector<int> owner(acts.size(), -1);
  for (std::size_t g = 0; g < spec.groups.size(); ++g) {
    const TaskGroupSpec& sg = spec.groups[g];
    const std::string field = "task.groups[" + std::to_string(g) + "].activities";
    ResolvedTask::Group group;
    group.name = sg.name;
    for (const std::string& ref : sg.activities) {
      const std::size_t a = lookup(ref, field);
      // The group being built is not in task.groups yet: a repeat within it is caught first.
      if (owner[a] == static_cast<int>(g)) {
        std::string group_name = "'";  // built by appending: GCC 12 warns falsely on "'" + string (-Wrestrict)
        group_name.append(sg.name.empty() ? std::to_string(g) : sg.name).append("'");
        fail(origin, field, "activity '" + ref + "' is listed twice in group " + group_name);
      }
      if (owner[a] >= 0) {
        const std::string& other = task.groups.at(std::size_t(owner[a])).name;
        fail(origin, field,
             "activity '" + ref + "' already belongs to group '" + other + "' (groups must be disjoint)");
      }
      owner[a] = static_cast<int>(g);
      group.activities.push_back(a);
    }
    if (sg.at_least && *sg.at_least > group.activities.size()) {
      fail(origin, "task.groups[" + std::to_string(g) + "].at_least",
           "is " + std::to_string(*sg.at_least) + " but the group lists only " +
               std::to_string(group.activities.size()) + " activities");
    }
    group.at_least = sg.at_least ? *sg.at_least : static_cast<std::uint32_t>(group.activities.size());
    task.groups.push_back(std::move(group));
  }
  for (std::size_t i = 0; i < spec.precedence.size(); ++i) {
    const auto& [b, a] = spec.precedence[i];
    const std::string field = "task.precedence[" + std::to_string(i) + "]";
    task.precedence.emplace_back(lookup(b, field), lookup(a, field));
  }
  // Relevant: group members plus the predecessor closure.
  std::vector<std::uint8_t> relevant(acts.size(), 0);
  for (const auto& g : task.groups)
    for (std::size_t a : g.activities) relevant[a] = 1;
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [before, after] : task.precedence) {
      if (relevant[after] && !relevant[before]) relevant[before] = changed = true;
    }
  }
  for (std::size_t i = 0; i < task.precedence.size(); ++i) {
    const auto& [before, after] = task.precedence[i];
    const std::string field = "task.precedence[" + std::to_string(i) + "]";
    if (before == after) fail(origin, field, "activity '" + spec.precedence[i].first + "' cannot precede itself");
    if (!relevant[after]) {
      fail(origin, field,
           "activity '" + spec.precedence[i].second +
               "' is in no task group (a pair orders activities of the groups, or ones that precede them)");
    }
  }
  check_acyclic(task.precedence, acts, origin);
  for (std::size_t a = 0; a < acts.size(); ++a)
    if (relevant[a]) task.relevant.push_back(a);
  return task;
}

}  // namespace taws
