// The external planner runner: command templates, a process group killed at
// the deadline with nothing left behind, and the status mapping end to end
// with stand-in planner programs (some replaying recorded POPF and Fast
// Downward runs).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "pddl/TestModels.h"
#include "planners/Subprocess.h"
#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/pddl/PddlDomain.h"
#include "taws/pddl/PddlModel.h"
#include "taws/pddl/PddlProblem.h"
#include "taws/pddl/PlanParser.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/planners/ExternalPlanner.h"
#include "taws/planners/PlannerFactory.h"
#include "taws/scenario/Scenario.h"

namespace taws {
namespace {

using test::TempDir;
using test::write_script;

// Alive and not a zombie (this machine's init may be slow to reap orphans).
bool alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return false;
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z' && line[close + 2] != 'X';
}

pid_t read_pid(const std::filesystem::path& p) {
  for (int i = 0; i < 200 && !std::filesystem::exists(p); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::ifstream in(p);
  pid_t pid = -1;
  in >> pid;
  return pid;
}

TEST(PlannerCommand, TemplatesSplitWithoutAShellAndSubstitutePlaceholders) {
  const PlannerFiles f{"/opt/my planners/popf", "/tmp/d.pddl", "/tmp/p.pddl", "/tmp/plan", "/tmp"};
  EXPECT_EQ(planner_argv(preset_template(PlannerPreset::popf, f.bin), f),
            (std::vector<std::string>{"/opt/my planners/popf", "/tmp/d.pddl", "/tmp/p.pddl"}));
  EXPECT_EQ(planner_argv(preset_template(PlannerPreset::fast_downward, f.bin), f),
            (std::vector<std::string>{f.bin, "--plan-file", "/tmp/plan", "/tmp/d.pddl", "/tmp/p.pddl", "--search",
                                      "astar(lmcut())"}));
  EXPECT_EQ(
      planner_argv(preset_template(PlannerPreset::lpg, f.bin), f),
      (std::vector<std::string>{f.bin, "-o", "/tmp/d.pddl", "-f", "/tmp/p.pddl", "-out", "/tmp/plan", "-n", "1"}));
  const PlannerFiles jar{"/opt/enhsp.jar", "d", "p", "o", "t"};
  EXPECT_EQ(planner_argv(preset_template(PlannerPreset::enhsp, jar.bin), jar),
            (std::vector<std::string>{"java", "-jar", "/opt/enhsp.jar", "-o", "d", "-f", "p", "-planout", "o"}));
  EXPECT_EQ(preset_template(PlannerPreset::optic, "optic-clp"), "{bin} {domain} {problem}");
  // Quotes group, $ and ; mean nothing (no shell), placeholders inside tokens.
  EXPECT_EQ(planner_argv("run 'a b' \"c;d\" $HOME x={plan}.out", f),
            (std::vector<std::string>{"run", "a b", "c;d", "$HOME", "x=/tmp/plan.out"}));
  EXPECT_THROW(planner_argv("run 'open", f), Error);
  EXPECT_THROW(planner_argv("run {nope}", f), Error);
  EXPECT_THROW(planner_argv("   ", f), Error);
  EXPECT_EQ(parse_planner_preset("fast-downward"), PlannerPreset::fast_downward);
  EXPECT_FALSE(parse_planner_preset("ff").has_value());
  EXPECT_EQ(preset_flavour(PlannerPreset::fast_downward), PddlFlavour::classical);
  EXPECT_EQ(preset_flavour(PlannerPreset::enhsp), PddlFlavour::numeric);
  EXPECT_EQ(preset_flavour(PlannerPreset::lpg), PddlFlavour::temporal);
}

TEST(Subprocess, AnOverrunningPlannerAndItsChildrenAreKilledAtTheDeadline) {
  TempDir dir;
  // A planner that starts a helper and waits forever (as Fast Downward's driver does with its
  // search).
  const auto script =
      write_script(dir / "slow.sh", "echo $$ > " + (dir / "leader").string() + "\nsleep 1000 &\necho $! > " +
                                        (dir / "child").string() + "\necho started\nwait\n");
  SubprocessOptions o;
  o.stdout_file = dir / "out";
  o.stderr_file = dir / "err";
  o.grace_seconds = 0.3;
  Stopwatch clock;
  const SubprocessResult r = run_subprocess({script.string()}, StopToken::after(0.5), o);
  const double seconds = clock.seconds();
  ASSERT_TRUE(r.started) << r.start_error;
  EXPECT_TRUE(r.killed_at_deadline);
  EXPECT_FALSE(r.exited);
  EXPECT_EQ(r.signal, SIGTERM);
  EXPECT_GE(seconds, 0.5);
  EXPECT_LT(seconds, 3.0);
  const pid_t leader = read_pid(dir / "leader"), child = read_pid(dir / "child");
  ASSERT_GT(child, 0);
  EXPECT_EQ(leader, r.pid);  // its own process group, led by the planner
  EXPECT_FALSE(alive(leader));
  EXPECT_FALSE(alive(child)) << "the planner's child outlived the kill";
  EXPECT_FALSE(process_group_alive(r.pid));
  EXPECT_FALSE(r.group_left_running);
  EXPECT_EQ(read_file(dir / "out"), "started\n");
  EXPECT_NE(getpgid(0), r.pid);  // the test itself is not in that group
}

TEST(Subprocess, APlannerIgnoringSigtermIsKilledAfterTheGrace) {
  TempDir dir;
  const auto script = write_script(
      dir / "stubborn.sh", "trap '' TERM\nsleep 1000 &\necho $! > " + (dir / "child").string() + "\nwait\nwait\n");
  SubprocessOptions o;
  o.stdout_file = dir / "out";
  o.stderr_file = dir / "err";
  o.grace_seconds = 0.2;
  const SubprocessResult r = run_subprocess({script.string()}, StopToken::after(0.3), o);
  EXPECT_TRUE(r.killed_at_deadline);
  EXPECT_EQ(r.signal, SIGKILL);
  EXPECT_FALSE(alive(read_pid(dir / "child")));
  EXPECT_FALSE(process_group_alive(r.pid));
}

TEST(Subprocess, ExitCodesOutputsAndStartFailures) {
  TempDir dir;
  SubprocessOptions o;
  o.stdout_file = dir / "out";
  o.stderr_file = dir / "err";
  o.working_dir = dir.path();
  const auto script = write_script(dir / "p.sh", "pwd\necho oops >&2\nexit 12\n");
  const SubprocessResult r = run_subprocess({script.string(), "ignored arg"}, StopToken::after(10), o);
  EXPECT_TRUE(r.exited);
  EXPECT_EQ(r.exit_code, 12);
  EXPECT_FALSE(r.killed_at_deadline);
  EXPECT_EQ(read_file(dir / "err"), "oops\n");
  EXPECT_EQ(std::filesystem::path(read_file(dir / "out").substr(0, read_file(dir / "out").size() - 1)),
            std::filesystem::canonical(dir.path()));
  const SubprocessResult missing = run_subprocess({(dir / "no-such-planner").string()}, StopToken::after(10), o);
  EXPECT_FALSE(missing.started);
  EXPECT_NE(missing.start_error.find("No such file"), std::string::npos) << missing.start_error;
  // An output flood is stopped.
  o.output_limit_bytes = 4096;
  const auto flood =
      write_script(dir / "flood.sh", "while :; do echo xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx; done\n");
  const SubprocessResult f = run_subprocess({flood.string()}, StopToken::after(20), o);
  EXPECT_TRUE(f.output_overflow);
  EXPECT_FALSE(process_group_alive(f.pid));
}

TEST(Subprocess, WhatAPlannerLeavesRunningInItsGroupIsKilledWhenItExits) {
  TempDir dir;
  // The planner exits at once, leaving a background child and a double-forked orphan (its parent
  // gone, adopted by init) in its group.
  const auto script = write_script(dir / "leaves.sh", "( sleep 1000 & echo $! > " + (dir / "orphan").string() +
                                                          " )\nsleep 1000 &\necho $! > " + (dir / "child").string() +
                                                          "\necho done\nexit 0\n");
  SubprocessOptions o;
  o.stdout_file = dir / "out";
  o.stderr_file = dir / "err";
  Stopwatch clock;
  const SubprocessResult r = run_subprocess({script.string()}, StopToken::after(30), o);
  ASSERT_TRUE(r.started) << r.start_error;
  EXPECT_TRUE(r.exited);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_FALSE(r.killed_at_deadline);
  EXPECT_LT(clock.seconds(), 10.0);
  const pid_t orphan = read_pid(dir / "orphan"), child = read_pid(dir / "child");
  ASSERT_GT(orphan, 0);
  ASSERT_GT(child, 0);
  EXPECT_FALSE(alive(orphan)) << "the double-forked orphan outlived the call";
  EXPECT_FALSE(alive(child)) << "the background child outlived the call";
  EXPECT_FALSE(process_group_alive(r.pid));
  EXPECT_FALSE(r.group_left_running);
}

TEST(Subprocess, NoShellEverSeesTheCommand) {
  TempDir dir;
  // Run as a shell would expand it, this would print a home directory, file names and an id.
  const std::vector<std::string> argv = planner_argv("printf '%s\\n' 'a;b' $HOME * `id` {plan}",
                                                     {"", "d", "p", (dir / "my plan").string(), dir.path().string()});
  SubprocessOptions o;
  o.stdout_file = dir / "out";
  o.stderr_file = dir / "err";
  o.working_dir = dir.path();
  const SubprocessResult r = run_subprocess(argv, StopToken::after(30), o);
  ASSERT_TRUE(r.exited) << r.start_error;
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(read_file(dir / "out"), "a;b\n$HOME\n*\n`id`\n" + (dir / "my plan").string() + "\n");
}

TEST(Subprocess, ThePlannerInheritsNoDescriptorOfTheCaller) {
#if defined(__GLIBC__) && __GLIBC_PREREQ(2, 34)
  TempDir dir;
  const int fd = ::open("/dev/null", O_RDONLY);  // no O_CLOEXEC: inherited unless closed
  ASSERT_GE(fd, 3);
  const auto script = write_script(dir / "fds.sh", "[ -e /proc/$$/fd/" + std::to_string(fd) +
                                                       " ] && echo leaked || echo clean\n"
                                                       "[ -e /proc/$$/fd/1 ] && echo stdout\n");
  SubprocessOptions o;
  o.stdout_file = dir / "out";
  o.stderr_file = dir / "err";
  const SubprocessResult r = run_subprocess({script.string()}, StopToken::after(30), o);
  ::close(fd);
  ASSERT_TRUE(r.exited) << r.start_error;
  EXPECT_EQ(read_file(dir / "out"), "clean\nstdout\n");
#else
  GTEST_SKIP() << "needs glibc 2.34+ (posix_spawn_file_actions_addclosefrom_np)";
#endif
}

// ---- status mapping with stand-in planners ------------------------------------

ExternalPlanner stand_in(PlannerPreset preset, const std::filesystem::path& script, const PddlVocabulary& v) {
  ExternalPlannerOptions o;
  o.preset = preset;
  o.command = script.string();
  o.vocabulary = v;
  o.grace_seconds = 0.2;
  return ExternalPlanner(o);
}

TEST(ExternalPlanner, SolvedUnsolvableTimeoutAndErrorFromWhatThePlannerDoes) {
  TempDir dir;
  const TaskModel m = test::doughnut_model();
  const PddlVocabulary v = test::doughnut_vocabulary();
  const PddlNames names = make_pddl_names(m, v);
  const PlannerResult best = EmbeddedPlanner().solve(m, StopToken::after(10));
  ASSERT_EQ(best.status, PlanStatus::solved);
  test::write_text(dir / "good.plan", "; Plan found\n" + write_timed_plan(best.plan, names));
  // The planner sees the files it is given: check them from the stand-in too.
  const auto popf = write_script(dir / "popf.sh",
                                 "grep -q '(define (domain turtlebot_demo)' \"$1\" || exit 9\n"
                                 "grep -q '(robot_at kenny wp0)' \"$2\" || exit 9\n"
                                 "echo 'Resorting to best-first search'\necho ';;;; Solution Found'\n"
                                 "cat " +
                                     (dir / "good.plan").string() + "\n");
  PlannerResult r = stand_in(PlannerPreset::popf, popf, v).solve(m, StopToken::after(10));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_NEAR(r.plan.duration, best.plan.duration, 1e-6);
  EXPECT_TRUE(validate_plan(m, r.plan).valid);

  // Several improving plans: the last is taken (here the optimum after a worse one).
  const std::string worse = "0.000: (goto_waypoint kenny wp0 wp4)  [" + pddl_number(m.travel_time(0, 4)) + "]\n";
  const auto anytime =
      write_script(dir / "anytime.sh", "echo ';;;; Solution Found'\necho '" + worse +
                                           "'\necho ';;;; Solution Found'\ncat " + (dir / "good.plan").string() + "\n");
  r = stand_in(PlannerPreset::optic, anytime, v).solve(m, StopToken::after(10));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_NEAR(r.plan.duration, best.plan.duration, 1e-6);

  const auto unsolvable =
      write_script(dir / "unsolvable.sh", "echo ';; Problem unsolvable!'\necho '; Time 0.01'\nexit 1\n");
  r = stand_in(PlannerPreset::popf, unsolvable, v).solve(m, StopToken::after(10));
  EXPECT_EQ(r.status, PlanStatus::unsolvable) << r.message;
  EXPECT_NE(r.message.find(";; Problem unsolvable!"), std::string::npos) << r.message;

  const auto slow = write_script(dir / "slow.sh", "echo 'Resorting to best-first search'\nsleep 1000 &\nwait\n");
  Stopwatch clock;
  r = stand_in(PlannerPreset::popf, slow, v).solve(m, StopToken::after(0.4));
  EXPECT_EQ(r.status, PlanStatus::timeout) << r.message;
  EXPECT_LT(clock.seconds(), 3.0);

  // A complete plan printed before the kill still counts (validated).
  const auto late = write_script(dir / "late.sh", "cat " + (dir / "good.plan").string() + "\nsleep 1000 &\nwait\n");
  r = stand_in(PlannerPreset::optic, late, v).solve(m, StopToken::after(0.4));
  EXPECT_EQ(r.status, PlanStatus::solved) << r.message;

  const auto crash =
      write_script(dir / "crash.sh", "echo 'parsing...'\necho 'Error: cannot parse domain at line 3' >&2\nexit 3\n");
  r = stand_in(PlannerPreset::popf, crash, v).solve(m, StopToken::after(10));
  EXPECT_EQ(r.status, PlanStatus::error);
  EXPECT_NE(r.message.find("exit code 3: Error: cannot parse domain at line 3"), std::string::npos) << r.message;

  // A plan that breaks the model is an error naming why, never a solution.
  const auto liar = write_script(dir / "liar.sh", "echo '0.000: (goto_waypoint kenny wp0 wp1)  [0.100]'\n");
  r = stand_in(PlannerPreset::popf, liar, v).solve(m, StopToken::after(10));
  EXPECT_EQ(r.status, PlanStatus::error);
  EXPECT_NE(r.message.find("plan rejected by the validator"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("differs from the travel time"), std::string::npos) << r.message;

  // The planner's own CPU limit (ulimit -t) is capacity, like a timeout.
  const auto cpu = write_script(dir / "cpu.sh", "echo 'Resorting to best-first search'\nkill -XCPU $$\n");
  r = stand_in(PlannerPreset::popf, cpu, v).solve(m, StopToken::after(10));
  EXPECT_EQ(r.status, PlanStatus::timeout) << r.message;
  EXPECT_NE(r.message.find("CPU time limit"), std::string::npos) << r.message;

  const auto silent = write_script(dir / "silent.sh", "exit 0\n");
  r = stand_in(PlannerPreset::popf, silent, v).solve(m, StopToken::after(10));
  EXPECT_EQ(r.status, PlanStatus::error);
  EXPECT_NE(r.message.find("finished without a plan"), std::string::npos) << r.message;

  r = stand_in(PlannerPreset::popf, dir / "no-such-planner", v).solve(m, StopToken::after(10));
  EXPECT_EQ(r.status, PlanStatus::error);
  EXPECT_NE(r.message.find("cannot run"), std::string::npos) << r.message;

  const auto killed = write_script(dir / "segv.sh", "kill -SEGV $$\n");
  r = stand_in(PlannerPreset::popf, killed, v).solve(m, StopToken::after(10));
  EXPECT_EQ(r.status, PlanStatus::error);
  EXPECT_NE(r.message.find("signal 11"), std::string::npos) << r.message;
}

TEST(ExternalPlanner, EachCallRunsInAPrivateDirectoryThatIsGoneAfterwards) {
  TempDir dir;
  const TaskModel m = test::doughnut_model();
  const PddlVocabulary v = test::doughnut_vocabulary();
  const PlannerResult best = EmbeddedPlanner().solve(m, StopToken::after(10));
  ASSERT_EQ(best.status, PlanStatus::solved);
  test::write_text(dir / "good.plan", write_timed_plan(best.plan, make_pddl_names(m, v)));
  // The stand-in notes where it runs, that folder's mode and owner and what is in it, then
  // answers, overruns its limit with a child, or fails.
  const std::string note = "d=$(dirname \"$1\")\necho \"$d\" > " + (dir / "where").string() +
                           "\nstat -c '%a %u' \"$d\" >> " + (dir / "where").string() +
                           "\nls \"$d\" | tr '\\n' ' ' >> " + (dir / "where").string() + "\n";
  const std::vector<std::tuple<std::string, std::string, PlanStatus>> cases = {
      {"solved", "cat " + (dir / "good.plan").string() + "\n", PlanStatus::solved},
      {"timeout", "sleep 1000 &\necho $! > " + (dir / "child").string() + "\nwait\n", PlanStatus::timeout},
      {"error", "echo 'bad domain' >&2\nexit 3\n", PlanStatus::error},
  };
  for (const auto& [name, body, status] : cases) {
    SCOPED_TRACE(name);
    std::filesystem::remove(dir / "where");
    const auto script = write_script(dir / (name + ".sh"), note + body);
    const PlannerResult r = stand_in(PlannerPreset::popf, script, v).solve(m, StopToken::after(0.6));
    EXPECT_EQ(r.status, status) << r.message;
    std::ifstream in(dir / "where");
    std::string folder, mode, owner, listing;
    ASSERT_TRUE(std::getline(in, folder));
    in >> mode >> owner;
    in.ignore();
    std::getline(in, listing);
    EXPECT_EQ(mode, "700") << folder;
    EXPECT_EQ(owner, std::to_string(::getuid()));
    EXPECT_EQ(std::filesystem::path(folder).parent_path(),
              (std::filesystem::temp_directory_path() / "x").parent_path());
    EXPECT_NE(listing.find("domain.pddl"), std::string::npos) << listing;
    EXPECT_NE(listing.find("problem.pddl"), std::string::npos) << listing;
    EXPECT_FALSE(std::filesystem::exists(folder)) << folder << " was left behind";
    if (name == "timeout") {
      const pid_t child = read_pid(dir / "child");
      ASSERT_GT(child, 0);
      EXPECT_FALSE(alive(child)) << "the planner's child outlived the call";
    }
  }
}

TEST(ExternalPlanner, FastDownwardExitCodesAndPlanFiles) {
  TempDir dir;
  const TaskModel m = test::doughnut_model();
  const PddlVocabulary v = test::doughnut_vocabulary();
  const PddlNames names = make_pddl_names(m, v);
  const PlannerResult best = EmbeddedPlanner().solve(m, StopToken::after(10));
  std::string sas;
  for (const PlanStep& s : best.plan.steps)
    sas += s.kind == PlanStep::Kind::go
               ? "(goto_waypoint kenny " + names.waypoints[s.from] + " " + names.waypoints[s.to] + ")\n"
               : "(inspect_doughnut kenny " + names.waypoints[s.to] + " " + names.objects[s.activity] +
                     " order_0 n0 n1)\n";
  test::write_text(dir / "sas", sas + "; cost = 1234 (general cost)\n");
  // argv: --plan-file PLAN DOMAIN PROBLEM --search ...; an anytime search writes PLAN.1, PLAN.2.
  const auto fd = write_script(dir / "fd.sh",
                               "[ \"$1\" = --plan-file ] || exit 36\n"
                               "grep -q '(:action goto_waypoint' \"$3\" || exit 36\n"
                               "grep -q 'order_count' \"$4\" || exit 36\n"  // "2 of 3": counters
                               "echo '(goto_waypoint kenny wp0 wp4)' > \"$2.1\"\n"
                               // Logs beside the plans are not plans.
                               "echo 'search log' > planner.log\necho 'x' > plan.2.bak\n"
                               "cp " +
                                   (dir / "sas").string() + " \"$2.2\"\necho 'Solution found.'\n");
  PlannerResult r = stand_in(PlannerPreset::fast_downward, fd, v).solve(m, StopToken::after(10));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_NEAR(r.plan.duration, best.plan.duration, 1e-6);

  for (const auto& [code, status] : {std::pair{12, PlanStatus::unsolvable}, std::pair{11, PlanStatus::unsolvable},
                                     std::pair{10, PlanStatus::unsolvable}, std::pair{23, PlanStatus::timeout},
                                     std::pair{22, PlanStatus::timeout}, std::pair{31, PlanStatus::error}}) {
    const auto s = write_script(dir / ("fd" + std::to_string(code) + ".sh"),
                                "echo 'translating'\nexit " + std::to_string(code) + "\n");
    r = stand_in(PlannerPreset::fast_downward, s, v).solve(m, StopToken::after(10));
    EXPECT_EQ(r.status, status) << code << ": " << r.message;
  }
  const auto stopped = write_script(dir / "stopped.sh", "echo 'Search stopped without finding a solution.'\nexit 12\n");
  r = stand_in(PlannerPreset::fast_downward, stopped, v).solve(m, StopToken::after(10));
  EXPECT_EQ(r.status, PlanStatus::unsolvable);
  EXPECT_NE(r.message.find("Search stopped without finding a solution."), std::string::npos) << r.message;
}

TEST(ExternalPlanner, LpgPlanFilesWithTheirHeaderAreRead) {
  TempDir dir;
  const TaskModel m = test::doughnut_model();
  const PddlVocabulary v = test::doughnut_vocabulary();
  const PlannerResult best = EmbeddedPlanner().solve(m, StopToken::after(10));
  // LPG-td's form: comment header, a bare "Time" line, upper case, [D:duration; C:cost].
  std::string lpg = "; Version LPG-td-1.4\n; Seed 4242\n; Quality 3.00\n\nTime 0.02\n\n";
  const PddlNames names = make_pddl_names(m, v);
  for (const PlanStep& s : best.plan.steps) {
    char line[256];
    const std::string action =
        s.kind == PlanStep::Kind::go
            ? "GOTO_WAYPOINT KENNY " + names.waypoints[s.from] + " " + names.waypoints[s.to]
            : "INSPECT_DOUGHNUT KENNY " + names.waypoints[s.to] + " " + names.objects[s.activity] + " ORDER_0";
    std::snprintf(line, sizeof line, "%.4f:   (%s) [D:%.4f; C:0.1000]\n", s.start, action.c_str(), s.duration);
    lpg += line;
  }
  test::write_text(dir / "lpg.sol", lpg);
  // argv: -o DOMAIN -f PROBLEM -out PLAN -n 1; it writes PLAN_1.SOL.
  const auto script = write_script(dir / "lpg.sh", "[ \"$5\" = -out ] || exit 2\ncp " + (dir / "lpg.sol").string() +
                                                       " \"$6_1.SOL\"\necho 'Plan computed:'\n");
  const PlannerResult r = stand_in(PlannerPreset::lpg, script, v).solve(m, StopToken::after(10));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_NEAR(r.plan.duration, best.plan.duration, 1e-6);
}

TEST(ExternalPlanner, CustomTemplatesAndScenarioSettings) {
  TempDir dir;
  const TaskModel m = test::doughnut_model();
  const PddlVocabulary v = test::doughnut_vocabulary();
  const PlannerResult best = EmbeddedPlanner().solve(m, StopToken::after(10));
  test::write_text(dir / "good.plan", write_timed_plan(best.plan, make_pddl_names(m, v)));
  // A custom planner writing its plan to {plan}, reading the numeric flavour.
  const auto s = write_script(dir / "mine.sh",
                              "grep -q ':fluents' \"$2\" || exit 5\ncp " + (dir / "good.plan").string() + " \"$4\"\n");
  // The scenario's planner: section, read into typed options.
  const auto scenario = [&](const std::string& planner) {
    return parse_scenario(
        "map: m.yaml\nrobot: {start: [0, 0]}\nactivities: [{plugin: ring}]\n"
        "task: {groups: [{activities: [a]}]}\n" +
            planner,
        dir / "s.yaml");
  };
  const Scenario sc =
      scenario("planner: {external: custom, command: '" + s.string() +
               " --domain {domain} --plan {plan}', options: {pddl: numeric, grace: 0.1, keep_files: kept}}\n");
  EXPECT_EQ(sc.run.planner.kind, PlannerKind::external);
  EXPECT_EQ(sc.run.planner.keep_dir, dir / "kept");
  std::unique_ptr<Planner> p = make_planner(sc.run.planner, v, "s.yaml");
  EXPECT_EQ(p->name(), "custom");
  const PlannerResult r = p->solve(m, StopToken::after(10));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  // Numeric plans are timed by the model (ENHSP prints step numbers, not times).
  EXPECT_NEAR(r.plan.duration, best.plan.duration, 1e-6);
  EXPECT_TRUE(std::filesystem::exists(dir / "kept" / "call-1" / "domain.pddl"));
  EXPECT_TRUE(std::filesystem::exists(dir / "kept" / "call-1" / "plan"));

  for (const auto& [yaml, needle] :
       {std::pair{std::string("{pddl: fancy}"), std::string("s.yaml: planner.options.pddl: expected temporal")},
        std::pair{std::string("{speed: 2}"), std::string("planner.options.speed: unknown field")}}) {
    try {
      scenario("planner: {external: custom, command: 'x {domain}', options: " + yaml + "}\n");
      FAIL() << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  PlannerOptions po;
  po.kind = PlannerKind::external;
  po.preset = PlannerPreset::custom;
  po.command = "run {nope}";
  EXPECT_THROW(make_planner(po, v, "s.yaml"), Error);
  po.preset = PlannerPreset::popf;
  po.command = "";
  EXPECT_THROW(make_planner(po, v, "s.yaml"), Error);
  po.kind = PlannerKind::embedded;
  EXPECT_EQ(make_planner(po, v, "s.yaml")->name(), "embedded");
}

// ---- the recorded runs, replayed ------------------------------------------------

struct Recorded {
  PddlTask task;
  PddlVocabulary vocabulary;
};

Recorded recorded(const std::filesystem::path& problem, const std::filesystem::path& domain) {
  Recorded r{model_from_pddl(load_pddl_domain(domain.string()), load_pddl_problem(problem.string()), problem.string()),
             {}};
  r.vocabulary.robot = r.task.names.robot;
  for (std::size_t a = 0; a < r.task.model.activities.size(); ++a)
    r.vocabulary.actions.push_back(r.task.names.actions[r.task.names.action_of[a]].action);
  return r;
}

TEST(ExternalPlanner, RecordedPopfRunsMapToTheirStatus) {
  TAWS_REQUIRE_PLANNER_OUTPUTS();
  TempDir dir;
  const auto popf = test::planner_outputs_dir() / "popf";
  const auto domain = test::robis_dir() / "domain_turtlebot_demo.pddl";
  // Replays: what POPF printed, how it ended (the `timeout 30` kill becomes our deadline).
  const std::vector<std::tuple<std::string, std::string, PlanStatus>> runs = {
      {"house02v03", "exit 0", PlanStatus::solved},
      {"house08v02_small", "exit 0", PlanStatus::solved},
      {"house08v02_mid", "sleep 1000 &\nwait", PlanStatus::timeout},
      // As recorded: `timeout 30 popf ...` ended it with exit status 124.
      {"house08v02_mid", "exit 124", PlanStatus::timeout},
      {"house03v01_unsolvable", "exit 1", PlanStatus::unsolvable},
  };
  std::size_t replay = 0;
  for (const auto& [name, ending, status] : runs) {
    SCOPED_TRACE(name + ": " + ending);
    const Recorded rec = recorded(popf / (name + ".problem.pddl"), domain);
    const auto script = write_script(dir / (name + std::to_string(++replay) + ".sh"),
                                     "cat " + (popf / (name + ".stdout")).string() + "\n" + ending + "\n");
    const PlannerResult r =
        stand_in(PlannerPreset::popf, script, rec.vocabulary).solve(rec.task.model, StopToken::after(0.8));
    EXPECT_EQ(r.status, status) << r.message;
    if (r.status == PlanStatus::solved) {
      EXPECT_TRUE(validate_plan(rec.task.model, r.plan).valid);
    }
  }
}

TEST(ExternalPlanner, TheRecordedFastDownwardRunIsSolved) {
  TAWS_REQUIRE_PLANNER_OUTPUTS();
  TempDir dir;
  const auto fd = test::planner_outputs_dir() / "fast-downward";
  const Recorded rec = recorded(fd / "house08v02_classical.problem.pddl",
                                test::planner_outputs_dir() / "domain_turtlebot_demo_classical.pddl");
  const auto script =
      write_script(dir / "fd.sh", "cp " + (fd / "house08v02_classical.sas_plan").string() + " \"$2\"\ncat " +
                                      (fd / "house08v02_classical.stdout").string() + "\n");
  const PlannerResult r =
      stand_in(PlannerPreset::fast_downward, script, rec.vocabulary).solve(rec.task.model, StopToken::after(10));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.message;
  EXPECT_NEAR(r.plan.duration, 16.63, 1e-4);
}

}  // namespace
}  // namespace taws
