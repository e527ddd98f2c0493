// taws bench: the paper's protocol (TAWS, FWPG, PPRM, the reference optimum)
// over the ROB-IS dataset into a resumable SQLite database; --shard for job
// arrays, an MPI mode under mpirun, --merge to join shard databases.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "bench/MpiSweep.h"
#include "cli/Commands.h"
#include "cli/Signals.h"
#include "taws/bench/BenchRunner.h"
#include "taws/core/Error.h"
#include "taws/core/Files.h"
#include "taws/core/Log.h"

namespace taws::cli {

namespace {

struct BenchOptions {
  std::string dataset, approaches = "taws,fwpg,pprm", problems = "1-40", variants = "0-9";
  double time_limit = 600.0, call_limit = 10.0, overrun_margin = 30.0;
  std::string checkpoints = "5,10,60,120,240,480,600";
  std::string prefs, planner = "embedded", planner_command, start = "6.61,5.41", out, shard, roadmap;
  std::uint64_t seed = 1;
  bool mpi = false, retry_failed = false, no_progress = false;
  std::size_t threads = 0;
  std::vector<std::string> merge;
};

int run_merge(const BenchOptions& o) {
  if (o.out.empty()) throw Error("--out: expected the database to merge into");
  require_output_dir(o.out, "--out");
  {
    // A database merged into itself would wait on its own lock; the same shard twice is a mistake too.
    RunFiles files;
    files.add_output(o.out, "--out");
    for (const std::string& f : o.merge) files.add_output(f, "--merge");
  }
  const ExclusiveLock lock(o.out, "--out");  // one writer per database, refused at once
  ResultsDb out(o.out);
  std::size_t copied = 0;
  for (const std::string& f : o.merge) copied += out.merge_from(f);
  std::cout << nlohmann::json{{"out", o.out}, {"merged_runs", copied}, {"sources", o.merge.size()}}.dump() << std::endl;
  return kExitOk;
}

int run_bench(const BenchOptions& o) {
  if (!o.merge.empty()) return run_merge(o);
  if (o.dataset.empty()) throw Error("--dataset: expected the ROB-IS dataset folder");
  if (o.out.empty()) throw Error("--out: expected the results database file");
  require_output_dir(o.out, "--out");
  BenchConfig c;
  c.dataset = resolve_dataset(o.dataset);
  c.approaches.clear();
  std::string rest = o.approaches;
  for (std::size_t pos = 0; pos <= rest.size();) {
    const std::size_t comma = rest.find(',', pos);
    c.approaches.push_back(rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  c.problems = parse_int_list(o.problems, "--problems");
  c.variants = parse_int_list(o.variants, "--variants");
  c.time_limit = o.time_limit;
  c.call_limit = o.call_limit;
  c.checkpoints = parse_number_list(o.checkpoints, "--checkpoints");
  c.prefs = resolve_prefs(c.dataset, o.prefs);
  c.planner = o.planner;
  // A path given on the command line is relative to the current directory (every run sees the same binary).
  const bool binary_path = o.planner != "custom" && o.planner_command.find('/') != std::string::npos &&
                           o.planner_command.find('{') == std::string::npos;
  c.planner_command =
      binary_path ? std::filesystem::absolute(o.planner_command).lexically_normal().string() : o.planner_command;
  c.start = parse_point(o.start, "--start");
  c.seed = o.seed;
  c.roadmap = o.roadmap;
  c.out = std::filesystem::absolute(o.out);
  {
    RunFiles files;
    files.add_input(c.prefs, "--prefs");
    if (binary_path) files.add_input(c.planner_command, "--planner-command");
    files.add_output(c.out, "--out");
  }
  c.retry_failed = o.retry_failed;
  c.verbose = log_level() >= LogLevel::info;
  c.progress = !o.no_progress;
  if (o.threads > kMaxThreads)
    throw Error("--threads: expected at most " + std::to_string(kMaxThreads) + " worker threads per run, got " +
                std::to_string(o.threads));
  c.threads = o.threads;
  c.overrun_margin = o.overrun_margin;
  if (!o.shard.empty()) {
    const auto [i, n] = parse_shard(o.shard);
    c.shard_index = i;
    c.shard_count = n;
    c.worker = "shard " + o.shard;
  }
  validate(c);
  // SIGINT / SIGTERM: the run in flight is stopped and left `running` (a
  // resumed sweep redoes it); every finished run is already in the database.
  install_stop_signals();
  const StopToken stop = process_stop().token();
  const bool mpi = o.mpi || mpi_launch_detected();
  if (mpi) {
    if (!o.shard.empty()) throw Error("--shard: not with MPI (each rank takes shard rank/size)");
#ifdef TAWS_HAVE_MPI
    return run_mpi_sweep(c, stop);
#else
    throw Error(
        "--mpi: this taws was built without MPI (install libopenmpi-dev and rebuild), and each rank would "
        "run the whole sweep");
#endif
  }
  // A second `taws bench` on this database would run every job again: refused at once.
  const ExclusiveLock lock(c.out, "--out");
  const SweepSummary s = run_sweep(c, shard_jobs(all_jobs(c), c.shard_index, c.shard_count), stop);
  std::cout << nlohmann::json{{"out", c.out.string()}, {"jobs", s.jobs},
                              {"skipped", s.skipped},  {"done", s.done},
                              {"crashed", s.crashed},  {"overrun", s.overrun},
                              {"errors", s.errors},    {"interrupted", s.interrupted}}
                   .dump()
            << std::endl;
  if (s.interrupted) {
    log_warning("interrupted; rerun the same command to resume");
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand("bench", "Run the paper's protocol (TAWS, FWPG, PPRM) into a results database");
  sub->add_option("--dataset", o->dataset, "ROB-IS dataset folder (maps/, object_config/, pddl_problems/, prefs/)");
  sub->add_option("--approaches", o->approaches, "taws, fwpg, pprm, reference (the whole-roadmap optimum)")
      ->capture_default_str();
  sub->add_option("--problems", o->problems, "Doughnut counts NN, e.g. 1-40 or 1,5,10-12")->capture_default_str();
  sub->add_option("--variants", o->variants, "Variants VV, e.g. 0-9")->capture_default_str();
  sub->add_option("--time-limit", o->time_limit, "Seconds per run, roadmap build included")->capture_default_str();
  sub->add_option("--call-limit", o->call_limit, "Seconds per planner call (TAWS, PPRM)")->capture_default_str();
  sub->add_option("--checkpoints", o->checkpoints, "Seconds at which `taws report` counts solutions")
      ->capture_default_str();
  sub->add_option("--prefs", o->prefs, "Preference file: a path or a name under DATASET/prefs (none: no preferences)");
  sub->add_option("--planner", o->planner, "Task planner: embedded, or popf, optic, lpg, fast-downward, enhsp, custom")
      ->capture_default_str();
  sub->add_option("--planner-command", o->planner_command,
                  "External planner: its binary, or a command template ({domain} {problem} {plan} ...)");
  sub->add_option("--start", o->start, "Robot start X,Y")->capture_default_str();
  sub->add_option("--seed", o->seed, "Sampler seed")->capture_default_str();
  sub->add_option("--roadmap", o->roadmap,
                  "DPRM overrides of the converted scenarios, e.g. min_separation=0.25,casting_distance=0.5");
  sub->add_option("--out", o->out, "Results database (SQLite); resumed when it exists");
  sub->add_option("--shard", o->shard, "I/N: run shard I of N, one N-th of every approach's runs (job arrays)");
  sub->add_flag("--mpi", o->mpi, "MPI mode (automatic under mpirun): rank r runs shard r/P, rank 0 merges");
  sub->add_flag("--retry-failed", o->retry_failed, "Also rerun runs recorded crashed, overrun or error");
  sub->add_flag("--no-progress", o->no_progress, "No progress bar on stderr");
  sub->add_option("--threads", o->threads, "Worker threads per run (0 = all cores)");
  sub->add_option("--overrun-margin", o->overrun_margin,
                  "Seconds a run may exceed 1.25 x its time limit before it is killed and recorded overrun")
      ->capture_default_str();
  sub->add_option("--merge", o->merge, "Only merge these databases (shards) into --out")->expected(1, -1);
  return {sub, [o] { return run_bench(*o); }};
}

}  // namespace taws::cli
