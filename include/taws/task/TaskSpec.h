#pragma once
// What the robot must do, as a user writes it (a scenario's `task:`, or C++
// and Python callers): groups of activity ids, each satisfied when at least
// some of its activities are done, precedence between activities, and
// duration overrides. Resolved once against the activities the plugin
// instances provide (resolve_task) into indices the task model uses.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace taws {

struct TaskGroupSpec {
  std::string name;
  std::vector<std::string> activities;    // activity ids ("id", or "instance:id" when ids clash)
  std::optional<std::uint32_t> at_least;  // default: all of them
};

struct TaskSpec {
  std::vector<TaskGroupSpec> groups;
  std::vector<std::pair<std::string, std::string>> precedence;  // (before, after)
  std::vector<std::pair<std::string, double>> durations;        // seconds, by activity id
};

// An activity the task may refer to: its plugin's id, and "instance:id".
struct ActivityName {
  std::string id;
  std::string qualified_id;
  std::string name;       // for messages ("inspect dougnut_3")
  double duration = 0.0;  // the plugin's
};

// The task over a list of activities (indices into that list).
struct ResolvedTask {
  struct Group {
    std::string name;
    std::vector<std::size_t> activities;
    std::uint32_t at_least = 0;
  };
  std::vector<Group> groups;
  std::vector<std::pair<std::size_t, std::size_t>> precedence;
  // The activities a plan may need (group members and their predecessors), ascending.
  std::vector<std::size_t> relevant;
  std::vector<double> durations;  // per activity, overrides applied
};

// Throws Error("ORIGIN: task.FIELD: ...") for an unknown or ambiguous id, an
// activity listed twice or in two groups, at_least above a group's size, a
// negative or non-finite duration.
ResolvedTask resolve_task(const TaskSpec& spec, const std::vector<ActivityName>& activities, const std::string& origin);

}  // namespace taws
