// Interruption: SIGINT or SIGTERM stops `taws plan` within a second, keeps the
// best plan found so far on disk (written atomically: no half-written or
// temporary files), and exits with 130; an interrupted roadmap build writes
// nothing.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "support/ChildProcess.h"
#include "support/TestSupport.h"

namespace taws {
namespace {

using test::ChildProcess;
using test::TempDir;

// Seconds from the signal to the exit (more in instrumented builds: the claim is about the product).
constexpr double kStopWithin = 1.0 * test::kTimeScale;
constexpr double kStartWithin = 60.0;  // seconds until the handler is in place / the first plan is on disk

std::set<std::string> files_in(const std::filesystem::path& dir) {
  std::set<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// The bundled factory delivery with a planning loop that never stops on its
// own within the test (no optimality stop, no stagnation stop, a long limit).
void expect_interrupted_with_best_plan(int signal, const std::filesystem::path& dir, ChildProcess& p, double seconds);

class InterruptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* f : {"factory.yaml", "factory.pgm", "factory.features.yaml"})
      std::filesystem::copy_file(test::factory_example_dir() / f, dir_ / f);
  }

  std::filesystem::path write_scenario(const std::string& roadmap) const {
    std::string text = test::read_text(test::factory_example_dir() / "factory-delivery.yaml");
    const std::size_t rm = text.find("roadmap:\n"), act = text.find("activities:\n");
    text = text.substr(0, rm) + roadmap + text.substr(act);
    text = text.substr(0, text.find("anytime:\n"));
    text +=
        "anytime:\n  initial_size: 1\n  step: 4\n  call_limit: 2\n  time_limit: 600\n"
        "  stop_when_optimal: false\n  stagnation_calls: 0\n";
    const auto file = dir_ / "scenario.yaml";
    test::write_text(file, text);
    return file;
  }

  std::vector<std::string> plan_args(const std::filesystem::path& scenario) const {
    return {test::taws_program().string(), "plan",   scenario.string(),           "--plan",
            (dir_ / "best.plan").string(), "--json", (dir_ / "run.json").string()};
  }

  // Sends `signal` and returns the seconds until the process ended (or a large value).
  static double stop_with(ChildProcess& p, int signal) {
    const auto sent = std::chrono::steady_clock::now();
    p.send(signal);
    const bool ended = p.wait(30.0);
    return ended ? std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count() : 1e9;
  }

  // Starts `taws plan`, waits for the first plan on disk, lets the loop move on to
  // larger samples for `settle`, then stops it with `signal` and checks the outcome.
  void interrupt_planning(const std::filesystem::path& scenario, int signal, std::chrono::milliseconds settle) {
    ChildProcess p(plan_args(scenario), dir_ / "out", dir_ / "err");
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(kStartWithin);
    while (!std::filesystem::exists(dir_ / "best.plan") && p.running() && std::chrono::steady_clock::now() < until) {
      p.wait(0.02);
    }
    ASSERT_TRUE(std::filesystem::exists(dir_ / "best.plan")) << test::read_text(dir_ / "err");
    std::this_thread::sleep_for(settle);
    ASSERT_TRUE(p.running()) << "the planning loop ended by itself: " << test::read_text(dir_ / "out");
    const double seconds = stop_with(p, signal);
    expect_interrupted_with_best_plan(signal, dir_.path(), p, seconds);
  }
  TempDir dir_;
};

constexpr const char* kSmallRoadmap =
    "roadmap:\n  strategy: batch\n  nodes: 3000\n  k: 12\n  sampler: halton\n  seed: 1\n";

void expect_interrupted_with_best_plan(int signal, const std::filesystem::path& dir, ChildProcess& p, double seconds) {
  EXPECT_LE(seconds, kStopWithin) << "took " << seconds << " s to stop after signal " << signal;
  EXPECT_EQ(p.exit_code(), 130) << "signal " << p.term_signal() << "\n" << test::read_text(dir / "err");
  const auto out = nlohmann::json::parse(test::read_text(dir / "out"));
  EXPECT_EQ(out["status"], "solved");
  EXPECT_EQ(out["stop_reason"], "interrupted");
  const auto json = nlohmann::json::parse(test::read_text(dir / "run.json"));
  EXPECT_EQ(json["stop_reason"], "interrupted");
  EXPECT_EQ(json["duration"], out["duration"]);
  const std::string plan = test::read_text(dir / "best.plan");
  EXPECT_EQ(plan.rfind("; taws plan: duration ", 0), 0u) << plan;
  EXPECT_NE(plan.find("\n0.000: (goto_waypoint kenny wp0 "), std::string::npos) << plan;
  EXPECT_NE(plan.find("(use_machine kenny "), std::string::npos) << plan;
  // The outputs and nothing else: no temporary file of the atomic writes is left behind.
  EXPECT_EQ(files_in(dir), (std::set<std::string>{"factory.yaml", "factory.pgm", "factory.features.yaml",
                                                  "scenario.yaml", "best.plan", "run.json", "out", "err"}));
}

TEST_F(InterruptTest, SigintDuringPlanningStopsWithinASecondKeepsTheBestPlanAndExits130) {
  const auto scenario = write_scenario(kSmallRoadmap);
  interrupt_planning(scenario, SIGINT, std::chrono::milliseconds(1500));
}

TEST_F(InterruptTest, SigtermDuringPlanningDoesTheSame) {
  const auto scenario = write_scenario(kSmallRoadmap);
  interrupt_planning(scenario, SIGTERM, std::chrono::milliseconds(500));
}

TEST_F(InterruptTest, AnInterruptedRoadmapBuildStopsWithinASecondAndWritesNothing) {
  // Large enough to take many seconds to build, small enough for the memory check.
  const auto scenario = write_scenario("roadmap:\n  strategy: batch\n  nodes: 400000\n  k: 8\n  seed: 1\n");
  for (const int signal : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal);
    ChildProcess p(plan_args(scenario), dir_ / "out", dir_ / "err");
    ASSERT_TRUE(p.wait_until_catches(signal, kStartWithin)) << test::read_text(dir_ / "err");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ASSERT_TRUE(p.running()) << test::read_text(dir_ / "out");
    const double seconds = stop_with(p, signal);
    EXPECT_LE(seconds, kStopWithin) << "took " << seconds << " s to stop";
    EXPECT_EQ(p.exit_code(), 130) << "signal " << p.term_signal() << "\n" << test::read_text(dir_ / "err");
    EXPECT_EQ(nlohmann::json::parse(test::read_text(dir_ / "out"))["status"], "interrupted");
    EXPECT_NE(test::read_text(dir_ / "err").find("interrupted"), std::string::npos);
    EXPECT_EQ(files_in(dir_.path()), (std::set<std::string>{"factory.yaml", "factory.pgm", "factory.features.yaml",
                                                            "scenario.yaml", "out", "err"}));
  }
}

TEST_F(InterruptTest, ASecondSignalEndsARunThatHasNotStoppedYet) {
  const auto scenario = write_scenario("roadmap:\n  strategy: batch\n  nodes: 400000\n  k: 8\n  seed: 1\n");
  ChildProcess p(plan_args(scenario), dir_ / "out", dir_ / "err");
  ASSERT_TRUE(p.wait_until_catches(SIGINT, kStartWithin)) << test::read_text(dir_ / "err");
  p.send(SIGINT);
  p.send(SIGINT);
  ASSERT_TRUE(p.wait(kStopWithin)) << "still running after two signals";
  EXPECT_EQ(p.exit_code(), 130);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "best.plan"));
}

}  // namespace
}  // namespace taws
