// taws export-pddl, taws validate and taws plan --planner end to end.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pddl/TestModels.h"
#include "taws/core/AtomicFile.h"
#include "taws/map/MapIO.h"
#include "taws/pddl/PddlDomain.h"
#include "taws/pddl/PddlExport.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/pddl/PlanParser.h"
#include "taws/planners/EmbeddedPlanner.h"

namespace taws {
namespace {

using test::run_command;
using test::TempDir;

std::string taws() {
  return test::taws_program().string();
}

class PddlCli : public ::testing::Test {
 protected:
  void SetUp() override {
    save_ros_map(
        test::make_grid(200, 120, 0.05, {{0, 0, 200, 2}, {0, 118, 200, 120}, {0, 0, 2, 120}, {198, 0, 200, 120}}),
        dir_ / "room.yaml");
    test::write_text(dir_ / "wp.yaml",
                     "wp0: [1.0, 1.0, 0.0]\nwp1: [3.0, 1.7, 0.0]\nwp2: [7.0, 3.3, "
                     "1.2]\nwaypoint_frameid: map\n");
  }
  std::filesystem::path scenario(const std::string& extra) const {
    test::write_text(dir_ / "s.yaml",
                     "map: room.yaml\nrobot: {start: [1.0, 1.0]}\n"
                     "roadmap: {strategy: batch, nodes: 600, k: 10, seed: 3}\n"
                     "activities:\n  - plugin: ring\n    name: d\n    pddl_action: inspect_doughnut\n"
                     "    options:\n      line_of_sight: false\n"
                     "      instances: [{name: dougnut_1, x: 3, y: 3}, {name: dougnut_2, x: 7, y: 2},"
                     " {name: dougnut_3, x: 8, y: 4.5}]\n"
                     "task: {groups: [{name: order_0, activities: [dougnut_1, dougnut_2]}]}\n"
                     "sampler: {separation_radius: 0.0}\n"
                     "anytime: {time_limit: 5}\n" +
                         extra);
    return dir_ / "s.yaml";
  }
  test::TempDir dir_;
};

TEST_F(PddlCli, ExportWritesAFolderThatReadsBackAsTheSameTask) {
  const auto out = dir_ / "export";
  const auto r =
      run_command(taws() + " export-pddl " + scenario("").string() + " --waypoints 6 --seed 4 -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "written");
  EXPECT_EQ(j["waypoints"], 7);
  EXPECT_EQ(j["activities"], 2);
  for (const char* f : {"domain.pddl", "problem.pddl", "domain_classical.pddl", "problem_classical.pddl",
                        "domain_numeric.pddl", "problem_numeric.pddl", "waypoints.yaml", "model.json"}) {
    ASSERT_TRUE(std::filesystem::exists(out / f)) << f;
    EXPECT_EQ(j["files"][f].get<std::uintmax_t>(), std::filesystem::file_size(out / f)) << f;
  }
  const LoadedTask exact = load_task_export(out);
  const LoadedTask pddl = load_task_export(out, out / "domain.pddl", out / "problem.pddl");
  EXPECT_EQ(pddl.model.travel, exact.model.travel);  // roadmap shortest-path times, exactly
  EXPECT_EQ(pddl.model.waypoint_count(), 7u);
  EXPECT_EQ(pddl.names.robot, "kenny");
  EXPECT_EQ(pddl.names.actions[0].action, "inspect_doughnut");
  const WaypointFile w = load_waypoint_file(out / "waypoints.yaml");
  ASSERT_EQ(w.waypoints.size(), 7u);
  EXPECT_EQ(w.waypoints[0].pose, (std::vector<double>{1.0, 1.0, 0.0}));  // wp0 is the robot's start
  // The reference domain reads our problem too.
  if (!test::robis_dir().empty()) {
    const LoadedTask ref =
        load_task_export(out, test::robis_dir() / "domain_turtlebot_demo.pddl", out / "problem.pddl");
    EXPECT_EQ(ref.model.enabled, exact.model.enabled);
  }
}

TEST_F(PddlCli, ExportHoldsTheFixedWaypointsOfTheScenariosWaypointFile) {
  const auto out = dir_ / "export";
  const auto r = run_command(taws() + " export-pddl " + scenario("waypoints: {file: wp.yaml, mode: force}\n").string() +
                             " --waypoints 3 --seed 2 -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["fixed_waypoints"], 2);
  const WaypointFile w = load_waypoint_file(out / "waypoints.yaml");
  const LoadedTask task = load_task_export(out);
  ASSERT_EQ(w.waypoints.size(), task.model.waypoint_count());
  EXPECT_GE(w.waypoints.size(), 4u);  // the start, at least one drawn, both fixed
  EXPECT_LE(w.waypoints.size(), 6u);
  // Both fixed waypoints are in the sample, where the file puts them, with the file's heading.
  for (const std::vector<double>& pose : {std::vector<double>{3.0, 1.7, 0.0}, std::vector<double>{7.0, 3.3, 1.2}}) {
    std::size_t found = 0;
    for (const RosWaypoint& p : w.waypoints) found += p.pose == pose;
    EXPECT_EQ(found, 1u) << pose[0] << ", " << pose[1];
  }
  // And in the PDDL: doughnut 1 (3, 3) is within reach of the fixed waypoint (3, 1.7).
  const std::string problem = read_file(out / "problem.pddl");
  for (std::size_t i = 0; i < w.waypoints.size(); ++i) {
    if (w.waypoints[i].pose != std::vector<double>{3.0, 1.7, 0.0}) continue;
    EXPECT_NE(problem.find("(doughnut_visible_from " + w.waypoints[i].name + " dougnut_1)"), std::string::npos)
        << problem;
  }
}

TEST_F(PddlCli, ValidateChecksPlansFromAnyPlannerAgainstTheExport) {
  const auto out = dir_ / "export";
  ASSERT_EQ(run_command(taws() + " export-pddl " + scenario("").string() + " --waypoints 8 -o " + out.string()).status,
            0);
  const LoadedTask task = load_task_export(out);
  const PlannerResult best = EmbeddedPlanner().solve(task.model, StopToken::after(10));
  ASSERT_EQ(best.status, PlanStatus::solved) << best.message;
  // POPF-style console output with progress lines.
  test::write_text(dir_ / "popf.out", "Resorting to best-first search\n;;;; Solution Found\n; Time 0.01\n" +
                                          write_timed_plan(best.plan, task.names));
  auto r = run_command(taws() + " validate " + out.string() + " --plan " + (dir_ / "popf.out").string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_NEAR(j["duration"].get<double>(), best.plan.duration, 1e-6);
  // A sas_plan.
  std::string sas;
  for (const PlanStep& s : best.plan.steps)
    sas += s.kind == PlanStep::Kind::go
               ? "(goto_waypoint kenny " + task.names.waypoints[s.from] + " " + task.names.waypoints[s.to] + ")\n"
               : "(inspect_doughnut kenny " + task.names.waypoints[s.to] + " " + task.names.objects[s.activity] +
                     " order_0)\n";
  test::write_text(dir_ / "sas_plan", sas + "; cost = 1 (general cost)\n");
  r = run_command(taws() + " validate " + out.string() + " --plan " + (dir_ / "sas_plan").string());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  // A broken one: the last inspection missing.
  std::string broken = write_timed_plan(best.plan, task.names);
  broken = broken.substr(0, broken.rfind('\n', broken.size() - 2) + 1);
  test::write_text(dir_ / "broken.plan", broken);
  r = run_command(taws() + " validate " + out.string() + " --plan " + (dir_ / "broken.plan").string());
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_NE(j["reason"].get<std::string>().find("goal not reached"), std::string::npos) << r.out;
  // No plan at all: bad input, one line.
  test::write_text(dir_ / "none.out", "Constructing lookup tables\n;; Problem unsolvable!\n");
  r = run_command(taws() + " validate " + out.string() + " --plan " + (dir_ / "none.out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the planner said: ;; Problem unsolvable!"), std::string::npos) << r.err;
}

TEST_F(PddlCli, ValidateReadsRecordedProblemsWithTheReferenceDomain) {
  TAWS_REQUIRE_PLANNER_OUTPUTS();
  const auto popf = test::planner_outputs_dir() / "popf";
  const auto r = run_command(taws() + " validate " + popf.string() + " --domain " +
                             (test::robis_dir() / "domain_turtlebot_demo.pddl").string() + " --problem " +
                             (popf / "house08v02_small.problem.pddl").string() + " --plan " +
                             (popf / "house08v02_small.stdout").string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["valid"].get<bool>());
}

TEST_F(PddlCli, PlanRunsAnExternalPlannerFromTheCommandLineOrTheScenario) {
  // Fixed waypoints only: the model is known, so a stand-in "POPF" can print its plan.
  const std::string only = "waypoints: {file: wp.yaml, mode: only}\n";
  const auto out = dir_ / "export";
  ASSERT_EQ(run_command(taws() + " export-pddl " + scenario(only).string() + " -o " + out.string()).status, 0);
  const LoadedTask task = load_task_export(out);
  ASSERT_EQ(task.model.waypoint_count(), 3u);
  const PlannerResult best = EmbeddedPlanner().solve(task.model, StopToken::after(10));
  ASSERT_EQ(best.status, PlanStatus::solved) << best.message;
  test::write_text(dir_ / "plan.txt", write_timed_plan(best.plan, task.names));
  test::write_script(dir_ / "popf.sh", "echo ';;;; Solution Found'\ncat " + (dir_ / "plan.txt").string() + "\n");

  auto r = run_command(taws() + " plan " + scenario(only).string() + " --planner popf --planner-command " +
                       (dir_ / "popf.sh").string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_NEAR(j["duration"].get<double>(), best.plan.duration, 1e-6);

  // The same from the scenario's planner section (a path relative to the scenario).
  r = run_command(taws() + " plan " + scenario(only + "planner: {external: popf, command: ./popf.sh}\n").string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "solved");

  // --planner embedded overrides the scenario.
  r = run_command(taws() + " plan " + scenario(only + "planner: {external: popf, command: ./nowhere}\n").string() +
                  " --planner embedded");
  EXPECT_EQ(r.status, 0) << r.out << r.err;

  // A planner that finds nothing; one that fails.
  test::write_script(dir_ / "none.sh", "echo ';; Problem unsolvable!'\nexit 1\n");
  r = run_command(taws() + " plan " + scenario(only).string() + " --planner popf --planner-command " +
                  (dir_ / "none.sh").string());
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "unsolvable");
  test::write_script(dir_ / "bad.sh", "echo 'segmentation fault' >&2\nexit 139\n");
  r = run_command(taws() + " plan " + scenario(only).string() + " --planner popf --planner-command " +
                  (dir_ / "bad.sh").string());
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("segmentation fault"), std::string::npos) << r.err;
  r = run_command(taws() + " plan " + scenario("").string() + " --planner ff");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--planner: expected embedded, popf"), std::string::npos) << r.err;
  r = run_command(taws() + " plan " + scenario("").string() + " --planner popf");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("planner.command"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace taws
