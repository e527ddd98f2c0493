// The paper's protocol for TAWS alone, as a thin wrapper over `taws bench`'s
// library (engine/bench): runs the approaches `taws` and `reference` (the
// whole-roadmap optimum) over the ROB-IS problems into a results database,
// then prints the summary the targets are checked against and writes
// one CSV row per problem. The full comparison with the baselines, resumable
// and shardable, is `taws bench` + `taws report` (see README).
//
//   robis_protocol [--dataset DIR] [--problems 1-40] [--variants 0-9]
//                  [--time-limit 10] [--prefs prefs_doors.yaml] [--csv FILE] [--db FILE]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "PerfSupport.h"
#include "taws/bench/BenchReport.h"
#include "taws/bench/BenchRunner.h"
#include "taws/core/Error.h"

namespace {

using namespace taws;

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Best duration within this factor of the reference optimum counts as reaching it.
constexpr double kWithinReference = 1.02;

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dataset =
      perf::house_map_path().empty() ? std::filesystem::path() : perf::house_map_path().parent_path().parent_path();
  std::string problems = "1-40", variants = "0-9", prefs = "prefs_doors.yaml", csv, db;
  double time_limit = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--dataset")
      dataset = v, ++i;
    else if (a == "--problems")
      problems = v, ++i;
    else if (a == "--variants")
      variants = v, ++i;
    else if (a == "--time-limit")
      time_limit = std::atof(v), ++i;
    else if (a == "--prefs")
      prefs = v, ++i;
    else if (a == "--csv")
      csv = v, ++i;
    else if (a == "--db")
      db = v, ++i;
    else {
      std::fprintf(stderr, "robis_protocol: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (dataset.empty() || !std::filesystem::exists(dataset / "maps" / "simple_house.yaml")) {
    std::printf("robis_protocol: reference dataset not found (../shared/data/robis or --dataset); skipped\n");
    return 0;
  }
  try {
    BenchConfig c;
    c.dataset = resolve_dataset(dataset);
    c.approaches = {"taws", "reference"};
    c.problems = parse_int_list(problems, "--problems");
    c.variants = parse_int_list(variants, "--variants");
    c.time_limit = time_limit;
    c.prefs = resolve_prefs(c.dataset, prefs);
    c.out = db.empty()
                ? std::filesystem::temp_directory_path() / ("robis_protocol-" + std::to_string(::getpid()) + ".db")
                : std::filesystem::path(db);
    const SweepSummary s = run_sweep(c, all_jobs(c));
    const SweepResults results = load_sweep(c.out);
    if (db.empty()) {
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(c.out.string() + suffix);
    }
    std::ofstream out;
    if (!csv.empty()) {
      out.open(csv);
      out << "problem,status,result,first_seconds,best_seconds,duration,penalty,reference_duration,calls,"
             "hard_violations,stop,roadmap_nodes\n";
    }
    std::size_t rows = 0, solved = 0, unsolvable = 0, within = 0, compared = 0, violations = 0, optimal_stop = 0;
    std::vector<double> first;
    double penalty_sum = 0;
    std::vector<std::string> unsolved;
    for (const std::string& p : results.problems()) {
      const RunResults* t = results.find("taws", p);
      if (!t) continue;
      ++rows;
      const RunResults* ref = results.find("reference", p);
      const SolutionRow* best = best_by(*t, INFINITY, results.preferences());
      const SolutionRow* ref_best = ref ? best_by(*ref, INFINITY, results.preferences()) : nullptr;
      if (best) {
        ++solved;
        first.push_back(t->solutions.front().seconds);
        penalty_sum += best->penalty;
        if (ref_best) {
          ++compared;
          within += best->duration <= ref_best->duration * kWithinReference + 1e-9;
        }
        optimal_stop += t->run.stop_reason == "optimal";
      } else {
        unsolved.push_back(p + " (" + t->run.status + "/" + t->run.result + ": " + t->run.message + ")");
        unsolvable += t->run.result == "unsolvable";
      }
      violations += static_cast<std::size_t>(t->run.hard_violations);
      if (out) {
        out << p << "," << t->run.status << "," << t->run.result << "," << (best ? t->solutions.front().seconds : NAN)
            << "," << (best ? best->seconds : NAN) << "," << (best ? best->duration : NAN) << ","
            << (best ? best->penalty : NAN) << "," << (ref_best ? ref_best->duration : NAN) << ","
            << t->run.planner_calls << "," << t->run.hard_violations << ",\"" << t->run.stop_reason << "\","
            << (t->run.roadmap_nodes ? *t->run.roadmap_nodes : 0) << "\n";
      }
    }
    std::printf("problems %zu | solved %zu | reported unsolvable %zu | median time to first solution %.1f ms\n", rows,
                solved, unsolvable, 1e3 * median(first));
    std::printf(
        "best duration within 2%% of the reference optimum: %zu of %zu (%.1f %%) | stopped as proven optimal: %zu\n",
        within, compared, compared ? 100.0 * double(within) / double(compared) : 0.0, optimal_stop);
    std::printf("hard-constraint violations: %zu | mean best penalty: %.4f | runs crashed %zu, overrun %zu\n",
                violations, solved ? penalty_sum / double(solved) : 0.0, s.crashed, s.overrun);
    for (const auto& u : unsolved) std::printf("not solved: %s\n", u.c_str());
  } catch (const Error& e) {
    std::fprintf(stderr, "robis_protocol: %s\n", e.what());
    return 2;
  }
  return 0;
}
