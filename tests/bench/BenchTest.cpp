#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "bench/TinyDataset.h"
#include "support/TestSupport.h"
#include "taws/bench/BenchReport.h"
#include "taws/bench/BenchRunner.h"
#include "taws/bench/ResultsDb.h"

namespace taws {
namespace {

// Deterministic approaches (their best plans do not depend on timing): TAWS
// stops on a proven roadmap optimum, FWPG and the reference plan once.
constexpr const char* kDeterministic = "taws,fwpg,reference";
constexpr const char* kSweep = "--problems 1,2,4 --variants 0-1 --time-limit 5 --checkpoints 5,10";

class BenchTest : public ::testing::Test {
 protected:
  void SetUp() override { test::write_tiny_dataset(dir_.path()); }

  std::string bench(const std::string& args) const {
    return test::taws_program().string() + " bench --no-progress --dataset " + dir_.path().string() + " " + args;
  }

  // Every (approach, problem) -> (status, result, best duration, best penalty): what must not depend on timing.
  static std::map<std::pair<std::string, std::string>, std::string> outcomes(const std::filesystem::path& db) {
    std::map<std::pair<std::string, std::string>, std::string> out;
    for (const RunRow& r : ResultsDb(db, true).runs()) {
      std::ostringstream s;
      s << r.status << " " << r.result << " " << (r.best_duration ? std::to_string(*r.best_duration) : "-") << " "
        << (r.best_penalty ? std::to_string(*r.best_penalty) : "-") << " " << r.solutions;
      out[{r.approach, r.problem}] = s.str();
    }
    return out;
  }

  static std::size_t finished_runs(const std::filesystem::path& db) {
    try {
      std::size_t n = 0;
      for (const RunRow& r : ResultsDb(db, true).runs()) n += r.status != kRunRunning;
      return n;
    } catch (const std::exception&) {
      return 0;
    }
  }

