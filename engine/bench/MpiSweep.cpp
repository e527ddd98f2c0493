#include "bench/MpiSweep.h"

#include <mpi.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <thread>

#include "taws/core/Error.h"

namespace taws {

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;
// How often a rank that has finished its share checks whether the others have.
constexpr auto kIdlePoll = std::chrono::milliseconds(50);

// Per-rank counts summed on rank 0.
enum Count { kJobs, kSkipped, kDone, kCrashed, kOverrun, kErrors, kInterrupted, kFailedRanks, kCountSize };

// Every OUT.rank-* beside OUT (those of earlier runs with another P too).
std::vector<std::filesystem::path> rank_files(const std::filesystem::path& out) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  const std::string prefix = out.filename().string() + ".rank-";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    if (!rest.empty() && rest.find_first_not_of("0123456789") == std::string::npos) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

int run_mpi_sweep(BenchConfig c, const StopToken& stop) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::filesystem::path merged = c.out;
  const std::vector<BenchJob> jobs = all_jobs(c);
  c.out = merged.string() + ".rank-" + std::to_string(rank);
  c.shard_index = std::size_t(rank);
  c.shard_count = std::size_t(size);
  c.worker = "rank " + std::to_string(rank) + "/" + std::to_string(size);
  c.progress = c.progress && rank == 0;  // one bar, rank 0's share
  long long counts[kCountSize] = {0};
  try {
    // Finished elsewhere (the merged database, other ranks' journals) counts as finished here.
    std::vector<std::filesystem::path> elsewhere{merged};
    for (const auto& f : rank_files(merged))
      if (f != c.out) elsewhere.push_back(f);
    const SweepSummary s = run_sweep(c, shard_jobs(jobs, c.shard_index, c.shard_count), stop, elsewhere);
    counts[kJobs] = (long long)s.jobs;
    counts[kSkipped] = (long long)s.skipped;
    counts[kDone] = (long long)s.done;
    counts[kCrashed] = (long long)s.crashed;
    counts[kOverrun] = (long long)s.overrun;
    counts[kErrors] = (long long)s.errors;
    counts[kInterrupted] = s.interrupted ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "taws: error: rank %d: %s\n", rank, e.what());
    counts[kFailedRanks] = 1;
  }
  // A rank done with its share waits for the others without spinning (a
  // blocking collective busy-polls in OpenMPI and would take a core from the
  // ranks still running).
  MPI_Request barrier;
  MPI_Ibarrier(MPI_COMM_WORLD, &barrier);
  for (int done = 0;;) {
    MPI_Test(&barrier, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(kIdlePoll);
  }
  long long total[kCountSize] = {0};
  MPI_Reduce(counts, total, kCountSize, MPI_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  int code = kExitOk;
  if (rank == 0) {
    std::size_t copied = 0;
    try {
      ResultsDb out(merged);
      out.require_meta(sweep_meta(c));
      for (const auto& f : rank_files(merged)) copied += out.merge_from(f);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "taws: error: merging into %s: %s\n", merged.c_str(), e.what());
      code = kExitBadInput;
    }
    if (total[kFailedRanks] > 0)
      code = kExitBadInput;
    else if (total[kInterrupted] > 0 && code == kExitOk)
      code = kExitInterrupted;
    const nlohmann::json summary = {{"out", merged.string()},     {"ranks", size},
                                    {"jobs", total[kJobs]},       {"skipped", total[kSkipped]},
                                    {"done", total[kDone]},       {"crashed", total[kCrashed]},
                                    {"overrun", total[kOverrun]}, {"errors", total[kErrors]},
                                    {"merged_runs", copied},      {"interrupted", total[kInterrupted] > 0}};
    std::printf("%s\n", summary.dump().c_str());
    std::fflush(stdout);
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return code;
}

}  // namespace taws
