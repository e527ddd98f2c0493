#include <gtest/gtest.h>

#include "support/TestSupport.h"
#include "taws/core/Error.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/scenario/RobisConverter.h"
#include "taws/scenario/Scenario.h"
#include "taws/task/TaskSpec.h"

namespace taws {
namespace {

const char* kFull = R"(
map: maps/house.yaml
robot: {name: tb3, start: [1.5, 2.0], radius: 0.2, speed: 0.5, unknown_is_free: true}
roadmap: {strategy: batch, nodes: 3000, k: 12, connect: knn, sampler: halton, seed: 4, cache: cache/house.taws}
plugins: {paths: [../my-plugins]}
activities:
  - plugin: ring
    name: doughnuts
    pddl_action: inspect_doughnut
    options: {instances: [{name: d1, x: 1, y: 2}]}
preferences:
  - {plugin: zone, name: doors, options: {hard_regions: {file: prefs.yaml}}}
task:
  groups:
    - {name: order_0, activities: [d1], at_least: 1}
  precedence: [[d1, d1]]
  durations: {d1: 7}
sampler: {separation_radius: 0.3, suppression: 0.25, score_activities: all, enable_threshold: 0.5, seed: 9}
anytime: {initial_size: 2, step: 3, call_limit: 5, time_limit: 60, stop_when_optimal: false}
output: {json: out/run.json, svg: out/run.svg, plan: out/run.plan}
)";

TEST(Scenario, ReadsEveryField) {
  const Scenario s = parse_scenario(kFull, "/data/s/scenario.yaml");
  EXPECT_EQ(s.run.map, std::filesystem::path("/data/s/maps/house.yaml"));
  EXPECT_EQ(s.run.robot.name, "tb3");
  EXPECT_EQ(s.run.robot.start, (std::vector<double>{1.5, 2.0}));
  EXPECT_DOUBLE_EQ(s.run.robot.radius, 0.2);
  EXPECT_DOUBLE_EQ(s.run.robot.speed, 0.5);
  EXPECT_TRUE(s.run.robot.unknown_is_free);
  EXPECT_EQ(s.run.roadmap.strategy, RoadmapStrategy::batch);
  EXPECT_EQ(s.run.roadmap.batch.nodes, 3000u);
  EXPECT_EQ(s.run.roadmap.batch.k, 12u);
  EXPECT_EQ(s.run.roadmap.batch.sampler, SampleSequence::halton);
  EXPECT_EQ(s.run.roadmap.batch.seed, 4u);
  EXPECT_EQ(s.run.roadmap_cache, std::filesystem::path("/data/s/cache/house.taws"));
  EXPECT_EQ(s.run.plugins.paths[0], std::filesystem::path("/data/my-plugins"));
  ASSERT_EQ(s.run.activities.size(), 1u);
  EXPECT_EQ(s.run.activities[0].plugin, "ring");
  EXPECT_EQ(s.run.activities[0].pddl_action, "inspect_doughnut");
  EXPECT_TRUE(s.run.activities[0].options.find("instances")->is_list());
  EXPECT_EQ(s.run.preferences[0].pddl_action, "do_zone");
  ASSERT_EQ(s.run.task.groups.size(), 1u);
  EXPECT_EQ(*s.run.task.groups[0].at_least, 1u);
  EXPECT_EQ(s.run.task.precedence.size(), 1u);
  EXPECT_DOUBLE_EQ(s.run.task.durations[0].second, 7.0);
  EXPECT_DOUBLE_EQ(s.run.sampler.separation_radius, 0.3);
  EXPECT_DOUBLE_EQ(s.run.sampler.suppression, 0.25);
  EXPECT_EQ(s.run.sampler.score_activities, ScoredActivities::all);
  EXPECT_EQ(s.run.sampler.seed, 9u);
  EXPECT_EQ(s.run.anytime.initial_size, 2u);
  EXPECT_EQ(s.run.anytime.step, 3u);
  EXPECT_DOUBLE_EQ(s.run.anytime.call_limit, 5.0);
  EXPECT_DOUBLE_EQ(s.run.anytime.time_limit, 60.0);
  EXPECT_FALSE(s.run.anytime.stop_when_optimal);
  EXPECT_EQ(s.output.plan, std::filesystem::path("/data/s/out/run.plan"));
}

TEST(Scenario, DefaultsAreThePapersSettings) {
  const Scenario s = parse_scenario(
      "map: m.yaml\nrobot: {start: [0, 0]}\nactivities: [{plugin: ring}]\ntask: {groups: [{activities: [a]}]}\n",
      "s.yaml");
  EXPECT_EQ(s.run.roadmap.strategy, RoadmapStrategy::expansion);
  EXPECT_EQ(s.run.roadmap.expansion.nodes, 1000u);
  EXPECT_DOUBLE_EQ(s.run.roadmap.expansion.min_separation, 0.8);
  EXPECT_DOUBLE_EQ(s.run.robot.speed, 1.0);
  EXPECT_EQ(s.run.anytime.initial_size, 1u);
  EXPECT_EQ(s.run.anytime.step, 4u);
  EXPECT_DOUBLE_EQ(s.run.anytime.call_limit, 10.0);
  EXPECT_DOUBLE_EQ(s.run.anytime.time_limit, 600.0);
  EXPECT_EQ(s.run.activities[0].name, "ring");
  EXPECT_FALSE(s.run.task.groups[0].at_least.has_value());
}

void expect_error(const std::string& text, const std::string& needle) {
  try {
    parse_scenario(text, "bad.yaml");
    FAIL() << "expected an error mentioning: " << needle;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.rfind("bad.yaml: ", 0), 0u) << what;
  }
}