  test::TempDir dir_;
};

TEST_F(BenchTest, RecordsEveryRunAndEveryTimeStampedSolution) {
  const auto db = dir_ / "all.db";
  const auto r =
      test::run_command(bench(std::string("--approaches taws,fwpg,pprm,reference --problems 1,4 --variants 0 "
                                          "--time-limit 1 --prefs prefs_test.yaml --out ") +
                              db.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"done\":8"), std::string::npos) << r.out;
  const ResultsDb results(db, true);
  const auto runs = results.runs();
  ASSERT_EQ(runs.size(), 8u);
  const auto solutions = results.solutions();
  for (const RunRow& run : runs) {
    EXPECT_EQ(run.status, kRunDone) << run.approach << " " << run.problem << ": " << run.message;
    EXPECT_EQ(run.result, "solved") << run.approach << " " << run.problem << ": " << run.message;
    EXPECT_EQ(run.hard_violations, 0);
    std::vector<SolutionRow> mine;
    for (const SolutionRow& s : solutions)
      if (s.approach == run.approach && s.problem == run.problem) mine.push_back(s);
    // The anytime trace: the first solution and every improvement, in time order.
    ASSERT_FALSE(mine.empty());
    EXPECT_LE(mine.size(), std::size_t(run.solutions));
    EXPECT_EQ(mine.front().index, 0);
    EXPECT_DOUBLE_EQ(*run.first_seconds, mine.front().seconds);
    EXPECT_DOUBLE_EQ(*run.best_duration, mine.back().duration);
    for (std::size_t i = 1; i < mine.size(); ++i) {
      EXPECT_GE(mine[i].seconds, mine[i - 1].seconds);
      EXPECT_GT(mine[i].index, mine[i - 1].index);
      // With preferences: less penalty, or as much and shorter.
      EXPECT_TRUE(mine[i].penalty < mine[i - 1].penalty - 1e-9 ||
                  (mine[i].penalty <= mine[i - 1].penalty + 1e-9 && mine[i].duration < mine[i - 1].duration));
    }
    if (run.approach == "fwpg" || run.approach == "reference") {
      EXPECT_EQ(run.planner_calls, 1);
    }
  }
  const auto meta = results.meta();
  EXPECT_EQ(meta.at("prefs_kind"), "hard+soft");
  EXPECT_EQ(meta.at("time_limit"), "1");
}

TEST_F(BenchTest, AKilledSweepResumesWhereItStoppedAndEndsWithIdenticalTables) {
  const auto full = dir_ / "full.db", resumed = dir_ / "resumed.db";
  const std::string args = std::string("--approaches ") + kDeterministic + " " + kSweep + " --out ";
  ASSERT_EQ(test::run_command(bench(args + full.string())).status, 0);

  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = "exec " + bench(args + resumed.string()) + " >/dev/null 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (finished_runs(resumed) < 3 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed";
  std::map<std::pair<std::string, std::string>, RunRow> before;
  for (const RunRow& r : ResultsDb(resumed, true).runs())
    if (r.status != kRunRunning) before[{r.approach, r.problem}] = r;
  ASSERT_GE(before.size(), 3u);
  ASSERT_LT(before.size(), 18u);

  const auto r = test::run_command(bench(args + resumed.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"skipped\":" + std::to_string(before.size())), std::string::npos) << r.out;
  // Nothing finished before the kill was redone; nothing is lost; nothing is left running.
  for (const RunRow& row : ResultsDb(resumed, true).runs()) {
    EXPECT_EQ(row.status, kRunDone) << row.approach << " " << row.problem;
    const auto it = before.find({row.approach, row.problem});
    if (it == before.end()) continue;
    EXPECT_EQ(row.started_at, it->second.started_at);
    EXPECT_DOUBLE_EQ(row.wall_seconds, it->second.wall_seconds);
    EXPECT_EQ(row.attempt, 1);
  }
  EXPECT_EQ(outcomes(resumed), outcomes(full));
  EXPECT_EQ(test::timeless_tables(resumed), test::timeless_tables(full));
}

TEST_F(BenchTest, TheUnionOfShardsEqualsTheFullSweep) {
  const auto full = dir_ / "full.db", s0 = dir_ / "s0.db", s1 = dir_ / "s1.db", s2 = dir_ / "s2.db",
             merged = dir_ / "merged.db";
  const std::string args = std::string("--approaches ") + kDeterministic + " " + kSweep;
  ASSERT_EQ(test::run_command(bench(args + " --out " + full.string())).status, 0);
  std::size_t total = 0;
  for (int i = 0; i < 3; ++i) {
    const auto out = dir_ / ("s" + std::to_string(i) + ".db");
    const auto r = test::run_command(bench(args + " --shard " + std::to_string(i) + "/3 --out " + out.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    total += ResultsDb(out, true).runs().size();
  }
  EXPECT_EQ(total, 18u);  // disjoint shards
  const auto r = test::run_command(test::taws_program().string() + " bench --merge " + s0.string() + " " + s1.string() +
                                   " " + s2.string() + " --out " + merged.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(outcomes(merged), outcomes(full));
  EXPECT_EQ(test::timeless_tables(merged), test::timeless_tables(full));
}

TEST(BenchShards, EveryShardGetsALikeShareOfEveryApproach) {
  // PPRM always takes its whole time limit: a shard holding all of them would take twice as long.
  BenchConfig c;
  c.approaches = {"taws", "fwpg", "pprm", "reference"};
  c.problems = {1, 2, 3, 4, 5, 6, 7};
  c.variants = {0, 1, 2};
  const std::vector<BenchJob> jobs = all_jobs(c);
  ASSERT_EQ(jobs.size(), 84u);
  const std::size_t problems = 21;
  for (std::size_t count : {1u, 2u, 3u, 4u, 5u}) {
    std::set<std::pair<std::string, std::string>> seen;
    for (std::size_t index = 0; index < count; ++index) {
      std::map<std::string, std::size_t> per_approach;
      for (const BenchJob& j : shard_jobs(jobs, index, count)) {
        EXPECT_TRUE(seen.insert({j.approach, j.problem.name()}).second) << "shards overlap";
        ++per_approach[j.approach];
      }
      for (const std::string& a : c.approaches) {
        EXPECT_GE(per_approach[a], problems / count) << a << " shard " << index << "/" << count;
        EXPECT_LE(per_approach[a], (problems + count - 1) / count) << a << " shard " << index << "/" << count;
      }
    }
    EXPECT_EQ(seen.size(), jobs.size()) << count << " shards";
  }
}

TEST_F(BenchTest, CrashedAndOverrunningRunsAreRecordedAndTheSweepGoesOn) {
  const auto db = dir_ / "faults.db";
  const std::string faults =
      "TAWS_BENCH_FAULT=crash:fwpg:simple_house_01doughnuts_variant00,hang:taws:simple_house_02doughnuts_variant00 ";
  const auto r = test::run_command(faults + bench("--approaches taws,fwpg --problems 1,2 --variants 0 --time-limit 1 "
                                                  "--overrun-margin 0.5 --out " +
                                                  db.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  std::map<std::pair<std::string, std::string>, RunRow> rows;
  for (const RunRow& row : ResultsDb(db, true).runs()) rows[{row.approach, row.problem}] = row;
  ASSERT_EQ(rows.size(), 4u);
  const RunRow& crashed = rows.at({"fwpg", "simple_house_01doughnuts_variant00"});
  EXPECT_EQ(crashed.status, kRunCrashed);
  EXPECT_NE(crashed.message.find("signal"), std::string::npos) << crashed.message;
  const RunRow& overrun = rows.at({"taws", "simple_house_02doughnuts_variant00"});
  EXPECT_EQ(overrun.status, kRunOverrun);
  EXPECT_GE(overrun.wall_seconds, 1.75);
  EXPECT_EQ(rows.at({"taws", "simple_house_01doughnuts_variant00"}).status, kRunDone);
  EXPECT_EQ(rows.at({"fwpg", "simple_house_02doughnuts_variant00"}).status, kRunDone);
  // A rerun skips recorded failures; --retry-failed runs them again.
  const auto again =
      test::run_command(bench("--approaches taws,fwpg --problems 1,2 --variants 0 --time-limit 1 "
                              "--overrun-margin 0.5 --retry-failed --out " +
                              db.string()));
  ASSERT_EQ(again.status, 0) << again.err;
  for (const RunRow& row : ResultsDb(db, true).runs())
    EXPECT_EQ(row.status, kRunDone) << row.approach << " " << row.problem;
}

TEST_F(BenchTest, AnExternalPddlPlannerRunsEveryApproachOfTheSweep) {
  // A separate POPF-like process (the embedded planner behind POPF's output) plans every call.
  const auto external = dir_ / "external.db", embedded = dir_ / "embedded.db";
  const std::string args = "--approaches taws,fwpg,pprm --problems 1,4 --variants 0 --time-limit 2 --call-limit 1 ";
  auto r = test::run_command(
      bench(args + "--planner popf --planner-command " + TAWS_TEST_PDDL_PLANNER + " --out " + external.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(test::run_command(bench(args + "--out " + embedded.string())).status, 0);
  std::map<std::pair<std::string, std::string>, RunRow> mine;
  for (const RunRow& row : ResultsDb(embedded, true).runs()) mine[{row.approach, row.problem}] = row;
  const ResultsDb db(external, true);
  EXPECT_EQ(db.meta().at("planner"), "popf");
  EXPECT_EQ(db.meta().at("planner_command"), TAWS_TEST_PDDL_PLANNER);
  const auto runs = db.runs();
  ASSERT_EQ(runs.size(), 6u);
  for (const RunRow& row : runs) {
    EXPECT_EQ(row.status, kRunDone) << row.approach << " " << row.problem << ": " << row.message;
    EXPECT_EQ(row.result, "solved") << row.approach << " " << row.problem << ": " << row.message;
    EXPECT_GE(row.planner_calls, 1);
    ASSERT_TRUE(row.best_duration.has_value());
    // FWPG's one sample depends on the seed only: the same plan whichever planner solves it
    // (the PDDL carries distances to the millisecond).
    if (row.approach == "fwpg") {
      EXPECT_NEAR(*row.best_duration, *mine.at({row.approach, row.problem}).best_duration, 0.01) << row.problem;
    }
  }
  // Without a command the sweep is refused before it starts.
  r = test::run_command(bench(args + "--planner popf --out " + (dir_ / "x.db").string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--planner-command"), std::string::npos) << r.err;
  r = test::run_command(bench(args + "--planner magic --planner-command x --out " + (dir_ / "x.db").string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--planner"), std::string::npos) << r.err;
}

TEST_F(BenchTest, ResumingWithOtherSettingsOrBadArgumentsIsRefused) {
  const auto db = dir_ / "one.db";
  ASSERT_EQ(test::run_command(bench("--approaches fwpg --problems 1 --variants 0 --time-limit 2 --out " + db.string()))
                .status,
            0);
  auto r = test::run_command(bench("--approaches fwpg --problems 1 --variants 0 --time-limit 3 --out " + db.string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("meta.time_limit"), std::string::npos) << r.err;
  r = test::run_command(bench("--approaches taws,magic --problems 1 --variants 0 --out " + (dir_ / "x.db").string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--approaches"), std::string::npos) << r.err;
  r = test::run_command(bench("--problems 7 --variants 0 --out " + (dir_ / "x.db").string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("simple_house_07doughnuts_variant00"), std::string::npos) << r.err;
  r = test::run_command(bench("--problems 1 --shard 2/2 --out " + (dir_ / "x.db").string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
}

TEST_F(BenchTest, MpirunSpreadsATinySweepOverTwoRanksIntoOneDatabase) {
  if (test::run_command("command -v mpirun").status != 0) GTEST_SKIP() << "mpirun not found (install openmpi-bin)";
  if (test::run_command("ldd " + test::taws_program().string() + " | grep -q libmpi").status != 0) {
    GTEST_SKIP() << "taws was built without MPI (install libopenmpi-dev and reconfigure)";
  }
  const auto full = dir_ / "full.db", db = dir_ / "mpi.db";
  const std::string args =
      std::string("--approaches ") + kDeterministic + " --problems 1,2 --variants 0-1 --time-limit 5";
  ASSERT_EQ(test::run_command(bench(args + " --out " + full.string())).status, 0);
  // CI runs as root; the environment keeps OpenMPI on this machine's shared memory.
  const std::string env =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none "
      "OMPI_MCA_rmaps_base_oversubscribe=1 ";
  const auto r = test::run_command(env + "mpirun --oversubscribe -np 2 " + bench(args + " --out " + db.string()));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("\"ranks\":2"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(db.string() + ".rank-0"));
  EXPECT_TRUE(std::filesystem::exists(db.string() + ".rank-1"));
  std::set<std::string> workers;
  for (const RunRow& row : ResultsDb(db, true).runs()) workers.insert(row.worker);
  EXPECT_EQ(workers, (std::set<std::string>{"rank 0/2", "rank 1/2"}));
  EXPECT_EQ(outcomes(db), outcomes(full));
}

// ---- The report on a hand-made database ---------------------------------------------------------

void add_run(ResultsDb& db, const std::string& approach, int nn, const std::vector<std::array<double, 3>>& solutions,
             const std::string& result = "solved") {
  RunRow r;
  r.approach = approach;
  r.doughnuts = nn;
  r.variant = 0;
  char name[64];
  std::snprintf(name, sizeof name, "simple_house_%02ddoughnuts_variant00", nn);
  r.problem = name;
  db.begin_run(r);
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    SolutionRow s;
    s.approach = approach;
    s.problem = name;
    s.index = int(i);
    s.seconds = solutions[i][0];
    s.duration = solutions[i][1];
    s.penalty = solutions[i][2];
    db.add_solution(s);
  }
  r.status = kRunDone;
  r.result = solutions.empty() ? result : "solved";
  r.solutions = (long long)solutions.size();
  db.finish_run(r);
}

void fill_fixture(ResultsDb& db, const std::string& prefs_kind) {
  db.require_meta({{"prefs_kind", prefs_kind},
                   {"prefs", prefs_kind == "none" ? "none" : "prefs_doors.yaml"},
                   {"time_limit", "600"},
                   {"checkpoints", "5,10,60"}});
  // problem 1: everyone; 2: TAWS and FWPG; 4: TAWS only (after 20 s).
  add_run(db, "taws", 1, {{1.0, 10.0, 2.0}, {3.0, 12.0, 0.0}});
  add_run(db, "taws", 2, {{2.0, 12.0, 0.0}, {6.0, 11.0, 0.0}});
  add_run(db, "taws", 4, {{20.0, 15.0, 0.0}});
  add_run(db, "fwpg", 1, {{4.0, 9.0, 1.0}});
  add_run(db, "fwpg", 2, {{4.0, 14.0, 3.0}});
  add_run(db, "fwpg", 4, {}, "timeout");
  add_run(db, "pprm", 1, {{0.5, 13.0, 4.0}});
  add_run(db, "pprm", 2, {}, "timeout");
  add_run(db, "pprm", 4, {}, "timeout");
  add_run(db, "reference", 1, {{0.2, 8.0, 0.0}});
  add_run(db, "reference", 2, {{0.3, 11.0, 0.0}});
  add_run(db, "reference", 4, {{0.4, 15.0, 0.0}});
}

bool has_line(const std::string& csv, const std::string& line) {
  std::istringstream in(csv);
  for (std::string l; std::getline(in, l);)
    if (l == line) return true;
  return false;
}

TEST(BenchReport, TablesFromAFixtureDatabaseMatchHandComputedValuesBesideThePapers) {
  test::TempDir dir;
  {
    ResultsDb plain(dir / "plain.db");
    fill_fixture(plain, "none");
    ResultsDb prefs(dir / "prefs.db");
    fill_fixture(prefs, "hard+soft");
  }
  const SweepResults plain = load_sweep(dir / "plain.db"), prefs = load_sweep(dir / "prefs.db");
  // Without preferences the best is the shortest; with them, the least penalty first.
  EXPECT_DOUBLE_EQ(best_by(*plain.find("taws", "simple_house_01doughnuts_variant00"), 1e9, false)->duration, 10.0);
  EXPECT_DOUBLE_EQ(best_by(*prefs.find("taws", "simple_house_01doughnuts_variant00"), 1e9, true)->duration, 12.0);
  EXPECT_EQ(best_by(*plain.find("taws", "simple_house_04doughnuts_variant00"), 10.0, false), nullptr);

  const Tables t = build_tables({plain, prefs}, {});
  // Table 1, solved per checkpoint (ours, paper): at 10 s PPRM 1 (16), FWPG 2 (20), TAWS 2 (14); at 1 min TAWS 3 (65).
  EXPECT_TRUE(has_line(t.table1_csv, "1,solved,10,pprm,,1,,16,")) << t.table1_csv;
  EXPECT_TRUE(has_line(t.table1_csv, "1,solved,10,fwpg,,2,,20,")) << t.table1_csv;
  EXPECT_TRUE(has_line(t.table1_csv, "1,solved,60,taws,,3,,65,")) << t.table1_csv;
  // Only problem 1 is solved by all three: TAWS's best by 5 s is 10 s long, found at 1 s (n = 1, sd 0).
  EXPECT_TRUE(has_line(t.table1_csv, "1,time,5,taws,1,1,0,,")) << t.table1_csv;
  EXPECT_TRUE(has_line(t.table1_csv, "1,duration,10,fwpg,1,9,0,5,0")) << t.table1_csv;
  EXPECT_NE(t.table1_md.find("| 10 s |"), std::string::npos);
  EXPECT_NE(t.table1_md.find("| 1 min |"), std::string::npos);
  // Table 2: the plain sweep has no hard-only side; the preference side uses penalty-first bests.
  EXPECT_NE(t.table2_md.find("Not run"), std::string::npos);
  EXPECT_TRUE(has_line(t.table2_csv, "2,preferences,solved,taws,,3,,311,")) << t.table2_csv;
  EXPECT_TRUE(has_line(t.table2_csv, "2,preferences,best_duration,taws,1,12,0,5.61,1.11")) << t.table2_csv;
  EXPECT_TRUE(has_line(t.table2_csv, "2,preferences,first_penalty,pprm,1,4,0,9.8,3.09")) << t.table2_csv;
  // The gap against the reference: TAWS 10/8, 11/11, 15/15; FWPG 9/8 and 14/11.
  EXPECT_TRUE(has_line(t.gap_csv, "plain.db,taws,3,1.0833333333333333,1,1.25,2,2")) << t.gap_csv;
  EXPECT_NE(t.gap_csv.find("plain.db,fwpg,2,1.19886"), std::string::npos) << t.gap_csv;
  // Headline: FWPG is shorter on problem 1; TAWS on 2 and alone on 4.
  EXPECT_NE(t.headline_md.find("TAWS best duration <= fwpg's on 2 of 3 problems"), std::string::npos) << t.headline_md;
  // Problem 1's 10 s against FWPG's 9 s is not within 2 %.
  EXPECT_NE(t.headline_md.find("within 2 % of fwpg's or better: 2 (66.7 %)"), std::string::npos) << t.headline_md;

  const auto files = write_report({plain, prefs}, dir / "report", {});
  for (const char* name : {"table1.md", "table1.csv", "table2.md", "table2.csv", "gap.md", "figure3.svg", "figure4.svg",
                           "figure5.svg", "figure6.svg", "report.md"}) {
    ASSERT_TRUE(std::filesystem::exists(dir / "report" / name)) << name;
  }
  for (int figure = 3; figure <= 6; ++figure) {
    std::ifstream in(dir / "report" / ("figure" + std::to_string(figure) + ".svg"));
    std::stringstream svg;
    svg << in.rdbuf();
    // Well-formed: one XML declaration, at the very start; one svg element.
    EXPECT_EQ(svg.str().rfind("<?xml", 0), 0u) << figure;
    EXPECT_EQ(svg.str().find("<?xml", 1), std::string::npos) << figure;
    EXPECT_NE(svg.str().find("<svg"), std::string::npos) << figure;
    EXPECT_NE(svg.str().find("</svg>"), std::string::npos) << figure;
    EXPECT_NE(svg.str().find("Figure " + std::to_string(figure)), std::string::npos) << figure;
  }

  // The command line does the same.
  const auto r = test::run_command(test::taws_program().string() + " report " + (dir / "plain.db").string() + " " +
                                   (dir / "prefs.db").string() + " -o " + (dir / "cli").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "cli" / "report.md"));
}

}  // namespace
}  // namespace taws
