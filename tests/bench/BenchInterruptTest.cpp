// An interrupted benchmark sweep (SIGINT or SIGTERM) stops promptly with exit
// status 130, keeps every finished run in its database, leaves the run in
// flight to be redone, and the same command resumes it to the end.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "bench/TinyDataset.h"
#include "support/ChildProcess.h"
#include "support/TestSupport.h"
#include "taws/bench/ResultsDb.h"

namespace taws {
namespace {

// Seconds from the signal to the exit (more in instrumented builds: the claim is about the product).
constexpr double kStopWithin = 1.0 * test::kTimeScale;

std::size_t finished_runs(const std::filesystem::path& db) {
  try {
    std::size_t n = 0;
    for (const RunRow& r : ResultsDb(db, true).runs()) n += r.status != kRunRunning;
    return n;
  } catch (const std::exception&) {
    return 0;  // not created yet, or being written
  }
}

TEST(BenchInterrupt, AnInterruptedSweepLosesNoFinishedRunAndResumes) {
  test::TempDir dir;
  test::write_tiny_dataset(dir.path());
  for (const int signal : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal);
    const auto db = dir / ("sweep-" + std::to_string(signal) + ".db");
    // Twelve runs of up to two seconds each: one is in flight when the signal comes.
    const std::vector<std::string> args = {test::taws_program().string(),
                                           "bench",
                                           "--no-progress",
                                           "--dataset",
                                           dir.path().string(),
                                           "--approaches",
                                           "fwpg,pprm,taws",
                                           "--problems",
                                           "1,2",
                                           "--variants",
                                           "0-1",
                                           "--time-limit",
                                           "2",
                                           "--checkpoints",
                                           "2",
                                           "--out",
                                           db.string()};
    std::map<std::pair<std::string, std::string>, RunRow> before;
    {
      test::ChildProcess p(args, dir / "out", dir / "err");
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
      while (finished_runs(db) < 2 && p.running() && std::chrono::steady_clock::now() < until) p.wait(0.02);
      ASSERT_TRUE(p.running()) << "the sweep ended before it could be interrupted: " << test::read_text(dir / "out");
      ASSERT_GE(finished_runs(db), 2u) << test::read_text(dir / "err");
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      const auto sent = std::chrono::steady_clock::now();
      p.send(signal);
      ASSERT_TRUE(p.wait(30.0));
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
      EXPECT_LE(seconds, kStopWithin);
      EXPECT_EQ(p.exit_code(), 130) << test::read_text(dir / "err");
      const auto summary = nlohmann::json::parse(test::read_text(dir / "out"));
      EXPECT_EQ(summary["interrupted"], true);
      for (const RunRow& r : ResultsDb(db, true).runs())
        if (r.status != kRunRunning) before[{r.approach, r.problem}] = r;
      EXPECT_EQ(std::size_t(summary["done"].get<int>()), before.size());
      ASSERT_LT(before.size(), 12u);
    }
    // The same command again: the finished runs are kept as they were, the rest is run.
    const auto r = test::run_command([&] {
      std::string line;
      for (const auto& a : args) line += a + " ";
      return line;
    }());
    ASSERT_EQ(r.status, 0) << r.err;
    const auto summary = nlohmann::json::parse(r.out);
    EXPECT_EQ(std::size_t(summary["skipped"].get<int>()), before.size());
    const auto runs = ResultsDb(db, true).runs();
    EXPECT_EQ(runs.size(), 12u);
    for (const RunRow& row : runs) {
      EXPECT_EQ(row.status, kRunDone) << row.approach << " " << row.problem;
      const auto it = before.find({row.approach, row.problem});
      if (it == before.end()) continue;
      EXPECT_EQ(row.started_at, it->second.started_at);
      EXPECT_EQ(row.attempt, it->second.attempt);
    }
  }
}

}  // namespace
}  // namespace taws
