// The time limit on plugin callbacks (scenario plugins.call_limit): a call
// running past it is reported with the plugin's name, instance and library
// while it runs, the run is stopped and its result refused; `taws plan` ends
// the process with exit code 3 instead of hanging; calls within the limit are
// not disturbed.
#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "plugins/PluginWatchdog.h"
#include "support/TestSupport.h"
#include "taws/core/Error.h"
#include "taws/map/MapIO.h"
#include "taws/pipeline/Workspace.h"
#include "taws/plugins/PluginHost.h"

namespace taws {
namespace {

using test::TempDir;

PluginCallPolicy recording(double limit, std::vector<std::string>& messages, std::mutex& m) {
  PluginCallPolicy p;
  p.call_limit = limit;
  p.on_overrun = [&messages, &m](const std::string& message) {
    std::lock_guard lock(m);
    messages.push_back(message);
  };
  return p;
}

TEST(PluginWatchdog, ACallPastItsLimitIsReportedWhileItRunsStopsTheRunAndFailsWhenItReturns) {
  std::vector<std::string> messages;
  std::mutex m;
  const StopSource overrun;
  PluginWatchdog dog(recording(0.2, messages, m), overrun);
  const auto who = [] { return std::string("activity plugin 'stuck' (instance 'one', libstuck.so)"); };
  {
    const PluginCallWatch watch(&dog, "evaluate", who);
    std::this_thread::sleep_for(std::chrono::milliseconds(int(600 * test::kTimeScale)));
    {
      std::lock_guard lock(m);
      ASSERT_EQ(messages.size(), 1u);  // once per call, while it still runs
      EXPECT_NE(messages[0].find("activity plugin 'stuck' (instance 'one', libstuck.so): evaluate has been running "
                                 "for "),
                std::string::npos)
          << messages[0];
      EXPECT_NE(messages[0].find("over its limit of 0.2 s (plugins.call_limit)"), std::string::npos) << messages[0];
    }
    EXPECT_TRUE(overrun.stop_requested());
    try {
      watch.check();
      FAIL() << "an overrun call's result was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("activity plugin 'stuck' (instance 'one', libstuck.so): evaluate ran for"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(PluginWatchdog, CallsWithinTheLimitFromManyThreadsAreLeftAlone) {
  std::vector<std::string> messages;
  std::mutex m;
  const StopSource overrun;
  PluginWatchdog dog(recording(2.0, messages, m), overrun);
  std::vector<std::thread> threads;
  int finished[4] = {0, 0, 0, 0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([t, &finished, &dog] {
      const auto who = [t] { return "activity plugin 'quick' (instance " + std::to_string(t) + ")"; };
      for (int i = 0; i < 50; ++i) {
        const PluginCallWatch watch(&dog, "evaluate", who);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        watch.check();
        ++finished[t];
      }
    });
  }
  for (auto& th : threads) th.join();
  for (const int n : finished) EXPECT_EQ(n, 50);
  EXPECT_TRUE(messages.empty());
  EXPECT_FALSE(overrun.stop_requested());
}

TEST(PluginWatchdog, ZeroMeansNoLimitAndNoWatchdog) {
  const PluginHost unlimited(static_cast<const CollisionChecker*>(nullptr), ".", PluginCallPolicy{0.0, {}});
  EXPECT_EQ(unlimited.watchdog(), nullptr);
  const PluginHost limited(static_cast<const CollisionChecker*>(nullptr), ".", PluginCallPolicy{1.0, {}});
  ASSERT_NE(limited.watchdog(), nullptr);
  EXPECT_EQ(limited.watchdog()->limit(), 1.0);
  // A null watchdog watches nothing.
  const auto who = [] { return std::string("x"); };
  const PluginCallWatch watch(nullptr, "evaluate", who);
  EXPECT_NO_THROW(watch.check());
}

// The library itself never ends the process: an overrun while a workspace is
// built is that plugin's failure, reported as an Error naming it, and the
// build stops.
TEST(PluginWatchdog, AnOverrunInALibraryRunIsThePluginsFailureAndTheProcessGoesOn) {
  TempDir dir;
  save_ros_map(test::make_grid(80, 60, 0.05, {{0, 0, 80, 1}}), dir / "map.yaml");
  RunOptions run;
  run.map = dir / "map.yaml";
  run.robot.start = {2.0, 1.5};
  run.roadmap.strategy = RoadmapStrategy::batch;
  run.roadmap.batch = {.nodes = 200, .k = 8};
  run.plugins.paths = {TAWS_SLEEPY_PLUGIN_DIR};
  run.plugins.calls.call_limit = 0.3;  // no handler: the library's default, a warning
  run.activities.push_back(
      {.plugin = "sleepy_activity", .name = "sleeper", .options = Value::map({{"sleep_seconds", 2.0}})});
  run.task.groups = {{.name = "g", .activities = {"nap"}}};
  const auto start = std::chrono::steady_clock::now();
  try {
    const Workspace ws(run);
    FAIL() << "the overrunning plugin's scores were used";
  } catch (const Interrupted&) {
    FAIL() << "reported as an interrupt, not as the plugin's failure";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("activity plugin 'sleepy_activity' (instance 'sleeper', "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("over its limit of 0.3 s (plugins.call_limit)"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 15.0 * test::kTimeScale);
}

// `taws plan` with the sleeping test plugin (tests/plugins/bad/sleepy.c),
// loaded from its own folder only (plugins.paths).
class SleepyPlan : public ::testing::Test {
 protected:
  test::CommandResult plan(double sleep_seconds, double call_limit) const {
    save_ros_map(test::make_grid(80, 60, 0.05, {{0, 0, 80, 1}}), dir_ / "map.yaml");
    test::write_text(dir_ / "scenario.yaml",
                     "map: map.yaml\nrobot: {start: [2.0, 1.5]}\n"
                     "roadmap: {strategy: batch, nodes: 200, k: 8, seed: 1}\n"
                     "plugins: {paths: ['" TAWS_SLEEPY_PLUGIN_DIR "'], call_limit: " +
                         std::to_string(call_limit) +
                         "}\n"
                         "activities:\n  - {plugin: sleepy_activity, name: sleeper, options: {sleep_seconds: " +
                         std::to_string(sleep_seconds) +
                         "}}\n"
                         "task: {groups: [{name: g, activities: [nap]}]}\n"
                         "anytime: {time_limit: 20, call_limit: 5}\n");
    return test::run_command(test::taws_program().string() + " plan " + (dir_ / "scenario.yaml").string());
  }
  TempDir dir_;
};

TEST_F(SleepyPlan, AnOverrunningPluginIsReportedByNameAndStopsTheRun) {
  const auto start = std::chrono::steady_clock::now();
  const auto r = plan(60.0, 0.5);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 3) << r.err;  // the command line's exit code for a plugin overrun
  EXPECT_LT(seconds, 30.0);
  EXPECT_NE(r.err.find("activity plugin 'sleepy_activity' (instance 'sleeper', "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("over its limit of 0.5 s (plugins.call_limit)"), std::string::npos) << r.err;
}

TEST_F(SleepyPlan, APluginWithinItsLimitRunsToTheEnd) {
  const auto r = plan(0.01, 10.0);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"status\":\"solved\""), std::string::npos) << r.out;
}

}  // namespace
}  // namespace taws
