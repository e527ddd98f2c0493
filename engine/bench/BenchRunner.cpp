#include "taws/bench/BenchRunner.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "taws/anytime/Baselines.h"
#include "taws/core/Error.h"
#include "taws/core/Files.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"
#include "taws/core/Parse.h"
#include "taws/core/Stopwatch.h"
#include "taws/core/Yaml.h"
#include "taws/pddl/PddlExport.h"
#include "taws/pipeline/Approach.h"
#include "taws/pipeline/Workspace.h"
#include "taws/planners/EmbeddedPlanner.h"
#include "taws/planners/ExternalPlanner.h"
#include "taws/scenario/RobisConverter.h"
#include "taws/scenario/Scenario.h"

namespace taws {

namespace {

// How often the sweep polls its child and redraws the progress bar.
constexpr auto kPollInterval = std::chrono::milliseconds(20);
constexpr double kRedrawSeconds = 0.25;
// Without a terminal, a progress line every this fraction of the sweep.
constexpr double kLogFraction = 0.1;
// Exit codes of a run process.
constexpr int kChildFailed = 3;
constexpr int kChildOrphaned = 4;
// Fault injection for the harness's own tests: TAWS_BENCH_FAULT=crash:APPROACH:PROBLEM
// makes that run abort, hang:APPROACH:PROBLEM makes it sleep past its limit
// (several, separated by commas).
constexpr const char* kFaultVariable = "TAWS_BENCH_FAULT";

constexpr const char* kMapName = "simple_house";

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t next = text.find(sep, pos);
    out.push_back(trim(text.substr(pos, next == std::string::npos ? std::string::npos : next - pos)));
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return out;
}

int parse_int(const std::string& s, const std::string& option, const std::string& text) {
  const std::optional<std::int64_t> v = parse_integer(s);
  if (!v || *v < 0 || *v > 1000000) {
    throw Error(option + ": expected non-negative integers and ranges like 1-40 or 1,3,7-9, got '" + text + "'");
  }
  return static_cast<int>(*v);
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

std::string join_numbers(const std::vector<double>& v) {
  std::vector<std::string> parts;
  for (double x : v) parts.push_back(format_double(x));
  return join(parts, ",");
}

std::string join_ints(const std::vector<int>& v) {
  std::vector<std::string> parts;
  for (int x : v) parts.push_back(std::to_string(x));
  return join(parts, ",");
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::filesystem::path objects_file(const std::filesystem::path& dataset, const ProblemId& p) {
  return dataset / "object_config" / (p.name() + ".yaml");
}

std::filesystem::path problem_file(const std::filesystem::path& dataset, const ProblemId& p) {
  return dataset / "pddl_problems" / ("problem_1goal_" + p.name() + ".yaml.pddl");
}

std::string clock_text(double seconds) {
  if (!(seconds >= 0 && seconds < 1e12)) return "?";
  const long long s = std::llround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s / 60) % 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%llds", s);
  return buf;
}

// The sweep's progress on stderr: a redrawn bar with ETA on a terminal, a line
// every tenth of the sweep otherwise.
class SweepProgress {
 public:
  SweepProgress(std::size_t total, std::size_t skipped, bool enabled)
      : total_(total), skipped_(skipped), tty_(enabled && Progress::enabled()), enabled_(enabled) {}
  ~SweepProgress() { clear(); }

  void running(const BenchJob& job, double run_seconds) {
    if (!tty_ || redraw_.seconds() < kRedrawSeconds) return;
    redraw_.restart();
    draw(job.approach + " " + job.problem.name(), run_seconds);
  }
  void finished(double run_seconds) {
    ++done_;
    run_total_ += run_seconds;
    const double fraction = double(done_ + skipped_) / double(std::max<std::size_t>(1, total_));
    if (!tty_ && enabled_ && log_level() >= LogLevel::warning && fraction >= next_log_) {
      while (next_log_ <= fraction) next_log_ += kLogFraction;
      std::fprintf(stderr, "taws: bench: %zu/%zu runs (%zu skipped), elapsed %s, eta %s\n", done_ + skipped_, total_,
                   skipped_, clock_text(clock_.seconds()).c_str(), clock_text(eta()).c_str());
    }
  }
  void clear() {
    if (!tty_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }

 private:
  double eta() const {
    const std::size_t left = total_ - std::min(total_, done_ + skipped_);
    return done_ ? run_total_ / double(done_) * double(left) : NAN;
  }
  void draw(const std::string& label, double run_seconds) {
    constexpr int kWidth = 24;
    const std::size_t finished = done_ + skipped_;
    const double fraction = double(finished) / double(std::max<std::size_t>(1, total_));
    std::string bar(static_cast<std::size_t>(fraction * kWidth), '#');
    bar.resize(kWidth, '.');
    // The run in progress counts as half done for the estimate.
    const double left = double(total_ - std::min(total_, finished)) - 0.5;
    const double mean = done_ ? run_total_ / double(done_) : NAN;
    const double eta = done_ ? std::max(0.0, mean * left) : NAN;
    std::fprintf(stderr, "\r\033[Kbench [%s] %zu/%zu  %s %s  elapsed %s  eta %s", bar.c_str(), finished, total_,
                 label.c_str(), clock_text(run_seconds).c_str(), clock_text(clock_.seconds()).c_str(),
                 clock_text(eta).c_str());
    std::fflush(stderr);
  }

  std::size_t total_, skipped_, done_ = 0;
  double run_total_ = 0.0;
  double next_log_ = kLogFraction;
  bool tty_, enabled_;
  Stopwatch clock_, redraw_;
};

// The scenario text with `roadmap:` keys replaced ("key=value,key=value");
// parse_scenario then checks them like any scenario field.
std::string with_roadmap_overrides(const std::string& text, const std::string& overrides) {
  YAML::Node root = load_yaml_text(text);
  for (const std::string& item : split(overrides, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw Error("--roadmap: expected key=value pairs separated by commas (e.g. min_separation=0.25), got '" +
                  overrides + "'");
    }
    root["roadmap"][trim(item.substr(0, eq))] = trim(item.substr(eq + 1));
  }
  YAML::Emitter out;
  out << root;
  return out.c_str();
}

Scenario problem_scenario(const BenchConfig& c, const ProblemId& p) {
  RobisInputs in;
  in.map = c.dataset / "maps" / (std::string(kMapName) + ".yaml");
  in.objects = objects_file(c.dataset, p);
  in.problem = problem_file(c.dataset, p);
  in.prefs = c.prefs;
  in.start = c.start;
  const std::filesystem::path scenario_file = c.dataset / (p.name() + ".scenario.yaml");
  std::string text = convert_robis(in, c.dataset);
  if (!c.roadmap.empty()) text = with_roadmap_overrides(text, c.roadmap);
  Scenario sc = parse_scenario(text, scenario_file);
  sc.run.anytime.time_limit = c.time_limit;
  sc.run.anytime.call_limit = c.call_limit;
  sc.run.sampler.seed = c.seed;
  return sc;
}

SolutionRow solution_row(const Workspace& ws, const BenchJob& job, const Solution& s, std::size_t index) {
  SolutionRow r;
  r.approach = job.approach;
  r.problem = job.problem.name();
  r.index = static_cast<int>(index);
  r.seconds = s.seconds;
  r.duration = s.plan.duration;
  r.penalty = s.plan.penalty;
  r.distance = travel_distance(ws.space(), s.plan);
  r.waypoints =
      static_cast<long long>(s.configs.empty() ? s.nodes.size() : s.configs.size() / ws.roadmap().dimension());
  r.call = static_cast<long long>(s.call);
  r.hard_violations = static_cast<long long>(hard_violations(ws.space(), s));
  return r;
}

void maybe_inject_fault(const BenchJob& job) {
  const char* fault = std::getenv(kFaultVariable);
  if (!fault) return;
  const std::string key = ":" + job.approach + ":" + job.problem.name();
  for (const std::string& f : split(fault, ',')) {
    if (f == "crash" + key) std::abort();
    if (f == "hang" + key) {
      while (true) std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
}

// The child: one run, then _exit (no destructors of the parent's state, no atexit handlers).
[[noreturn]] void child_main(const BenchConfig& c, const BenchJob& job, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed sweep takes its run with it
  if (::getppid() != parent) ::_exit(kChildOrphaned);
  std::signal(SIGINT, SIG_IGN);  // the sweep decides what an interrupt means
  std::signal(SIGTERM, SIG_DFL);
  if (!c.verbose) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
      ::close(null);
    }
  }
  int code = 0;
  try {
    std::unique_ptr<tbb::global_control> threads;
    if (c.threads > 0)
      threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, c.threads);
    maybe_inject_fault(job);
    ResultsDb db(c.out);
    run_job(c, job, db);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taws: bench: %s %s: %s\n", job.approach.c_str(), job.problem.name().c_str(), e.what());
    code = kChildFailed;
  } catch (...) {
    code = kChildFailed;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(code);
}

bool finished_status(const std::string& status, bool retry_failed) {
  if (status == kRunRunning) return false;
  return !retry_failed || status == kRunDone;
}

}  // namespace

std::string ProblemId::name() const {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%02ddoughnuts_variant%02d", kMapName, doughnuts, variant);
  return buf;
}

std::vector<int> parse_int_list(const std::string& text, const std::string& option) {
  std::vector<int> out;
  for (const std::string& part : split(text, ',')) {
    const std::size_t dash = part.find('-');
    if (dash == std::string::npos) {
      out.push_back(parse_int(part, option, text));
      continue;
    }
    const int lo = parse_int(trim(part.substr(0, dash)), option, text);
    const int hi = parse_int(trim(part.substr(dash + 1)), option, text);
    if (hi < lo) throw Error(option + ": range '" + part + "' runs backwards");
    for (int v = lo; v <= hi; ++v) out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  for (const std::string& part : split(text, ',')) {
    const std::optional<double> v = parse_finite(part);
    if (!v || !(*v > 0)) {
      throw Error(option + ": expected positive numbers separated by commas (e.g. 5,10,60), got '" + text + "'");
    }
    if (!out.empty() && *v <= out.back()) throw Error(option + ": expected ascending numbers, got '" + text + "'");
    out.push_back(*v);
  }
  return out;
}

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw Error("--shard: expected I/N (e.g. 0/4), got '" + text + "'");
  const int i = parse_int(trim(text.substr(0, slash)), "--shard", text);
  const int n = parse_int(trim(text.substr(slash + 1)), "--shard", text);
  if (n < 1 || i >= n) throw Error("--shard: expected 0 <= I < N, got '" + text + "'");
  return {std::size_t(i), std::size_t(n)};
}

std::filesystem::path resolve_dataset(const std::filesystem::path& dir) {
  const std::string map = std::string("maps/") + kMapName + ".yaml";
  if (std::filesystem::exists(dir / map)) return std::filesystem::absolute(dir);
  if (std::filesystem::exists(dir / "robis" / map)) return std::filesystem::absolute(dir / "robis");
  throw Error("--dataset: '" + dir.string() + "' holds no ROB-IS dataset (expected " + map + " in it or in robis/)");
}

std::filesystem::path resolve_prefs(const std::filesystem::path& dataset, const std::string& text) {
  if (text.empty() || text == "none") return {};
  const std::filesystem::path p(text);
  if (std::filesystem::exists(p)) return std::filesystem::absolute(p);
  if (std::filesystem::exists(dataset / "prefs" / p)) return dataset / "prefs" / p;
  throw Error("--prefs: no file '" + text + "' (neither a path nor a name under " + (dataset / "prefs").string() + ")");
}

std::string prefs_kind(const std::filesystem::path& prefs) {
  if (prefs.empty()) return "none";
  YAML::Node y;
  try {
    y = load_yaml_text(read_file(prefs, input_limit::yaml));
  } catch (const YAML::Exception& e) {
    fail(prefs.string(), "", "invalid YAML: " + e.msg);
  }
  const auto count = [&](const char* key) { return y.IsMap() && y[key] && y[key].IsSequence() ? y[key].size() : 0; };
  const bool hard = count("hard_prefs") > 0, soft = count("soft_prefs") > 0;
  return hard && soft ? "hard+soft" : hard ? "hard" : soft ? "soft" : "none";
}

void validate(const BenchConfig& c) {
  if (c.approaches.empty()) throw Error("--approaches: expected at least one of taws, fwpg, pprm, reference");
  std::set<std::string> seen;
  for (const std::string& a : c.approaches) {
    if (!parse_approach(a)) {
      throw Error("--approaches: unknown approach '" + a + "' (expected taws, fwpg, pprm or reference)");
    }
    if (!seen.insert(a).second) throw Error("--approaches: '" + a + "' is listed twice");
  }
  if (c.planner != "embedded") {
    if (!parse_planner_preset(c.planner)) {
      throw Error("--planner: expected embedded, popf, optic, lpg, fast-downward, enhsp or custom, got '" + c.planner +
                  "'");
    }
    if (c.planner_command.empty()) {
      throw Error("--planner-command: expected the binary or command template of the '" + c.planner + "' planner");
    }
  } else if (!c.planner_command.empty()) {
    throw Error("--planner-command: needs an external planner (--planner popf, ...)");
  }
  if (!(c.time_limit > 0) || !std::isfinite(c.time_limit))
    throw Error("--time-limit: expected a positive number of seconds");
  if (!(c.call_limit > 0) || !std::isfinite(c.call_limit))
    throw Error("--call-limit: expected a positive number of seconds");
  if (c.problems.empty()) throw Error("--problems: expected at least one problem size");
  if (c.variants.empty()) throw Error("--variants: expected at least one variant");
  if (c.start.size() != 2) throw Error("--start: expected X,Y");
  if (c.shard_count == 0 || c.shard_index >= c.shard_count) throw Error("--shard: expected 0 <= I < N");
  if (c.out.empty()) throw Error("--out: expected the results database file");
  if (!(c.overrun_margin >= 0) || !(c.overrun_fraction >= 0)) throw Error("--overrun-margin: expected seconds >= 0");
  const std::filesystem::path map = c.dataset / "maps" / (std::string(kMapName) + ".yaml");
  if (!std::filesystem::exists(map)) fail(map.string(), "", "missing: not a ROB-IS dataset");
  for (int nn : c.problems) {
    for (int vv : c.variants) {
      const ProblemId p{nn, vv};
      if (!std::filesystem::exists(objects_file(c.dataset, p))) {
        fail(objects_file(c.dataset, p).string(), "",
             "missing: --problems/--variants name a problem the dataset lacks");
      }
      if (!std::filesystem::exists(problem_file(c.dataset, p))) {
        fail(problem_file(c.dataset, p).string(), "",
             "missing: --problems/--variants name a problem the dataset lacks");
      }
    }
  }
  if (!c.prefs.empty() && !std::filesystem::exists(c.prefs)) fail(c.prefs.string(), "", "missing preference file");
  // The first problem must convert (a bad --roadmap key or value is named here, not in every run).
  problem_scenario(c, ProblemId{c.problems.front(), c.variants.front()});
}

std::vector<BenchJob> all_jobs(const BenchConfig& c) {
  std::vector<BenchJob> out;
  for (int nn : c.problems)
    for (int vv : c.variants)
      for (const std::string& a : c.approaches) out.push_back({a, ProblemId{nn, vv}});
  return out;
}

std::vector<BenchJob> shard_jobs(const std::vector<BenchJob>& jobs, std::size_t index, std::size_t count) {
  // Job `position` of problem `problem` (in the canonical order) goes to shard
  // (problem + position) mod count: every shard gets a like share of every
  // approach. (Job i mod count would hand all PPRM runs, which always take the
  // whole time limit, to one shard whenever count divides the approach count.)
  std::vector<BenchJob> out;
  std::size_t problem = 0, position = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (i > 0) {
      const bool same = jobs[i].problem.doughnuts == jobs[i - 1].problem.doughnuts &&
                        jobs[i].problem.variant == jobs[i - 1].problem.variant;
      position = same ? position + 1 : 0;
      problem += same ? 0 : 1;
    }
    if ((problem + position) % count == index) out.push_back(jobs[i]);
  }
  return out;
}

std::map<std::string, std::string> sweep_meta(const BenchConfig& c) {
  return {{"time_limit", format_double(c.time_limit)},
          {"call_limit", format_double(c.call_limit)},
          {"prefs", c.prefs.empty() ? std::string("none") : c.prefs.filename().string()},
          {"prefs_kind", prefs_kind(c.prefs)},
          {"planner", c.planner},
          {"planner_command", c.planner_command.empty() ? std::string("none") : c.planner_command},
          {"start", join_numbers(c.start)},
          {"roadmap", c.roadmap.empty() ? std::string("converter default") : c.roadmap},
          {"seed", std::to_string(c.seed)}};
}

void run_job(const BenchConfig& c, const BenchJob& job, ResultsDb& db) {
  const Stopwatch wall;
  RunRow row;
  row.approach = job.approach;
  row.problem = job.problem.name();
  row.doughnuts = job.problem.doughnuts;
  row.variant = job.problem.variant;
  row.host = host_name();
  row.worker = c.worker;
  if (const auto earlier = db.run(row.approach, row.problem)) {
    row.attempt = earlier->attempt;
    row.started_at = earlier->started_at;
  }
  if (row.started_at.empty()) row.started_at = utc_now();
  try {
    const Approach approach = *parse_approach(job.approach);  // validate() checked it
    Workspace ws(problem_scenario(c, job.problem).run, {}, WorkspaceOptions{false});
    row.roadmap_nodes = static_cast<long long>(ws.roadmap().size());
    row.roadmap_seconds = ws.phases().roadmap + ws.phases().apsp;
    PlannerOptions po;
    if (c.planner != "embedded") {
      po.kind = PlannerKind::external;
      po.preset = *parse_planner_preset(c.planner);  // validate() checked it
      po.command = resolve_planner_command(po.preset, c.planner_command, std::filesystem::current_path());
    }
    const std::unique_ptr<Planner> planner = make_planner(po, ws.pddl_vocabulary(), "--planner");
    // The anytime trace goes to the database as it is found (an overrun keeps
    // it): the first solution and every one better than all before it (SPEC §7
    // order). PPRM finds a plan on most of its thousands of iterations; the
    // others change no checkpoint and are only counted (runs.solutions).
    std::size_t seen = 0;
    std::optional<Plan> incumbent;
    const bool preferences = ws.has_preferences();
    const auto flush = [&](const AnytimeResult& r) {
      for (; seen < r.solutions.size(); ++seen) {
        const Solution& s = r.solutions[seen];
        if (incumbent && !better_solution(s.plan, *incumbent, preferences)) continue;
        incumbent = s.plan;
        db.add_solution(solution_row(ws, job, s, seen));
      }
    };
    AnytimeHooks hooks;
    hooks.on_improvement = flush;
    const AnytimeResult r = run_approach(approach, ws, *planner, {}, hooks);
    flush(r);
    row.status = kRunDone;
    row.result = to_string(r.status);
    row.message = r.message;
    row.stop_reason = to_string(r.stop_reason);
    row.planner_calls = static_cast<long long>(r.calls.size());
    double waypoints = 0.0;
    for (const PlannerCall& call : r.calls) waypoints += double(call.waypoints);
    row.mean_waypoints = r.calls.empty() ? 0.0 : waypoints / double(r.calls.size());
    row.solutions = static_cast<long long>(r.solutions.size());
    if (!r.solutions.empty()) {
      const Solution& first = r.solutions.front();
      row.first_seconds = first.seconds;
      row.first_duration = first.plan.duration;
      row.first_penalty = first.plan.penalty;
    }
    if (const Solution* best = r.best_solution()) {
      const SolutionRow b = solution_row(ws, job, *best, std::size_t(r.best));
      row.best_seconds = b.seconds;
      row.best_duration = b.duration;
      row.best_penalty = b.penalty;
      row.best_distance = b.distance;
      row.best_waypoints = b.waypoints;
      row.hard_violations = b.hard_violations;
    }
    row.proven_optimal = r.proven_optimal;
  } catch (const std::exception& e) {
    row.status = kRunError;
    row.result = "error";
    row.message = e.what();
  }
  row.wall_seconds = wall.seconds();
  db.finish_run(row);
}

namespace {

// One finished run in the summary, by the status it was recorded with.
void count_run(SweepSummary& summary, const std::string& status) {
  if (status == kRunDone)
    ++summary.done;
  else if (status == kRunOverrun)
    ++summary.overrun;
  else if (status == kRunError)
    ++summary.errors;
  else
    ++summary.crashed;
}

// Records the sweep's settings in its database (which refuses those of another
// sweep) and returns the runs finished there or in `also_finished`.
std::set<std::pair<std::string, std::string>> open_sweep(const BenchConfig& c,
                                                         const std::vector<std::filesystem::path>& also_finished) {
  std::set<std::pair<std::string, std::string>> finished;
  {
    ResultsDb db(c.out);
    db.require_meta(sweep_meta(c));
    db.set_meta("dataset", c.dataset.string());
    db.set_meta("approaches", join(c.approaches, ","));
    db.set_meta("checkpoints", join_numbers(c.checkpoints));
    db.set_meta("problems", join_ints(c.problems));
    db.set_meta("variants", join_ints(c.variants));
    for (const RunRow& r : db.runs())
      if (finished_status(r.status, c.retry_failed)) finished.insert({r.approach, r.problem});
  }
  for (const auto& other : also_finished) {
    if (!std::filesystem::exists(other)) continue;
    const ResultsDb db(other, true);
    for (const RunRow& r : db.runs())
      if (finished_status(r.status, c.retry_failed)) finished.insert({r.approach, r.problem});
  }
  return finished;
}

// The job's row, recorded as running before its child starts.
RunRow begin_job(const BenchConfig& c, const BenchJob& job, const std::string& host) {
  RunRow row;
  row.approach = job.approach;
  row.problem = job.problem.name();
  row.doughnuts = job.problem.doughnuts;
  row.variant = job.problem.variant;
  row.started_at = utc_now();
  row.host = host;
  row.worker = c.worker;
  {
    // Closed before fork: a child must never inherit an open SQLite connection.
    ResultsDb db(c.out);
    db.begin_run(row);
  }
  return row;
}

// How a run's child ended, as the sweep saw it.
struct ChildEnd {
  std::string failure, message;  // failure: the status to record; empty when the child recorded its own
  bool stopped = false;          // killed because the sweep is stopping
};

// Waits for child `pid`, killing it past `wall_limit` seconds or once `stop` says so.
ChildEnd wait_for_child(pid_t pid, const Stopwatch& clock, double wall_limit, const BenchConfig& c, const BenchJob& job,
                        const StopToken& stop, SweepProgress& progress) {
  ChildEnd end;
  int status = 0;
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) break;
    if (clock.seconds() > wall_limit) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      end.failure = kRunOverrun;
      end.message = "still running after " + format_double(wall_limit) + " s (time limit " +
                    format_double(c.time_limit) + " s plus margin); killed";
      break;
    }
    if (stop.stop_requested()) {
      // Left `running`: a resumed sweep redoes it.
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      end.stopped = true;
      return end;
    }
    progress.running(job, clock.seconds());
    std::this_thread::sleep_for(kPollInterval);
  }
  if (end.failure.empty() && WIFSIGNALED(status)) {
    end.failure = kRunCrashed;
    end.message =
        std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  } else if (end.failure.empty() && WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    end.failure = kRunCrashed;
    end.message = "exited with status " + std::to_string(WEXITSTATUS(status));
  }
  return end;
}

