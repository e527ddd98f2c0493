#pragma once
// `taws bench`: the paper's protocol on the ROB-IS dataset. Every (approach,
// problem) of the sweep runs in a forked child process under a wall-clock
// limit (time limit + margin), writing its run row and its time-stamped
// solutions (the anytime trace: the first and every improvement) to the
// results database as they happen. A child that dies by a
// signal is recorded `crashed`, one that overruns is killed and recorded
// `overrun`, and the sweep goes on. A sweep restarted with the same arguments
// skips what is finished and redoes what was running. `--shard I/N` keeps
// one N-th of the jobs (job arrays); MPI ranks take shard rank/size each.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "taws/bench/ResultsDb.h"
#include "taws/core/StopToken.h"

namespace taws {

struct ProblemId {
  int doughnuts = 0;         // NN
  int variant = 0;           // VV
  std::string name() const;  // simple_house_NNdoughnuts_variantVV
};

struct BenchJob {
  std::string approach;  // an Approach's text form (pipeline/Approach.h), as the results database keeps it
  ProblemId problem;
};

struct BenchConfig {
  std::filesystem::path dataset;  // the ROB-IS folder (maps/, object_config/, pddl_problems/, prefs/)
  std::vector<std::string> approaches{"taws", "fwpg", "pprm"};
  std::vector<int> problems;  // NN values
  std::vector<int> variants;  // VV values
  double time_limit = 600.0;  // seconds per run
  double call_limit = 10.0;   // seconds per planner call (TAWS, PPRM)
  std::vector<double> checkpoints{5, 10, 60, 120, 240, 480, 600};
  std::filesystem::path prefs;       // empty: no preferences
  std::string planner = "embedded";  // or an external preset: popf, optic, lpg, fast-downward, enhsp, custom
  std::string planner_command;       // external: the binary or a command template (as `taws plan --planner-command`)
  std::vector<double> start{6.61, 5.41};
  // Overrides of the converted scenario's `roadmap:` keys ("min_separation=0.25,..."):
  // the DPRM of TAWS, FWPG and the reference (PPRM connects like it).
  std::string roadmap;
  std::uint64_t seed = 1;
  std::filesystem::path out;  // the results database
  std::size_t shard_index = 0;
  std::size_t shard_count = 1;
  std::string worker;         // recorded with each run: "shard I/N", "rank R/P"
  bool retry_failed = false;  // rerun crashed / overrun / error runs too
  bool verbose = false;       // a line per finished run on stderr; the children's stderr kept
  bool progress = true;       // the progress bar (drawn when stderr is a terminal)
  std::size_t threads = 0;    // per run; 0 = all cores
  // A run may take time_limit * (1 + overrun_fraction) + overrun_margin seconds
  // of wall clock (process start, the workspace, a planner finishing its call)
  // before it is killed and recorded `overrun`.
  double overrun_margin = 30.0;
  double overrun_fraction = 0.25;
};

// "1-40", "1,3,7-9" -> the integers; throws Error naming `option`.
std::vector<int> parse_int_list(const std::string& text, const std::string& option);
// "5,10,60" -> numbers (positive, ascending); throws Error naming `option`.
std::vector<double> parse_number_list(const std::string& text, const std::string& option);
// "I/N" with 0 <= I < N; throws Error.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text);
// The ROB-IS folder at `dir` or `dir`/robis; throws Error when neither holds the dataset.
std::filesystem::path resolve_dataset(const std::filesystem::path& dir);
// A preference file: a path, or a name under DATASET/prefs; "none" or empty -> empty.
std::filesystem::path resolve_prefs(const std::filesystem::path& dataset, const std::string& text);
// "none" | "hard" | "soft" | "hard+soft": what a ROB-IS preference file holds.
std::string prefs_kind(const std::filesystem::path& prefs);

// Throws Error naming the option when the configuration cannot run (unknown
// approach or planner, missing dataset files, bad limits).
void validate(const BenchConfig& config);

// Every job of the sweep in canonical order (problem by problem, approaches in
// the order given); the same for every shard and rank.
std::vector<BenchJob> all_jobs(const BenchConfig& config);
// The jobs of shard `index` of `count`: the shards are disjoint, together
// they are `jobs`, and each gets about 1/count of every approach's runs.
std::vector<BenchJob> shard_jobs(const std::vector<BenchJob>& jobs, std::size_t index, std::size_t count);

// The settings a resumed sweep must share (time limit, preferences, planner, ...).
std::map<std::string, std::string> sweep_meta(const BenchConfig& config);

struct SweepSummary {
  std::size_t jobs = 0;     // in this shard
  std::size_t skipped = 0;  // finished before this sweep started
  std::size_t done = 0;
  std::size_t crashed = 0;
  std::size_t overrun = 0;
  std::size_t errors = 0;
  bool interrupted = false;
};

// Runs `jobs` into config.out, skipping those already finished there (and in
// `also_finished`, e.g. the merged database of an MPI sweep). Stops early,
// killing the running child, once `stop` says so.
SweepSummary run_sweep(const BenchConfig& config, const std::vector<BenchJob>& jobs, const StopToken& stop = {},
                       const std::vector<std::filesystem::path>& also_finished = {});

// One job in this process (what each child does): builds the problem's
// workspace, runs the approach and writes its solutions and run row to `db`.
void run_job(const BenchConfig& config, const BenchJob& job, ResultsDb& db);

}  // namespace taws
