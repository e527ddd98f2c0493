// PDDL export: what is written parses back with the engine's own reader into
// the same task; the reference domain reads; an exported folder validates plans.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pddl/TestModels.h"
#include "taws/core/Error.h"
#include "taws/pddl/PddlDomain.h"
#include "taws/pddl/PddlExport.h"
#include "taws/pddl/PddlModel.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/pddl/PlanParser.h"
#include "taws/planners/EmbeddedPlanner.h"

namespace taws {
namespace {

using test::TempDir;

PddlTask read_back(const PddlText& text, const std::string& what) {
  return model_from_pddl(parse_pddl_domain(text.domain, what + " domain"),
                         parse_pddl_problem(text.problem, what + " problem"), what);
}

// The model as PDDL keeps it: waypoints where the robot may not stop enable nothing.
std::vector<std::vector<ActivityId>> doable(const TaskModel& m) {
  std::vector<std::vector<ActivityId>> out = m.enabled;
  for (std::size_t w = 0; w < out.size(); ++w)
    if (!m.may_dwell[w]) out[w].clear();
  return out;
}

void expect_same_task(const TaskModel& want, const PddlNames& names, const PddlTask& got, double time_tolerance,
                      const std::string& what) {
  SCOPED_TRACE(what);
  const TaskModel& m = got.model;
  ASSERT_EQ(m.waypoint_count(), want.waypoint_count());
  ASSERT_EQ(m.activities.size(), want.activities.size());
  EXPECT_EQ(got.names.waypoints, names.waypoints);
  EXPECT_EQ(got.names.robot, names.robot);
  for (std::size_t i = 0; i < want.travel.size(); ++i) {
    if (std::isinf(want.travel[i])) {
      EXPECT_TRUE(std::isinf(m.travel[i])) << "travel entry " << i;
    } else if (time_tolerance == 0.0) {
      EXPECT_EQ(m.travel[i], want.travel[i]) << "travel entry " << i;  // shortest text: exact
    } else {
      EXPECT_NEAR(m.travel[i], want.travel[i], time_tolerance) << "travel entry " << i;
    }
  }
  for (std::size_t a = 0; a < want.activities.size(); ++a) {
    EXPECT_EQ(m.activities[a].id, names.objects[a]);
    EXPECT_NEAR(m.activities[a].duration, want.activities[a].duration, time_tolerance + 1e-12);
    EXPECT_EQ(got.names.actions[got.names.action_of[a]].action, names.actions[names.action_of[a]].action);
  }
  EXPECT_EQ(m.enabled, doable(want));
  ASSERT_EQ(m.goal.size(), want.goal.size());
  for (std::size_t g = 0; g < want.goal.size(); ++g) {
    EXPECT_EQ(m.goal[g].name, names.groups[g]);
    EXPECT_EQ(m.goal[g].at_least, want.goal[g].at_least);
    auto a = m.goal[g].activities, b = want.goal[g].activities;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << "group " << g;
  }
  ASSERT_EQ(m.precedence.size(), want.precedence.size());
  for (std::size_t p = 0; p < want.precedence.size(); ++p) {
    EXPECT_EQ(m.precedence[p].before, want.precedence[p].before);
    EXPECT_EQ(m.precedence[p].after, want.precedence[p].after);
  }
}

TEST(PddlExport, TheReferenceTaskClassWritesTheReferenceNames) {
  const TaskModel m = test::doughnut_model();
  const PddlNames names = make_pddl_names(m, test::doughnut_vocabulary());
  const PddlText t = write_pddl(m, names, PddlFlavour::temporal);
  for (const char* needle : {"(define (domain turtlebot_demo)", "(:durative-action goto_waypoint",
                             ":duration (= ?duration (distance ?from ?to))", "(:durative-action inspect_doughnut",
                             "(doughnut_visible_from ?from - waypoint ?e - doughnut)", "(not_inspected ?p)",
                             "(increase (order_complete ?o) 1)", ":duration (= ?duration 5)"})
    EXPECT_NE(t.domain.find(needle), std::string::npos) << needle << "\n" << t.domain;
  // No precedence and every pair reachable: nothing beyond the reference vocabulary.
  EXPECT_EQ(t.domain.find("forall"), std::string::npos);
  EXPECT_EQ(t.domain.find("reachable"), std::string::npos);
  for (const char* needle :
       {"wp0 wp1 wp2 wp3 wp4 - waypoint", "kenny - robot", "dougnut_1 dougnut_2 dougnut_3 - doughnut",
        "(robot_at kenny wp0)", "(doughnut_visible_from wp3 dougnut_1)", "(part_of dougnut_2 order_0)",
        "(= (order_complete order_0) 0)", "(= (distance wp0 wp1) 1.5811388)",
        "(:goal (and (>= (order_complete order_0) 2)))"})
    EXPECT_NE(t.problem.find(needle), std::string::npos) << needle << "\n" << t.problem;
  // Every ordered pair once, the diagonal never.
  std::size_t distances = 0;
  for (std::size_t pos = 0; (pos = t.problem.find("(distance ", pos)) != std::string::npos; ++pos) ++distances;
  EXPECT_EQ(distances, 5u * 4u);
  EXPECT_EQ(t.problem.find("(distance wp2 wp2)"), std::string::npos);
}

TEST(PddlExport, EveryFlavourRoundTripsThroughTheEnginesReader) {
  for (const auto& [model, vocabulary, label] :
       {std::tuple{test::doughnut_model(), test::doughnut_vocabulary(), std::string("doughnuts")},
        std::tuple{test::mixed_model(), test::mixed_vocabulary(), std::string("mixed")}}) {
    const PddlNames names = make_pddl_names(model, vocabulary);
    for (PddlFlavour f : {PddlFlavour::temporal, PddlFlavour::classical, PddlFlavour::numeric}) {
      const std::string what = label + " " + to_string(f);
      const PddlText text = write_pddl(model, names, f);
      // Classical costs are whole centiseconds.
      const double tolerance = f == PddlFlavour::classical ? 0.5 / kClassicalCostScale + 1e-6 : 0.0;
      expect_same_task(model, names, read_back(text, what), tolerance, what);
    }
  }
}

TEST(PddlExport, MixedTemplatesGetASupertypeDurationsPrecedenceAndReachability) {
  const TaskModel m = test::mixed_model();
  const PddlNames names = make_pddl_names(m, test::mixed_vocabulary());
  EXPECT_EQ(names.robot, "robbie");
  EXPECT_EQ(names.objects,
            (std::vector<std::string>{"c-bs_output", "c-cs1_input", "dougnut_1", "dougnut_2", "activity_3rd"}));
  EXPECT_EQ(names.ungrouped, "ungrouped");
  ASSERT_EQ(names.actions.size(), 2u);
  EXPECT_EQ(names.actions[0].type, "machine");
  EXPECT_FALSE(names.actions[0].constant_duration);
  const PddlText t = write_pddl(m, names, PddlFlavour::temporal);
  for (const char* needle : {"machine - activity", "doughnut - activity", "(before ?b ?a - activity)",
                             "(forall (?b - activity) (imply (before ?b ?p) (done ?b)))",
                             "(at start (reachable ?from ?to))", ":duration (= ?duration (use_machine_duration ?p))"})
    EXPECT_NE(t.domain.find(needle), std::string::npos) << needle << "\n" << t.domain;
  for (const char* needle : {"(before activity_3rd c-bs_output)", "(= (use_machine_duration c-cs1_input) 12.5)",
                             "(part_of activity_3rd ungrouped)", "(reachable wp0 wp1)"})
    EXPECT_NE(t.problem.find(needle), std::string::npos) << needle << "\n" << t.problem;
  EXPECT_EQ(t.problem.find("(distance wp4 wp5)"),
            std::string::npos);  // unreachable: no fluent, no reachable fact
  // Forbidden waypoint 5: no availability facts there.
  EXPECT_EQ(t.problem.find("_at wp5 "), std::string::npos) << t.problem;
  EXPECT_EQ(t.problem.find("_visible_from wp5 "), std::string::npos) << t.problem;
  // Classical: "1 of 2" becomes counter objects, "2 of 2" plain goals.
  const PddlText c = write_pddl(m, names, PddlFlavour::classical);
  for (const char* needle :
       {"(order_count inspection n1)", "(done c-bs_output)", "(count_step inspection n0 n1)",
        "(count_step inspection n1 n1)", "(:metric minimize (total-cost))", "(= (distance wp0 wp1) 200)"})
    EXPECT_NE(c.problem.find(needle), std::string::npos) << needle << "\n" << c.problem;
  EXPECT_NE(c.domain.find("(increase (total-cost) (use_machine_duration ?p))"), std::string::npos) << c.domain;
}

TEST(PddlExport, BadVocabulariesAreRefusedWithTheirName) {
  const TaskModel m = test::doughnut_model();
  PddlVocabulary v = test::doughnut_vocabulary();
  v.actions[1] = "goto_waypoint";
  EXPECT_THROW(make_pddl_names(m, v), Error);
  v.actions.assign(5, "inspect_doughnut");
  try {
    make_pddl_names(m, v);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("5 activity actions"), std::string::npos) << e.what();
  }
  EXPECT_EQ(pddl_name("C-BS.output", "a"), "c-bs_output");
  EXPECT_EQ(pddl_name("3", "activity"), "activity_3");
  EXPECT_EQ(pddl_name("and", "x"), "and_x");
  EXPECT_EQ(pddl_number(1.5f), "1.5");
  EXPECT_EQ(pddl_number(1e-7), "0.0000001");
}

TEST(PddlDomain, ReadsTheReferenceDomainAndItsClassicalForm) {
  TAWS_REQUIRE_DATASET();
  const PddlDomain d = load_pddl_domain((test::robis_dir() / "domain_turtlebot_demo.pddl").string());
  EXPECT_EQ(d.name, "turtlebot_demo");
  EXPECT_TRUE(d.has_requirement(":durative-actions"));
  ASSERT_EQ(d.actions.size(), 2u);
  const PddlAction* inspect = d.action("inspect_doughnut");
  ASSERT_NE(inspect, nullptr);
  EXPECT_TRUE(inspect->durative);
  EXPECT_EQ(inspect->parameters.size(), 4u);
  EXPECT_EQ(inspect->parameters[2].type, "doughnut");
  EXPECT_EQ(to_string(*inspect->duration), "(= ?duration 5)");
  EXPECT_NE(d.predicate("doughnut_visible_from"), nullptr);
  EXPECT_NE(d.function("order_complete"), nullptr);
  if (std::filesystem::exists(test::planner_outputs_dir())) {
    const PddlDomain c =
        load_pddl_domain((test::planner_outputs_dir() / "domain_turtlebot_demo_classical.pddl").string());
    EXPECT_FALSE(c.action("goto_waypoint")->durative);
    EXPECT_NE(c.function("total-cost"), nullptr);
  }
}

TEST(PddlDomain, RefusesWhatItCannotRead) {
  for (const auto& [text, needle] :
       {std::pair{std::string("(define (problem p))"), std::string("not a PDDL domain")},
        std::pair{std::string("(define (domain d) (:process p))"), std::string("not supported")},
        std::pair{std::string("(define (domain d) (:durative-action a :parameters ()))"), std::string("no :duration")},
        std::pair{std::string("(define (domain d) (:action a :parameters (x)))"),
                  std::string("expected a variable")}}) {
    try {
      parse_pddl_domain(text, "bad.pddl");
      FAIL() << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.pddl"), std::string::npos) << e.what();
    }
  }
}

TEST(PddlExport, OurProblemsAlsoReadWithTheReferenceDomain) {
  TAWS_REQUIRE_DATASET();
  const TaskModel m = test::doughnut_model();
  const PddlNames names = make_pddl_names(m, test::doughnut_vocabulary());
  const PddlText t = write_pddl(m, names, PddlFlavour::temporal);
  const PddlTask got = model_from_pddl(load_pddl_domain((test::robis_dir() / "domain_turtlebot_demo.pddl").string()),
                                       parse_pddl_problem(t.problem, "problem"), "reference + ours");
  expect_same_task(m, names, got, 0.0, "reference domain");
}

TEST(PddlExport, AFolderHoldsEveryFlavourAndTheExactModel) {
  TempDir dir;
  TaskExport task;
  task.model = test::mixed_model();
  task.vocabulary = test::mixed_vocabulary();
  for (std::size_t i = 0; i < task.model.waypoint_count(); ++i)
    task.waypoints.waypoints.push_back({"wp" + std::to_string(i), {double(i), 1.0, 0.0}});
  const auto files = write_task_export(dir.path(), task);
  std::vector<std::string> names;
  for (const auto& [n, bytes] : files) {
    names.push_back(n);
    EXPECT_EQ(std::filesystem::file_size(dir / n), bytes) << n;
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"domain.pddl", "problem.pddl", "domain_classical.pddl", "problem_classical.pddl",
                                      "domain_numeric.pddl", "problem_numeric.pddl", "waypoints.yaml", "model.json"}));
  // model.json: the same numbers exactly, penalties and forbidden waypoints included.
  const LoadedTask exact = load_task_export(dir.path());
  EXPECT_EQ(exact.model.travel.size(), task.model.travel.size());
  for (std::size_t i = 0; i < task.model.travel.size(); ++i)
    EXPECT_TRUE(exact.model.travel[i] == task.model.travel[i] ||
                (std::isinf(exact.model.travel[i]) && std::isinf(task.model.travel[i])));
  EXPECT_EQ(exact.model.may_dwell, task.model.may_dwell);
  EXPECT_EQ(exact.model.penalty_rate, task.model.penalty_rate);
  EXPECT_EQ(exact.names.objects, make_pddl_names(task.model, task.vocabulary).objects);
  // The PDDL alone gives the same task (less the preference data PDDL does not carry).
  const LoadedTask pddl = load_task_export(dir.path(), dir / "domain.pddl", dir / "problem.pddl");
  expect_same_task(task.model, exact.names, {pddl.model, pddl.names}, 0.0, "folder PDDL");
  EXPECT_EQ(load_waypoint_file(dir / "waypoints.yaml").waypoints.size(), 6u);
}

TEST(PddlExport, EmbeddedPlansPassTheValidatorAsPrintedPlans) {
  for (const auto& [model, vocabulary] : {std::pair{test::doughnut_model(), test::doughnut_vocabulary()},
                                          std::pair{test::mixed_model(), test::mixed_vocabulary()}}) {
    PlannerResult r = EmbeddedPlanner().solve(model, StopToken::after(10));
    ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
    EXPECT_TRUE(validate_plan(model, r.plan).valid) << validate_plan(model, r.plan).reason;
    const PddlNames names = make_pddl_names(model, vocabulary);
    const std::string text = write_timed_plan(r.plan, names);
    const PlannerOutput out = parse_planner_output(text);
    ASSERT_EQ(out.plans.size(), 1u) << text;
    const ExternalPlanCheck check = check_external_plan(out.plans[0].actions, model, names, true);
    ASSERT_TRUE(check.valid) << check.reason << "\n" << text;
    EXPECT_NEAR(check.plan.duration, r.plan.duration, 1e-6);
    EXPECT_NEAR(check.plan.penalty, r.plan.penalty, 1e-9);
  }
}

}  // namespace
}  // namespace taws
