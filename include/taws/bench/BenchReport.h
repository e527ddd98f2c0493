#pragma once
// `taws report`: the paper's evaluation from `taws bench` databases — Table 1
// (solved per checkpoint; mean ± sd time to solution and plan duration on the
// problems every approach solved by then), Table 2 (hard constraints;
// constraints and preferences), each beside the paper's published numbers,
// as Markdown and CSV; Figures 3–6 as SVG; the optimality gap against the
// whole-roadmap reference optimum; and the headline numbers.
//
// Checkpoint statistics come from the time-stamped solutions: the best
// solution found by time t (lowest penalty first when the sweep has
// preferences, then shortest).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "taws/bench/ResultsDb.h"

namespace taws {

struct RunResults {
  RunRow run;
  std::vector<SolutionRow> solutions;  // in the order found
};

// One database: its settings and its finished runs.
struct SweepResults {
  std::filesystem::path file;
  std::map<std::string, std::string> meta;
  std::string prefs_kind = "none";                                // none | hard | soft | hard+soft
  std::map<std::string, std::map<std::string, RunResults>> runs;  // approach -> problem -> run

  bool preferences() const { return prefs_kind != "none"; }
  const RunResults* find(const std::string& approach, const std::string& problem) const;
  bool has(const std::string& approach) const { return runs.count(approach) > 0; }
  // Every problem with a finished run, by (doughnuts, variant).
  std::vector<std::string> problems() const;
};

// Reads a database made by `taws bench` (runs still `running` are left out).
SweepResults load_sweep(const std::filesystem::path& file);

// The best solution found by time `t` (+inf: by the end), or null.
const SolutionRow* best_by(const RunResults& run, double t, bool preferences);

struct Stat {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (0 for n = 1)
};
Stat stat_of(const std::vector<double>& values);

struct ReportOptions {
  std::vector<double> checkpoints;                 // empty: the sweep's own (meta), else the paper's
  std::optional<std::filesystem::path> reference;  // a database holding `reference` runs for the gap
};

// Tables as text (Markdown and CSV), for the files and for tests.
struct Tables {
  std::string table1_md, table1_csv;
  std::string table2_md, table2_csv;
  std::string gap_md, gap_csv;
  std::string headline_md;
};

// `sweeps`: one or more databases of the same protocol. Table 1 and the
// figures use the sweep without preferences when there is one (else the
// first); Table 2 uses the hard-only sweep (left) and the hard+soft (or soft)
// sweep (right), leaving a side empty when no such sweep was given.
Tables build_tables(const std::vector<SweepResults>& sweeps, const ReportOptions& options);

// Writes table1.{md,csv}, table2.{md,csv}, gap.{md,csv}, figure3..6.svg and
// report.md into `dir` (created); returns the files written.
std::vector<std::filesystem::path> write_report(const std::vector<SweepResults>& sweeps,
                                                const std::filesystem::path& dir, const ReportOptions& options);

}  // namespace taws
