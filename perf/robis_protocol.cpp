// The paper's protocol on the reference dataset, run through the engine in one
// process: every problem NN = 1..40 x variant 0..9 converted like `taws convert
// robis`, start (6.61, 5.41), a preference file, a time limit per problem; for
// each problem the TAWS anytime loop and the whole-roadmap reference optimum on
// the same roadmap. Prints the summary the targets are checked against
// and writes one CSV row per problem.
//
//   robis_protocol [--dataset DIR] [--problems 1-40] [--variants 0-9]
//                  [--time-limit 10] [--prefs prefs_doors.yaml] [--csv FILE]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "PerfSupport.h"
#include "anytime/AnytimeLoop.h"
#include "core/Error.h"
#include "planners/EmbeddedPlanner.h"
#include "scenario/RobisConverter.h"
#include "scenario/Scenario.h"
#include "scenario/Workspace.h"

namespace {

using namespace taws;

struct Range {
  int lo, hi;
};

Range parse_range(const char* s) {
  Range r{0, 0};
  if (std::sscanf(s, "%d-%d", &r.lo, &r.hi) == 2) return r;
  r.lo = r.hi = std::atoi(s);
  return r;
}

struct Row {
  std::string problem;
  std::string status;
  double first = NAN, best = NAN, duration = NAN, penalty = NAN, reference = NAN;
  std::string reference_status;
  std::size_t calls = 0, hard_violations = 0;
  std::string stop;
  double roadmap_nodes = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dataset = perf::house_map_path().empty() ? std::filesystem::path()
                                                                  : perf::house_map_path().parent_path().parent_path();
  Range problems{1, 40}, variants{0, 9};
  double time_limit = 10.0;
  std::string prefs = "prefs_doors.yaml", csv;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--dataset") dataset = v, ++i;
    else if (a == "--problems") problems = parse_range(v), ++i;
    else if (a == "--variants") variants = parse_range(v), ++i;
    else if (a == "--time-limit") time_limit = std::atof(v), ++i;
    else if (a == "--prefs") prefs = v, ++i;
    else if (a == "--csv") csv = v, ++i;
    else {
      std::fprintf(stderr, "robis_protocol: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (dataset.empty() || !std::filesystem::exists(dataset / "maps" / "simple_house.yaml")) {
    std::printf("robis_protocol: reference dataset not found (../shared/data/robis or --dataset); skipped\n");
    return 0;
  }
  std::vector<Row> rows;
  EmbeddedPlanner planner;
  for (int nn = problems.lo; nn <= problems.hi; ++nn) {
    for (int vv = variants.lo; vv <= variants.hi; ++vv) {
      char stem[64];
      std::snprintf(stem, sizeof stem, "simple_house_%02ddoughnuts_variant%02d", nn, vv);
      Row row;
      row.problem = stem;
      try {
        RobisInputs in;
        in.map = dataset / "maps" / "simple_house.yaml";
        in.objects = dataset / "object_config" / (std::string(stem) + ".yaml");
        in.problem = dataset / "pddl_problems" / ("problem_1goal_" + std::string(stem) + ".yaml.pddl");
        if (!prefs.empty() && prefs != "none") in.prefs = dataset / "prefs" / prefs;
        const std::filesystem::path here = std::filesystem::temp_directory_path();
        Scenario sc = parse_scenario(convert_robis(in, here), here / "scenario.yaml");
        sc.anytime.time_limit = time_limit;
        Workspace ws(sc, WorkspaceOptions{false});
        row.roadmap_nodes = double(ws.roadmap().size());
        AnytimeOptions opt;
        opt.settings = sc.anytime;
        opt.sampler = sc.sampler;
        const AnytimeResult r = run_anytime(ws, planner, opt);
        row.status = to_string(r.status);
        row.calls = r.calls.size();
        row.stop = r.stop_reason;
        if (const Solution* best = r.best_solution()) {
          row.first = r.solutions.front().seconds;
          row.best = best->seconds;
          row.duration = best->plan.duration;
          row.penalty = best->plan.penalty;
          for (const PlanStep& s : best->plan.steps) {
            // Hard constraints checked on the node's own preference values, not the model's flags.
            if (s.kind != PlanStep::Kind::act) continue;
            const NodeId node = best->nodes[s.to];
            for (std::size_t p = 0; p < ws.scores().preferences().size(); ++p) {
              if (ws.scores().preferences()[p].info.hard && ws.scores().preference(p, node) <= 0.0f) ++row.hard_violations;
            }
          }
        }
        const AnytimeResult ref = run_reference(ws, planner, ws.clock().seconds() + 120.0);
        row.reference_status = to_string(ref.status);
        if (const Solution* best = ref.best_solution()) row.reference = best->plan.duration;
      } catch (const Error& e) {
        row.status = "error";
        row.stop = e.what();
      }
      std::fprintf(stderr, "%s %s first %.3f best %.3f duration %.2f ref %.2f penalty %.3f calls %zu (%s)\n",
                   row.problem.c_str(), row.status.c_str(), row.first, row.best, row.duration, row.reference,
                   row.penalty, row.calls, row.stop.c_str());
      rows.push_back(row);
    }
  }
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "problem,status,first_seconds,best_seconds,duration,penalty,reference_status,reference_duration,calls,"
           "hard_violations,stop,roadmap_nodes\n";
    for (const Row& r : rows) {
      out << r.problem << "," << r.status << "," << r.first << "," << r.best << "," << r.duration << "," << r.penalty
          << "," << r.reference_status << "," << r.reference << "," << r.calls << "," << r.hard_violations << ",\""
          << r.stop << "\"," << r.roadmap_nodes << "\n";
    }
  }
  std::size_t solved = 0, unsolvable = 0, within = 0, compared = 0, violations = 0, optimal_stop = 0;
  std::vector<double> first;
  double penalty_sum = 0;
  std::vector<std::string> unsolved;
  for (const Row& r : rows) {
    if (r.status == "solved") {
      ++solved;
      first.push_back(r.first);
      penalty_sum += r.penalty;
      if (r.reference_status == "solved") {
        ++compared;
        within += r.duration <= r.reference * 1.02 + 1e-9;
      }
      optimal_stop += r.stop == "optimal";
    } else {
      unsolved.push_back(r.problem + " (" + r.status + ")");
      unsolvable += r.status == "unsolvable";
    }
    violations += r.hard_violations;
  }
  std::printf("problems %zu | solved %zu | reported unsolvable %zu | median time to first solution %.1f ms\n",
              rows.size(), solved, unsolvable, 1e3 * median(first));
  std::printf("best duration within 2%% of the reference optimum: %zu of %zu (%.1f %%) | stopped as proven optimal: %zu\n",
              within, compared, compared ? 100.0 * double(within) / double(compared) : 0.0, optimal_stop);
  std::printf("hard-constraint violations: %zu | mean best penalty: %.4f\n", violations,
              solved ? penalty_sum / double(solved) : 0.0);
  for (const auto& u : unsolved) std::printf("not solved: %s\n", u.c_str());
  return 0;
}
