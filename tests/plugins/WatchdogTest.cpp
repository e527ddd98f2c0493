// The time limit on plugin callbacks (scenario plugins.call_limit): a call
// running past it is reported on stderr with the plugin's name, instance and
// library, and the process ends with kExitPluginOverrun instead of hanging;
// calls within the limit are not disturbed.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "taws/map/MapIO.h"
#include "plugins/PluginWatchdog.h"
#include "support/TestSupport.h"

namespace taws {
namespace {

using test::TempDir;

TEST(PluginWatchdog, ACallPastItsLimitEndsTheProcessNamingThePlugin) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        set_plugin_call_limit(0.2);
        const auto who = [] { return std::string("activity plugin 'stuck' (instance 'one', libstuck.so)"); };
        const PluginCallWatch watch("evaluate", who);
        std::this_thread::sleep_for(std::chrono::seconds(20));
      },
      ::testing::ExitedWithCode(kExitPluginOverrun),
      "activity plugin 'stuck' \\(instance 'one', libstuck.so\\): evaluate has been running for [0-9.]+ s, over "
      "its limit of 0.2 s \\(plugins.call_limit\\)");
}

TEST(PluginWatchdog, CallsWithinTheLimitFromManyThreadsAreLeftAlone) {
  const double before = plugin_call_limit();
  set_plugin_call_limit(2.0);
  std::vector<std::thread> threads;
  int finished[4] = {0, 0, 0, 0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([t, &finished] {
      const auto who = [t] { return "activity plugin 'quick' (instance " + std::to_string(t) + ")"; };
      for (int i = 0; i < 50; ++i) {
        const PluginCallWatch watch("evaluate", who);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        ++finished[t];
      }
    });
  }
  for (auto& th : threads) th.join();
  set_plugin_call_limit(before);
  for (const int n : finished) EXPECT_EQ(n, 50);
}

TEST(PluginWatchdog, ZeroMeansNoLimit) {
  const double before = plugin_call_limit();
  set_plugin_call_limit(0.0);
  EXPECT_EQ(plugin_call_limit(), 0.0);
  set_plugin_call_limit(-1.0);
  EXPECT_EQ(plugin_call_limit(), 0.0);
  set_plugin_call_limit(before);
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
  EXPECT_EQ(r.status, kExitPluginOverrun) << r.err;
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
