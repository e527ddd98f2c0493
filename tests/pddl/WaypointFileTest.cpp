// ROSPlan waypoint files: both forms read, write and read back the same;
// fixed waypoints from one join the roadmap and every sample, also when a
// separate planner process solves the samples.
#include <gtest/gtest.h>

#include "pddl/TestModels.h"
#include "taws/anytime/AnytimeLoop.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/map/MapIO.h"
#include "taws/pddl/PddlExport.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/pddl/WaypointFile.h"
#include "taws/pipeline/Workspace.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/planners/ExternalPlanner.h"
#include "taws/scenario/Scenario.h"
#include "taws/task/PlanValidator.h"

namespace taws {
namespace {

bool same(const WaypointFile& a, const WaypointFile& b) {
  if (a.frame_id != b.frame_id || a.waypoints.size() != b.waypoints.size()) return false;
  for (std::size_t i = 0; i < a.waypoints.size(); ++i)
    if (a.waypoints[i].name != b.waypoints[i].name || a.waypoints[i].pose != b.waypoints[i].pose) return false;
  return true;
}

TEST(WaypointFile, ReadsBothFormsAndRoundTrips) {
  const WaypointFile y = parse_waypoint_file(
      "wp0: [6.61, 5.41, 0.0]\nwp1: [7.178, 3.726, 1.5707963267948966]\n"
      "waypoint_frameid: odom\n",
      "w.yaml");
  EXPECT_EQ(y.frame_id, "odom");
  ASSERT_EQ(y.waypoints.size(), 2u);
  EXPECT_EQ(y.waypoints[1].name, "wp1");
  EXPECT_EQ(y.waypoints[1].pose, (std::vector<double>{7.178, 3.726, 1.5707963267948966}));
  const WaypointFile t = parse_waypoint_file("# kitchen tour\nwp0 [6.61, 5.41, 0.0]\nkitchen [1,2,3]\n", "w.txt");
  EXPECT_EQ(t.frame_id, "map");
  ASSERT_EQ(t.waypoints.size(), 2u);
  EXPECT_EQ(t.waypoints[1].name, "kitchen");
  for (const WaypointFile& f : {y, t}) {
    for (WaypointFormat form : {WaypointFormat::yaml, WaypointFormat::text}) {
      const std::string text = write_waypoint_file(f, form);
      WaypointFile back = parse_waypoint_file(text, "again");
      if (form == WaypointFormat::text) back.frame_id = f.frame_id;  // the text form has no frame
      EXPECT_TRUE(same(f, back)) << text;
    }
  }
  EXPECT_EQ(write_waypoint_file(t), "wp0: [6.61, 5.41, 0.0]\nkitchen: [1.0, 2.0, 3.0]\nwaypoint_frameid: map\n");
  EXPECT_EQ(write_waypoint_file(t, WaypointFormat::text), "wp0 [6.61, 5.41, 0.0]\nkitchen [1.0, 2.0, 3.0]\n");
}

TEST(WaypointFile, ReadsEveryRecordedWaypointFile) {
  TAWS_REQUIRE_PLANNER_OUTPUTS();
  std::size_t n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::planner_outputs_dir())) {
    if (e.path().filename().string().find(".waypoints.yaml") == std::string::npos) continue;
    const WaypointFile f = load_waypoint_file(e.path());
    EXPECT_EQ(f.frame_id, "map");
    ASSERT_FALSE(f.waypoints.empty());
    EXPECT_EQ(f.waypoints[0].name, "wp0");
    EXPECT_EQ(f.waypoints[0].pose, (std::vector<double>{6.61, 5.41, 0.0}));  // the robot's start
    EXPECT_TRUE(same(f, parse_waypoint_file(write_waypoint_file(f), "again")));
    EXPECT_EQ(write_waypoint_file(f), read_file(e.path())) << e.path();  // byte for byte as ROSPlan wrote it
    ++n;
  }
  EXPECT_EQ(n, 5u);
}