TEST(Scenario, EveryFieldIsValidatedWithItsName) {
  const std::string ok_tail = "activities: [{plugin: ring}]\ntask: {groups: [{activities: [a]}]}\n";
  const std::string head = "map: m.yaml\nrobot: {start: [0, 0]}\n";
  expect_error("map: m.yaml\n" + ok_tail, "robot: missing");
  expect_error("map: m.yaml\nrobot: {radius: 1}\n" + ok_tail, "robot.start: missing");
  expect_error("map: m.yaml\nrobot: {start: [0, x]}\n" + ok_tail, "robot.start[1]: expected a number");
  expect_error("map: m.yaml\nrobot: {start: [0, 0], speed: 0}\n" + ok_tail, "robot.speed: expected a positive number");
  expect_error("map: m.yaml\nrobot: {start: [0, 0], radius: -1}\n" + ok_tail, "robot.radius");
  expect_error("map: m.yaml\nrobot: {start: [0, 0], colour: red}\n" + ok_tail, "robot.colour: unknown field");
  expect_error(head + "roadmap: {strategy: spiral}\n" + ok_tail, "roadmap.strategy: expected one of expansion, batch");
  expect_error(head + "roadmap: {nodes: 0}\n" + ok_tail, "roadmap.nodes: expected at least 1");
  expect_error(head + "roadmap: {nodes: -5}\n" + ok_tail, "roadmap.nodes");
  expect_error(head + "task: {groups: [{activities: [a]}]}\n", "activities: missing");
  expect_error(head + "activities: [{name: x}]\ntask: {groups: [{activities: [a]}]}\n",
               "activities[0].plugin: missing");
  expect_error(head + "activities: [{plugin: ring}]\n", "task: missing");
  expect_error(head + "activities: [{plugin: ring}]\ntask: {groups: []}\n", "task.groups: expected a non-empty list");
  expect_error(head + "activities: [{plugin: ring}]\ntask: {groups: [{activities: [a], at_least: 2}]}\n",
               "task.groups[0].at_least: is 2 but the group lists only 1");
  expect_error(head + "activities: [{plugin: ring}]\ntask: {groups: [{activities: [a]}], precedence: [[a]]}\n",
               "task.precedence[0]: expected [before, after]");
  expect_error(head + ok_tail + "sampler: {suppression: 2}\n", "sampler.suppression: expected a factor in [0, 1]");
  expect_error(head + ok_tail + "anytime: {call_limit: -1}\n", "anytime.call_limit: expected a positive number");
  expect_error(head + ok_tail + "anytime: {initial_size: 0}\n", "anytime.initial_size: expected at least 1");
  expect_error(head + ok_tail + "planner: {external: popf}\n", "planner.command: missing");
  expect_error(head + ok_tail + "planner: {external: sgplan, command: x}\n", "planner.external: expected one of");
  expect_error("robot: {start: [0, 0]}\n" + ok_tail, "map: missing");
  expect_error(head + ok_tail + "colour: red\n", "colour: unknown field");
  expect_error("[1, 2", "invalid YAML");
  expect_error(head + "activities: [{plugin: ring, pddl_action: 'bad action'}]\ntask: {groups: [{activities: [a]}]}\n",
               "activities[0].pddl_action: expected a PDDL name");
}

