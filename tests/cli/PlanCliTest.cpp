#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/TestSupport.h"
#include "taws/core/AtomicFile.h"
#include "taws/version.h"

namespace taws {
namespace {

using test::run_command;
using test::TempDir;

std::string taws() {
  return test::taws_program().string();
}
TEST(Examples, TheBundledFactoryIsWhatTheGeneratorMakes) {
  TempDir dir;
  const auto r =
      run_command(taws() + " generate-map --style factory --size 24x16 --seed 7 -o " + (dir / "factory.yaml").string() +
                  " --scenario " + (dir / "factory-delivery.yaml").string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"factory.yaml", "factory.pgm", "factory.features.yaml", "factory-delivery.yaml"}) {
    EXPECT_EQ(read_file(dir / f), read_file(test::factory_example_dir() / f))
        << f << " differs from the generator's output";
  }
}

TEST(PlanCli, VersionIsTheLibrarysVersion) {
  const auto r = run_command(taws() + " --version");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string("taws ") + TAWS_VERSION + "\n");
}

TEST(PlanCli, PrintScenarioShowsTheResolvedOptionsAndTheyPlanTheSame) {
  TempDir dir;
  for (const char* f : {"factory.yaml", "factory.pgm", "factory.features.yaml"})
    std::filesystem::copy_file(test::factory_example_dir() / f, dir / f);
  // The bundled delivery, stopped after a fixed number of planner calls (not by the clock).
  std::string text = read_file(test::factory_example_dir() / "factory-delivery.yaml");
  text = text.substr(0, text.find("anytime:\n")) +
         "anytime: {call_limit: 120, time_limit: 600, max_calls: 4, stop_when_optimal: false}\n";
  test::write_text(dir / "delivery.yaml", text);
  const auto printed = run_command(taws() + " plan " + (dir / "delivery.yaml").string() + " --seed 4 --print-scenario");
  ASSERT_EQ(printed.status, 0) << printed.err;
  // Overrides and defaults written out.
  EXPECT_NE(printed.out.find("seed: 4"), std::string::npos) << printed.out;
  EXPECT_NE(printed.out.find("stagnation_calls: 200"), std::string::npos) << printed.out;
  EXPECT_NE(printed.out.find("max_calls: 4"), std::string::npos) << printed.out;
  test::write_text(dir / "printed.yaml", printed.out);
  const auto plan = [&](const std::string& scenario, const std::string& out) {
    return run_command(taws() + " plan " + (dir / scenario).string() + " --seed 4 --plan " + (dir / out).string());
  };
  ASSERT_EQ(plan("delivery.yaml", "a.plan").status, 0);
  const auto b = plan("printed.yaml", "b.plan");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_FALSE(read_file(dir / "a.plan").empty());
  EXPECT_EQ(read_file(dir / "a.plan"), read_file(dir / "b.plan"));
}

TEST(PlanCli, SolvesTheBundledExampleAndReportsEveryField) {
  TempDir dir;
  const auto r = run_command(taws() + " plan " + (test::factory_example_dir() / "factory-delivery.yaml").string() +
                             " --json " + (dir / "run.json").string() + " --svg " + (dir / "run.svg").string() +
                             " --plan " + (dir / "run.plan").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  for (const char* key : {"duration", "distance", "penalty", "first_solution_seconds", "best_solution_seconds",
                          "planner_calls", "solutions", "phases", "plan"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* phase : {"roadmap", "apsp", "scoring", "sampling", "planning"})
    EXPECT_TRUE(j["phases"].contains(phase));
  EXPECT_LE(j["first_solution_seconds"].get<double>(), j["best_solution_seconds"].get<double>());
  EXPECT_GT(j["duration"].get<double>(), 0.0);
  // The delivery: four machine activities in precedence order, with goto legs between.
  std::vector<std::string> done;
  double end = 0.0;
  for (const auto& step : j["plan"]) {
    EXPECT_NEAR(step["start"].get<double>(), end, 1e-6);
    end = step["start"].get<double>() + step["duration"].get<double>();
    if (step["action"] == "goto") {
      ASSERT_GE(step["route"].size(), 2u);
      EXPECT_EQ(step["route"][0].size(), 2u);
    } else {
      ASSERT_EQ(step["action"], "do");
      done.push_back(step["activity_id"]);
      EXPECT_TRUE(step.contains("x") && step.contains("y") && step.contains("waypoint"));
    }
  }
  EXPECT_NEAR(end, j["duration"].get<double>(), 1e-6);
  EXPECT_EQ(done, (std::vector<std::string>{"C-BS.output", "C-CS1.input", "C-CS1.output", "C-DS.input"}));
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "run.json"))["status"], "solved");
  const std::string plan = read_file(dir / "run.plan");
  EXPECT_NE(plan.find("0.000: (goto_waypoint kenny wp0 "), std::string::npos) << plan;
  EXPECT_NE(plan.find("(use_machine kenny "), std::string::npos) << plan;
  EXPECT_NE(read_file(dir / "run.svg").find("id=\"route\""), std::string::npos);
}

TEST(PlanCli, BadScenariosGiveAStatusErrorAndOneLineOnStderr) {
  TempDir dir;
  test::write_text(dir / "bad.yaml",
                   "map: nowhere.yaml\nrobot: {start: [1, 1]}\nactivities: [{plugin: ring}]\n"
                   "task: {groups: [{activities: [a]}]}\n");
  test::write_text(dir / "badfield.yaml",
                   "map: m.yaml\nrobot: {start: [1, 1], speed: -2}\nactivities: [{plugin: ring}]\n"
                   "task: {groups: [{activities: [a]}]}\n");
  for (const auto& [file, needle] :
       {std::pair{std::string("bad.yaml"), std::string("nowhere.yaml: file not found")},
        std::pair{std::string("badfield.yaml"), std::string("robot.speed: expected a positive number")},
        std::pair{std::string("absent.yaml"), std::string("absent.yaml: file not found")}}) {
    const auto r = run_command(taws() + " plan " + (dir / file).string() + " --json " + (dir / "out.json").string());
    EXPECT_EQ(r.status, 2) << file;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "error") << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.json")) << file;
  }
}

TEST(PlanCli, ReportsAnUnsolvableTaskWithTheReason) {
  TempDir dir;
  // A ring centred inside a thick wall can be seen from nowhere.
  const auto g = run_command(taws() + " generate-map --style factory --size 12x10 --seed 3 --machines 0 -o " +
                             (dir / "m.yaml").string());
  ASSERT_EQ(g.status, 0) << g.err;
  test::write_text(dir / "s.yaml",
                   "map: m.yaml\nrobot: {start: [6, 5]}\nroadmap: {densify_draws: 4096}\n"
                   "activities:\n  - plugin: ring\n    options: {instances: [{name: hidden, x: 0.02, y: 0.02, radius: "
                   "0.1, std_dev: 0.02}]}\n"
                   "task: {groups: [{activities: [hidden]}]}\nanytime: {time_limit: 5}\n");
  const auto r = run_command(taws() + " plan " + (dir / "s.yaml").string());
  EXPECT_EQ(r.status, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unsolvable");
  EXPECT_NE(j["message"].get<std::string>().find("hidden"), std::string::npos) << j["message"];
}

}  // namespace
}  // namespace taws