TEST(WaypointFile, BadFilesNameTheWaypoint) {
  for (const auto& [text, needle] :
       {std::pair{std::string("wp0: [1]\n"), std::string("w: wp0: expected [x, y, theta]")},
        std::pair{std::string("wp0: [1, a, 0]\n"), std::string("w: wp0: expected numbers")},
        std::pair{std::string("wp0: [1, 2]\nwp0 : [3, 4]\n"), std::string("w: wp0: waypoint listed twice")},
        std::pair{std::string("wp0 [1, 2]\nwp0 [3, 4]\n"), std::string("wp0: waypoint listed twice")},
        std::pair{std::string("# nothing\n"), std::string("no waypoints")}}) {
    try {
      parse_waypoint_file(text, "w");
      FAIL() << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

// ---- fixed waypoints in a scenario -------------------------------------------

class FixedWaypoints : public ::testing::Test {
 protected:
  void SetUp() override {
    save_ros_map(
        test::make_grid(200, 120, 0.05, {{0, 0, 200, 2}, {0, 118, 200, 120}, {0, 0, 2, 120}, {198, 0, 200, 120}}),
        dir_ / "room.yaml");
  }
  RunOptions scenario(const std::string& waypoints, const std::string& mode) const {
    test::write_text(dir_ / "wp.yaml", waypoints);
    return parse_scenario(
               "map: room.yaml\nrobot: {start: [1.0, 1.0]}\n"
               "roadmap: {strategy: batch, nodes: 600, k: 10, seed: 3}\n"
               "activities:\n  - plugin: ring\n    name: d\n    pddl_action: inspect_doughnut\n    "
               "options:\n"
               "      line_of_sight: false\n"
               "      instances: [{name: a, x: 3, y: 3}, {name: b, x: 7, y: 2}]\n"
               "task: {groups: [{name: all, activities: [a, b]}]}\n"
               "sampler: {separation_radius: 0.0}\n"
               "anytime: {time_limit: 1.5, stop_when_optimal: false, stagnation_calls: 3}\n"
               "waypoints: {file: wp.yaml, mode: " +
                   mode + "}\n",
               dir_ / "s.yaml")
        .run;
  }
  test::TempDir dir_;
};

TEST_F(FixedWaypoints, ForcedWaypointsAreNodesOfTheirOwnInEverySample) {
  // wp0 is the start; wp1 enables doughnut a (1.3 m from it), wp2 enables b.
  Workspace ws(
      scenario("wp0: [1.0, 1.0, 0.0]\nwp1: [3.0, 1.7, 0.0]\nwp2: [7.0, 3.3, 1.2]\nwaypoint_frameid: map\n", "force"));
  ASSERT_EQ(ws.fixed_nodes().size(), 2u);  // the start is never "fixed"
  EXPECT_NEAR(ws.roadmap().coord(ws.fixed_nodes()[0], 0), 3.0, 1e-12);
  EXPECT_NEAR(ws.roadmap().coord(ws.fixed_nodes()[1], 1), 3.3, 1e-12);
  EXPECT_GT(ws.roadmap().degree(ws.fixed_nodes()[0]), 0u);
  EXPECT_FALSE(ws.space().enabled_at(ws.fixed_nodes()[0]).empty());  // scored like any node
  const auto with = ws.space().with_fixed_nodes({ws.roadmap().start(), 5});
  EXPECT_EQ(with, (std::vector<NodeId>{ws.roadmap().start(), 5, ws.fixed_nodes()[0], ws.fixed_nodes()[1]}));
  EmbeddedPlanner planner;
  const AnytimeResult r = run_anytime(ws.space(), planner, ws.options().anytime, ws.options().sampler);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  for (const Solution& s : r.solutions) {
    if (!s.configs.empty()) continue;  // refined off the roadmap: not a sample
    for (NodeId f : ws.fixed_nodes()) EXPECT_NE(std::find(s.nodes.begin(), s.nodes.end(), f), s.nodes.end());
  }
}

TEST_F(FixedWaypoints, ForcedWaypointsReachASeparatePlannerProcessInEverySample) {
  // The anytime loop drives a planner program through the external runner: every sample is
  // exported as PDDL with the fixed waypoints in it, solved in another process, parsed and
  // validated.
  Workspace ws(
      scenario("wp0: [1.0, 1.0, 0.0]\nwp1: [3.0, 1.7, 0.0]\nwp2: [7.0, 3.3, 1.2]\nwaypoint_frameid: map\n", "force"));
  ASSERT_EQ(ws.fixed_nodes().size(), 2u);
  ExternalPlannerOptions eo;
  eo.preset = PlannerPreset::popf;
  eo.command = TAWS_TEST_PDDL_PLANNER;
  eo.vocabulary = ws.pddl_vocabulary();
  eo.keep_dir = dir_ / "kept";
  ExternalPlanner planner(eo);
  AnytimeOptions o = ws.options().anytime;
  o.time_limit = 120;
  o.max_calls = 5;
  o.stagnation_calls = 0;
  o.stop_when_optimal = false;
  const AnytimeResult r = run_anytime(ws.space(), planner, o, ws.options().sampler);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  ASSERT_EQ(r.calls.size(), 5u) << to_string(r.stop_reason);
  for (std::size_t c = 0; c < r.calls.size(); ++c) {
    SCOPED_TRACE("call " + std::to_string(c + 1));
    EXPECT_EQ(r.calls[c].status, PlanStatus::solved);
    // What the planner was given: the draw, the start and both fixed waypoints.
    const auto problem = dir_ / "kept" / ("call-" + std::to_string(c + 1)) / "problem.pddl";
    ASSERT_TRUE(std::filesystem::exists(problem));
    EXPECT_EQ(load_pddl_problem(problem.string()).objects_of_type("waypoint").size(), r.calls[c].waypoints);
  }
  EmbeddedPlanner embedded;
  for (const Solution& s : r.solutions) {
    if (!s.configs.empty()) continue;  // the refined plan: checked in the anytime tests
    for (NodeId f : ws.fixed_nodes()) EXPECT_NE(std::find(s.nodes.begin(), s.nodes.end(), f), s.nodes.end());
    const TaskModel model = ws.space().build_model(s.nodes);
    EXPECT_TRUE(validate_plan(model, s.plan).valid) << validate_plan(model, s.plan).reason;
    // The other process solved the PDDL as exported: the same optimum as in process.
    const PlannerResult direct = embedded.solve(model, StopToken::after(10));
    ASSERT_EQ(direct.status, PlanStatus::solved);
    EXPECT_NEAR(s.plan.duration, direct.plan.duration, 1e-6);
  }
}

TEST_F(FixedWaypoints, OnlyModeMakesOneCallOverTheFixedWaypoints) {
  Workspace ws(scenario("wp1 [3.0, 1.7, 0.0]\nwp2 [7.0, 3.3, 0.0]\n", "only"));
  EXPECT_TRUE(ws.space().fixed_only());
  EmbeddedPlanner planner;
  const AnytimeResult r = run_anytime(ws.space(), planner, ws.options().anytime, ws.options().sampler);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_EQ(r.calls.size(), 1u);
  EXPECT_STREQ(to_string(r.stop_reason), "fixed waypoints");
  EXPECT_EQ(r.best_solution()->nodes,
            (std::vector<NodeId>{ws.roadmap().start(), ws.fixed_nodes()[0], ws.fixed_nodes()[1]}));
}

TEST_F(FixedWaypoints, AWaypointInAWallIsRefusedByName) {
  try {
    Workspace ws(scenario("wp0: [1.0, 1.0, 0.0]\nwp7: [0.02, 3.0, 0.0]\n", "force"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wp.yaml: wp7: lies in an obstacle"), std::string::npos) << e.what();
  }
  try {
    parse_scenario(
        "map: m.yaml\nrobot: {start: [1, 1]}\nactivities: [{plugin: ring}]\ntask: {groups: "
        "[{activities: [a]}]}\n"
        "waypoints: {file: w.yaml, mode: sometimes}\n",
        dir_ / "bad.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("waypoints.mode: expected one of force, only"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace taws