TEST(ConvertRobis, TurnsReferenceProblemsIntoScenarios) {
  TAWS_REQUIRE_DATASET();
  const auto dir = test::robis_dir();
  test::TempDir out;
  struct Case {
    std::string objects, problem;
    std::size_t members, at_least;
  };
  for (const Case& c : std::vector<Case>{{"simple_house_01doughnuts_variant00.yaml",
                                          "problem_1goal_simple_house_01doughnuts_variant00.yaml.pddl", 1, 1},
                                         {"simple_house_03doughnuts_variant04.yaml",
                                          "problem_1goal_simple_house_03doughnuts_variant04.yaml.pddl", 3, 3},
                                         {"simple_house_05doughnuts_variant00.yaml",
                                          "problem_1goal_simple_house_05doughnuts_variant00.yaml.pddl", 1, 1},
                                         {"simple_house_40doughnuts_variant09.yaml",
                                          "problem_1goal_simple_house_40doughnuts_variant09.yaml.pddl", 10, 10}}) {
    RobisInputs in;
    in.map = dir / "maps" / "simple_house.yaml";
    in.objects = dir / "object_config" / c.objects;
    in.problem = dir / "pddl_problems" / c.problem;
    in.prefs = dir / "prefs" / "prefs_doors.yaml";
    const std::string text = convert_robis(in, out.path());
    const Scenario s = parse_scenario(text, out / "s.yaml");
    ASSERT_EQ(s.run.task.groups.size(), 1u) << c.problem;
    EXPECT_EQ(s.run.task.groups[0].name, "order_0");
    EXPECT_EQ(s.run.task.groups[0].activities.size(), c.members) << c.problem;
    EXPECT_EQ(*s.run.task.groups[0].at_least, c.at_least) << c.problem;
    EXPECT_EQ(s.run.activities[0].plugin, "ring");
    EXPECT_EQ(s.run.activities[0].pddl_action, "inspect_doughnut");
    ASSERT_EQ(s.run.preferences.size(), 1u);
    EXPECT_EQ(s.run.preferences[0].plugin, "zone");
    EXPECT_TRUE(std::filesystem::exists(s.run.map)) << s.run.map;
    EXPECT_EQ(s.run.robot.start, (std::vector<double>{6.61, 5.41}));
  }
}

