#include <gtest/gtest.h>

#include "support/TestSupport.h"
#include "taws/core/Error.h"
#include "taws/pddl/PddlProblem.h"

namespace taws {
namespace {

TEST(PddlProblem, ReadsObjectsFactsFluentsAndGoal) {
  const std::string text = R"(; a comment
(define (problem Task)
(:domain turtlebot_demo)
(:objects
    kenny - robot
    wp0 wp1 - waypoint
    order_0 order_1 - order)
(:init
    (robot_at kenny wp0)
    (= (distance wp0 wp1) 2.5)
    (= (order_complete order_0) 0)
    (part_of dougnut_1 order_0)
    (not (inspected dougnut_1)))
(:goal (and (>= (order_complete order_0) 1)))
(:metric minimize (total-time)))
)";
  const PddlProblem p = parse_pddl_problem(text, "t.pddl");
  EXPECT_EQ(p.name, "task");  // PDDL is case-insensitive
  EXPECT_EQ(p.domain, "turtlebot_demo");
  EXPECT_EQ(p.objects_of_type("waypoint"), (std::vector<std::string>{"wp0", "wp1"}));
  ASSERT_EQ(p.facts.size(), 2u);
  EXPECT_EQ(p.facts_of("part_of")[0].args, (std::vector<std::string>{"dougnut_1", "order_0"}));
  ASSERT_EQ(p.fluents.size(), 2u);
  EXPECT_EQ(p.fluents[0].function, "distance");
  EXPECT_DOUBLE_EQ(p.fluents[0].value, 2.5);
  EXPECT_EQ(p.goal.head(), "and");
  EXPECT_TRUE(p.metric.has_value());
}

TEST(PddlProblem, ReadsEveryReferenceProblem) {
  TAWS_REQUIRE_DATASET();
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::robis_dir() / "pddl_problems")) {
    const PddlProblem p = load_pddl_problem(e.path().string());
    EXPECT_EQ(p.domain, "turtlebot_demo") << e.path();
    EXPECT_FALSE(p.facts_of("part_of").empty()) << e.path();
    ++n;
  }
  EXPECT_EQ(n, 990u);
}

void expect_error(const std::string& text, const std::string& needle) {
  try {
    parse_pddl_problem(text, "bad.pddl");
    FAIL() << "expected an error: " << needle;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.pddl"), std::string::npos);
  }
}

TEST(PddlProblem, RefusesMalformedInputWithTheLine) {
  expect_error("(define (problem p) (:domain d) (:goal (x))", "missing ')'");
  expect_error("(define (problem p) (:domain d) (:goal (x))))", "unexpected ')'");
  expect_error("(define (domain d))", "not a PDDL problem");
  expect_error("(define (problem p) (:domain d))", "no (:goal");
  expect_error("(define (problem p) (:domain d) (:init (= (f a) x)) (:goal (y)))", "expected a number");
  expect_error("(define (problem p) (:domain d) (:objects a - ) (:goal (y)))", "'-' without a type");
  expect_error("(define (problem p) (:domain d) (:frob) (:goal (y)))", "unknown problem section");
  expect_error(std::string(300, '(') + std::string(300, ')'), "nested too deeply");
  expect_error("(define (problem p)\n (:domain d)\n \x01)", "line 3");
}

}  // namespace
}  // namespace taws
