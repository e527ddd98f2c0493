#pragma once
// Hand-made task models and helpers shared by the PDDL and external-planner tests.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "support/TestSupport.h"
#include "taws/core/AtomicFile.h"
#include "taws/pddl/PddlWriter.h"
#include "taws/task/TaskModel.h"

namespace taws::test {

// Straight-line travel between points (seconds at 1 m/s).
inline std::vector<float> travel_between(const std::vector<std::pair<double, double>>& points) {
  const std::size_t k = points.size();
  std::vector<float> t(k * k, 0.0f);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
      t[i * k + j] =
          static_cast<float>(std::hypot(points[i].first - points[j].first, points[i].second - points[j].second));
  return t;
}

// The reference task class: 5 waypoints, 3 doughnuts, "at least 2 of the 3".
inline TaskModel doughnut_model() {
  TaskModel m;
  m.travel = travel_between({{0, 0}, {1.5, 0.5}, {4, 1}, {0.3, 3.2}, {5, 5}});
  m.activities = {{"dougnut_1", "inspect dougnut_1", 5.0},
                  {"dougnut_2", "inspect dougnut_2", 5.0},
                  {"dougnut_3", "inspect dougnut_3", 5.0}};
  m.enabled = {{}, {0}, {1, 2}, {0, 2}, {1}};
  m.may_dwell = {1, 1, 1, 1, 1};
  m.penalty_rate = {0, 0, 0, 0, 0};
  m.goal = {{"order_0", {0, 1, 2}, 2}};
  return m;
}

inline PddlVocabulary doughnut_vocabulary() {
  PddlVocabulary v;
  v.actions.assign(3, "inspect_doughnut");
  return v;
}

// Everything at once: two templates with varying durations, precedence, an
// ungrouped predecessor, two groups, an unreachable pair, a forbidden waypoint,
// odd activity ids, a penalty rate.
inline TaskModel mixed_model() {
  TaskModel m;
  m.travel = travel_between({{0, 0}, {2, 0}, {2, 2}, {0, 2}, {9, 9}, {1, 1}});
  const std::size_t k = 6;
  m.travel[4 * k + 5] = m.travel[5 * k + 4] = std::numeric_limits<float>::infinity();
  m.activities = {{"C-BS.output", "use C-BS.output", 8.0},
                  {"C-CS1.input", "use C-CS1.input", 12.5},
                  {"dougnut_1", "inspect dougnut_1", 5.0},
                  {"dougnut_2", "inspect dougnut_2", 4.0},
                  {"3rd", "use 3rd", 8.0}};
  m.enabled = {{}, {0, 2}, {1, 3}, {4}, {2, 3}, {0, 1, 2, 3, 4}};
  m.may_dwell = {1, 1, 1, 1, 1, 0};  // waypoint 5 enables everything but is forbidden
  m.penalty_rate = {0, 0.5, 0, 0, 0, 0};
  m.goal = {{"delivery", {0, 1}, 2}, {"inspection", {2, 3}, 1}};
  m.precedence = {{4, 0}, {0, 1}};  // "3rd" (ungrouped) before C-BS.output before C-CS1.input
  return m;
}

inline PddlVocabulary mixed_vocabulary() {
  PddlVocabulary v;
  v.robot = "Robbie";
  v.actions = {"use_machine", "use_machine", "inspect_doughnut", "inspect_doughnut", "use_machine"};
  return v;
}

// A planner stand-in: a shell script (the runner runs it without a shell; the program may be one).
inline std::filesystem::path write_script(const std::filesystem::path& path, const std::string& body) {
  write_text(path, "#!/bin/sh\n" + body);
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

inline std::filesystem::path planner_outputs_dir() {
  const auto robis = robis_dir();
  return robis.empty() ? std::filesystem::path() : robis.parent_path() / "planner-outputs";
}

#define TAWS_REQUIRE_PLANNER_OUTPUTS()                                                                \
  do {                                                                                                \
    TAWS_REQUIRE_DATASET();                                                                           \
    if (!std::filesystem::exists(::taws::test::planner_outputs_dir() / "README.md"))                  \
      GTEST_SKIP() << "recorded planner outputs not found (expected planner-outputs/ beside robis/)"; \
  } while (0)

}  // namespace taws::test