TEST(ConvertRobis, RefusesInconsistentInputs) {
  TAWS_REQUIRE_DATASET();
  const auto dir = test::robis_dir();
  test::TempDir tmp;
  RobisInputs in;
  in.map = dir / "maps" / "simple_house.yaml";
  // Objects of a 1-doughnut problem with the problem of a 5-doughnut one.
  in.objects = dir / "object_config" / "simple_house_01doughnuts_variant00.yaml";
  in.problem = dir / "pddl_problems" / "problem_1goal_simple_house_05doughnuts_variant00.yaml.pddl";
  try {
    convert_robis(in, tmp.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not in"), std::string::npos) << e.what();
  }
  test::write_text(tmp / "goal.pddl",
                   "(define (problem t) (:domain d) (:init (part_of dougnut_1 order_0)) (:goal (visited wp1)))");
  in.objects = dir / "object_config" / "simple_house_01doughnuts_variant00.yaml";
  in.problem = tmp / "goal.pddl";
  try {
    convert_robis(in, tmp.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported goal"), std::string::npos) << e.what();
  }
}

TEST(TaskResolution, AnActivityListedTwiceInOneGroupNamesTheGroupAndTheActivity) {
  const std::vector<ActivityName> acts = {{"output", "C-BS.output", "C-BS output", 1.0},
                                          {"input", "C-DS.input", "C-DS input", 1.0}};
  for (const std::vector<std::string>& listed :
       {std::vector<std::string>{"C-BS.output", "C-BS.output"}, std::vector<std::string>{"C-BS.output", "output"}}) {
    TaskSpec spec;
    spec.groups.push_back({"delivery", listed, std::nullopt});
    try {
      resolve_task(spec, acts, "s.yaml");
      FAIL() << "a repeated activity was accepted";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("s.yaml: task.groups[0].activities: activity '"), std::string::npos) << m;
      EXPECT_NE(m.find("is listed twice in group 'delivery'"), std::string::npos) << m;
    }
  }
  // Across groups it is still the disjointness error, naming the other group.
  TaskSpec spec;
  spec.groups.push_back({"a", {"C-BS.output"}, std::nullopt});
  spec.groups.push_back({"b", {"C-BS.output"}, std::nullopt});
  try {
    resolve_task(spec, acts, "s.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("already belongs to group 'a'"), std::string::npos) << e.what();
  }
}

TEST(ConvertRobis, ARepeatedPartOfFactIsIgnored) {
  const RobisObjects objects = parse_robis_objects(
      "doughnuts:\n  - {name: dougnut_1, x: 1, y: 1}\n  - {name: dougnut_2, x: 2, y: 1}\n", "objects.yaml");
  const PddlProblem problem = parse_pddl_problem(
      "(define (problem t) (:domain d) (:objects order_0 - order)"
      " (:init (part_of dougnut_1 order_0) (part_of dougnut_1 order_0) (part_of dougnut_2 order_0))"
      " (:goal (>= (order_complete order_0) 2)))",
      "problem.pddl");
  const std::vector<RobisGroup> groups = robis_task_groups(problem, "problem.pddl", objects, "objects.yaml");
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].activities, (std::vector<std::string>{"dougnut_1", "dougnut_2"}));
  EXPECT_EQ(groups[0].at_least, 2u);
}

TEST(ScenarioFile, ADuplicateKeyIsRefusedNotFirstWins) {
  for (const std::string& text : {std::string("map: a.yaml\nrobot: {start: [1, 1]}\nmap: b.yaml\n"),
                                  std::string("map: a.yaml\nrobot: {start: [1, 1], start: [2, 2]}\n")}) {
    try {
      parse_scenario(text, "dup.yaml");
      FAIL() << text;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("dup.yaml: invalid YAML: duplicate key '"), std::string::npos) << m;
    }
  }
}

TEST(TaskResolution, PrecedenceIsValidatedUpFront) {
  const std::vector<ActivityName> acts = {
      {"a", "m:a", "a", 1.0}, {"b", "m:b", "b", 1.0}, {"c", "m:c", "c", 1.0}, {"x", "m:x", "x", 1.0}};
  struct Case {
    std::vector<std::pair<std::string, std::string>> pairs;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{{"a", "a"}}, "task.precedence[0]: activity 'a' cannot precede itself"},
      {{{"a", "b"}, {"b", "c"}, {"c", "a"}}, "task.precedence: the pairs form a cycle through activity 'm:"},
      {{{"a", "x"}}, "task.precedence[0]: activity 'x' is in no task group"},
  };
  for (const Case& c : cases) {
    TaskSpec spec;
    spec.groups.push_back({"g", {"a", "b", "c"}, std::nullopt});
    spec.precedence = c.pairs;
    try {
      resolve_task(spec, acts, "s.yaml");
      FAIL() << c.needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
    }
  }
  // A predecessor outside the groups is fine: it joins the task.
  TaskSpec spec;
  spec.groups.push_back({"g", {"a"}, std::nullopt});
  spec.precedence = {{"x", "a"}};
  EXPECT_EQ(resolve_task(spec, acts, "s.yaml").relevant.size(), 2u);
}

}  // namespace
}  // namespace taws