// Records a failure the child could not, and returns the run's final status.
std::string finish_job(const BenchConfig& c, const BenchJob& job, const RunRow& row, const ChildEnd& end,
                       const Stopwatch& clock, SweepProgress& progress) {
  ResultsDb db(c.out);
  if (!end.failure.empty()) db.mark_failed(row.approach, row.problem, end.failure, end.message, clock.seconds());
  const auto now = db.run(row.approach, row.problem);
  std::string final_status = now ? now->status : std::string(kRunCrashed);
  if (final_status == kRunRunning) {
    // The child exited cleanly without its row: count it as a crash.
    db.mark_failed(row.approach, row.problem, kRunCrashed, "exited without recording its result", clock.seconds());
    final_status = kRunCrashed;
  }
  if (c.verbose && now) {
    progress.clear();
    log_info(job.approach + " " + row.problem + ": " + final_status + " " + now->result +
             (now->best_duration ? " duration " + format_double(*now->best_duration) : std::string()) + " (" +
             clock_text(clock.seconds()) + ")" + (end.failure.empty() ? "" : ": " + end.message));
  }
  return final_status;
}

}  // namespace

SweepSummary run_sweep(const BenchConfig& c, const std::vector<BenchJob>& jobs, const StopToken& stop,
                       const std::vector<std::filesystem::path>& also_finished) {
  validate(c);
  SweepSummary summary;
  summary.jobs = jobs.size();
  const std::set<std::pair<std::string, std::string>> finished = open_sweep(c, also_finished);
  std::vector<BenchJob> todo;
  for (const BenchJob& j : jobs)
    if (!finished.count({j.approach, j.problem.name()})) todo.push_back(j);
  summary.skipped = jobs.size() - todo.size();
  const double wall_limit = c.time_limit * (1.0 + c.overrun_fraction) + c.overrun_margin;
  SweepProgress progress(jobs.size(), summary.skipped, c.progress);
  const std::string host = host_name();
  for (const BenchJob& job : todo) {
    if (stop.stop_requested()) {
      summary.interrupted = true;
      break;
    }
    const RunRow row = begin_job(c, job, host);
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) child_main(c, job, parent);
    const Stopwatch clock;
    ChildEnd end;
    if (pid < 0) {
      end.failure = kRunError;
      end.message = std::string("fork failed: ") + std::strerror(errno);
    } else {
      end = wait_for_child(pid, clock, wall_limit, c, job, stop, progress);
      if (end.stopped) {
        summary.interrupted = true;
        // The child may have recorded its result just before it was killed:
        // the summary counts what the database holds.
        const auto now = ResultsDb(c.out).run(row.approach, row.problem);
        if (now && now->status != kRunRunning) count_run(summary, now->status);
        break;
      }
    }
    count_run(summary, finish_job(c, job, row, end, clock, progress));
    progress.finished(clock.seconds());
  }
  return summary;
}

}  // namespace taws
