#include "taws/bench/BenchReport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/report/Svg.h"

namespace taws {

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr double kEnd = std::numeric_limits<double>::infinity();
// Durations closer than this (relative) count as equal when comparing approaches.
constexpr double kDurationTolerance = 1e-6;
// A gap below this counts as optimal.
constexpr double kOptimalGap = 1.0 + 1e-6;
constexpr double kNearGap = 1.05;
// "Within 2 %" of a baseline's best duration (the headline).
constexpr double kNearDuration = 1.02;

// The paper's columns, in its order.
constexpr const char* kColumns[] = {"pprm", "fwpg", "taws"};
constexpr std::size_t kColumnCount = 3;
constexpr const char* kColumnTitles[] = {"PPRM", "FWPG", "TAWS"};

// ---- The paper's published numbers --------------------------------------
// Keren, Canal, Cashmore, "Task-Aware Waypoint Sampling for Robotic Planning",
// AAAI 2021, Evaluation: Table 1 and Table 2, copied as printed (mean, sd);
// kNone where the paper prints "-".
struct PaperCell {
  double mean, sd;
};

struct PaperTable1Row {
  double seconds;
  int solved[kColumnCount];
  PaperCell time[kColumnCount];
  PaperCell duration[kColumnCount];
};

constexpr PaperTable1Row kPaperTable1[] = {
    {5, {6, 0, 0}, {{kNone, kNone}, {kNone, kNone}, {kNone, kNone}}, {{kNone, kNone}, {kNone, kNone}, {kNone, kNone}}},
    {10, {16, 20, 14}, {{3.88, 0.00}, {9.47, 0.36}, {9.07, 0.30}}, {{5.80, 0.80}, {5.00, 0.00}, {5.00, 0.00}}},
    {60, {27, 103, 65}, {{17.41, 14.66}, {11.14, 1.11}, {18.95, 7.48}}, {{7.12, 1.27}, {12.99, 4.12}, {5.00, 0.00}}},
    {120, {40, 113, 103}, {{36.40, 31.64}, {11.44, 1.24}, {31.22, 20.60}}, {{8.48, 2.31}, {14.19, 3.62}, {5.33, 0.64}}},
    {240,
     {47, 113, 159},
     {{58.76, 45.79}, {11.72, 1.50}, {48.58, 44.78}},
     {{10.01, 3.54}, {14.03, 3.79}, {6.21, 2.10}}},
    {480,
     {56, 113, 261},
     {{110.68, 99.93}, {11.60, 1.43}, {54.09, 51.10}},
     {{10.38, 3.42}, {13.69, 3.88}, {6.17, 2.05}}},
    {600,
     {63, 338, 300},
     {{174.31, 174.12}, {11.39, 1.42}, {53.55, 52.43}},
     {{10.63, 3.37}, {13.35, 4.55}, {6.25, 2.15}}},
};

// Table 2's rows after "Instances solved".
enum Table2Metric { kTimeFirst, kFirstDuration, kFirstPenalty, kTimeBest, kBestDuration, kBestPenalty, kMetricCount };
constexpr const char* kMetricNames[] = {"Time to first solution",      "First quality - duration",
                                        "First quality - preferences", "Time to best solution",
                                        "Best quality - duration",     "Best quality - preferences"};
constexpr const char* kMetricKeys[] = {"time_first", "first_duration", "first_penalty",
                                       "time_best",  "best_duration",  "best_penalty"};

struct PaperTable2 {
  int solved[kColumnCount];
  PaperCell cells[kMetricCount][kColumnCount];
};

// Table 2, left: hard constraints.
constexpr PaperTable2 kPaperTable2Hard = {{63, 337, 304},
                                          {{{276.38, 284.23}, {57.13, 52.31}, {15.96, 4.80}},
                                           {{10.23, 2.76}, {8.94, 4.51}, {10.53, 4.46}},
                                           {{kNone, kNone}, {kNone, kNone}, {kNone, kNone}},
                                           {{276.38, 284.23}, {57.13, 52.31}, {61.00, 61.68}},
                                           {{10.23, 2.76}, {8.94, 4.51}, {6.05, 1.86}},
                                           {{kNone, kNone}, {kNone, kNone}, {kNone, kNone}}}};
// Table 2, right: constraints and preferences.
constexpr PaperTable2 kPaperTable2Prefs = {{61, 335, 311},
                                           {{{215.84, 209.21}, {59.66, 56.71}, {16.52, 5.00}},
                                            {{10.21, 2.70}, {10.46, 4.96}, {10.76, 4.21}},
                                            {{9.80, 3.09}, {16.60, 9.56}, {0.63, 1.08}},
                                            {{215.84, 209.21}, {59.66, 56.71}, {42.74, 33.65}},
                                            {{10.21, 2.70}, {10.46, 4.96}, {5.61, 1.11}},
                                            {{9.80, 3.09}, {16.60, 9.56}, {0.08, 0.16}}}};

// ---- Formatting ------------------------------------------------------------

std::string fixed(double v, int digits = 2) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string cell(const Stat& s) {
  return s.n == 0 ? "-" : fixed(s.mean) + " (" + fixed(s.sd) + ")";
}
std::string cell(const PaperCell& p) {
  return std::isnan(p.mean) ? "-" : fixed(p.mean) + " (" + fixed(p.sd) + ")";
}
std::string percent(std::size_t a, std::size_t b) {
  return b ? fixed(100.0 * double(a) / double(b), 1) + " %" : "-";
}

std::string csv_number(double v) {
  return std::isfinite(v) ? format_double(v) : "";
}

std::string checkpoint_label(double seconds) {
  if (seconds >= 60 && std::fmod(seconds, 60.0) == 0.0) return format_double(seconds / 60.0) + " min";
  return format_double(seconds) + " s";
}

const PaperTable1Row* paper_row(double seconds) {
  for (const auto& r : kPaperTable1)
    if (r.seconds == seconds) return &r;
  return nullptr;
}

std::string describe_sweep(const SweepResults& s) {
  const auto get = [&](const char* k) {
    const auto it = s.meta.find(k);
    return it == s.meta.end() ? std::string("?") : it->second;
  };
  const std::string prefs = s.prefs_kind == "none" ? std::string("none") : get("prefs") + ", " + s.prefs_kind;
  std::string out = "`";  // appended piecewise: "literal" + std::string trips GCC 12's -Wrestrict
  out += s.file.filename().string();
  out += "` (preferences: " + prefs + "; time limit " + get("time_limit") + " s; planner call limit ";
  out += get("call_limit") + " s; planner " + get("planner") + ")";
  return out;
}

// ---- Statistics over runs --------------------------------------------------

std::vector<std::string> present_columns(const SweepResults& s) {
  std::vector<std::string> out;
  for (const char* a : kColumns)
    if (s.has(a)) out.push_back(a);
  return out;
}

// Problems where every approach in `approaches` has a solution by `t`.
std::vector<std::string> solved_by_all(const SweepResults& s, const std::vector<std::string>& approaches, double t) {
  std::vector<std::string> out;
  if (approaches.empty()) return out;
  for (const std::string& p : s.problems()) {
    bool all = true;
    for (const std::string& a : approaches) {
      const RunResults* r = s.find(a, p);
      all = all && r && best_by(*r, t, s.preferences());
    }
    if (all) out.push_back(p);
  }
  return out;
}

std::size_t solved_count(const SweepResults& s, const std::string& approach, double t) {
  std::size_t n = 0;
  const auto it = s.runs.find(approach);
  if (it == s.runs.end()) return 0;
  for (const auto& [_, r] : it->second) n += best_by(r, t, s.preferences()) != nullptr;
  return n;
}

const SolutionRow* first_solution(const RunResults& r) {
  return r.solutions.empty() ? nullptr : &r.solutions.front();
}

bool no_worse(double a, double b) {
  return a <= b + kDurationTolerance * std::max(1.0, std::abs(b));
}

// The sweep of a given preference kind, or null.
const SweepResults* sweep_of_kind(const std::vector<SweepResults>& sweeps, std::initializer_list<const char*> kinds) {
  for (const char* k : kinds)
    for (const auto& s : sweeps)
      if (s.prefs_kind == k) return &s;
  return nullptr;
}

const SweepResults* table1_sweep(const std::vector<SweepResults>& sweeps) {
  if (const SweepResults* s = sweep_of_kind(sweeps, {"none"})) return s;
  return sweeps.empty() ? nullptr : &sweeps.front();
}

std::vector<double> checkpoints_of(const SweepResults& s, const ReportOptions& o) {
  if (!o.checkpoints.empty()) return o.checkpoints;
  if (const auto it = s.meta.find("checkpoints"); it != s.meta.end() && !it->second.empty()) {
    std::vector<double> out;
    std::stringstream ss(it->second);
    std::string part;
    while (std::getline(ss, part, ',')) out.push_back(std::strtod(part.c_str(), nullptr));
    return out;
  }
  std::vector<double> out;
  for (const auto& r : kPaperTable1) out.push_back(r.seconds);
  return out;
}

// ---- Table 1 ---------------------------------------------------------------

void table1(const SweepResults& s, const std::vector<double>& checkpoints, std::string& md, std::string& csv) {
  const std::vector<std::string> present = present_columns(s);
  std::ostringstream m, c;
  m << "## Table 1: performance per approach\n\nSweep " << describe_sweep(s) << ", " << s.problems().size()
    << " problems. Ours beside the paper's (Keren et al. 2021, Table 1; POPF, 10 min, no preferences). "
       "Statistics on the problems every approach solved by then (n); standard deviation in brackets; "
       "times in seconds since the run started, roadmap build included.\n\n";
  m << "### Solved instances\n\n| elapsed |";
  for (const char* t : kColumnTitles) m << " " << t << " | " << t << " (paper) |";
  m << "\n|---|";
  for (std::size_t i = 0; i < kColumnCount; ++i) m << "---:|---:|";
  m << "\n";
  c << "table,section,elapsed_seconds,approach,n,mean,sd,paper_mean,paper_sd\n";
  for (double t : checkpoints) {
    const PaperTable1Row* paper = paper_row(t);
    m << "| " << checkpoint_label(t) << " |";
    for (std::size_t i = 0; i < kColumnCount; ++i) {
      const bool has = s.has(kColumns[i]);
      const std::size_t n = solved_count(s, kColumns[i], t);
      m << " " << (has ? std::to_string(n) : "not run") << " | " << (paper ? std::to_string(paper->solved[i]) : "-")
        << " |";
      if (has) {
        c << "1,solved," << format_double(t) << "," << kColumns[i] << ",," << n << ",,"
          << (paper ? std::to_string(paper->solved[i]) : "") << ",\n";
      }
    }
    m << "\n";
  }
  for (int section = 0; section < 2; ++section) {
    const bool time = section == 0;
    m << "\n### Mean " << (time ? "time to solution (s)" : "plan duration (s)")
      << ", on the problems every approach solved by then\n\n| elapsed | n |";
    for (const char* t : kColumnTitles) m << " " << t << " | " << t << " (paper) |";
    m << "\n|---|---:|";
    for (std::size_t i = 0; i < kColumnCount; ++i) m << "---:|---:|";
    m << "\n";
    for (double t : checkpoints) {
      const PaperTable1Row* paper = paper_row(t);
      const std::vector<std::string> common = solved_by_all(s, present, t);
      m << "| " << checkpoint_label(t) << " | " << common.size() << " |";
      for (std::size_t i = 0; i < kColumnCount; ++i) {
        const bool has = s.has(kColumns[i]);
        std::vector<double> v;
        if (has) {
          for (const std::string& p : common) {
            const SolutionRow* b = best_by(*s.find(kColumns[i], p), t, s.preferences());
            v.push_back(time ? b->seconds : b->duration);
          }
        }
        const Stat st = stat_of(v);
        const PaperCell pc = paper ? (time ? paper->time[i] : paper->duration[i]) : PaperCell{kNone, kNone};
        m << " " << (has ? cell(st) : "not run") << " | " << cell(pc) << " |";
        if (has) {
          c << "1," << (time ? "time" : "duration") << "," << format_double(t) << "," << kColumns[i] << "," << st.n
            << "," << (st.n ? csv_number(st.mean) : "") << "," << (st.n ? csv_number(st.sd) : "") << ","
            << csv_number(pc.mean) << "," << csv_number(pc.sd) << "\n";
        }
      }
      m << "\n";
    }
  }
  md = m.str();
  csv = c.str();
}

// ---- Table 2 ---------------------------------------------------------------

void table2_side(const SweepResults* s, const PaperTable2& paper, const char* side, const char* title,
                 std::ostringstream& m, std::ostringstream& c) {
  m << "### " << title << "\n\n";
  if (!s) {
    m << "Not run (give `taws report` a sweep made with such a preference file, e.g. `--prefs "
      << (std::string(side) == "constraints" ? "prefs_doors_hard.yaml" : "prefs_doors.yaml") << "`).\n\n";
  } else {
    m << "Sweep " << describe_sweep(*s) << ".\n\n";
  }
  const std::vector<std::string> present = s ? present_columns(*s) : std::vector<std::string>{};
  const std::vector<std::string> common = s ? solved_by_all(*s, present, kEnd) : std::vector<std::string>{};
  m << "| | ";
  for (const char* t : kColumnTitles) m << t << " | " << t << " (paper) | ";
  m << "\n|---|";
  for (std::size_t i = 0; i < kColumnCount; ++i) m << "---:|---:|";
  m << "\n| Instances solved | ";
  for (std::size_t i = 0; i < kColumnCount; ++i) {
    const bool has = s && s->has(kColumns[i]);
    const std::size_t n = has ? solved_count(*s, kColumns[i], kEnd) : 0;
    m << (has ? std::to_string(n) : "not run") << " | " << paper.solved[i] << " | ";
    if (has) c << "2," << side << ",solved," << kColumns[i] << ",," << n << ",," << paper.solved[i] << ",\n";
  }
  m << "\n";
  for (int metric = 0; metric < kMetricCount; ++metric) {
    const bool penalty = metric == kFirstPenalty || metric == kBestPenalty;
    m << "| " << kMetricNames[metric] << " (n = " << common.size() << ") | ";
    for (std::size_t i = 0; i < kColumnCount; ++i) {
      const bool has = s && s->has(kColumns[i]);
      std::vector<double> v;
      if (has && (!penalty || s->preferences())) {
        for (const std::string& p : common) {
          const RunResults& r = *s->find(kColumns[i], p);
          const SolutionRow* f = first_solution(r);
          const SolutionRow* b = best_by(r, kEnd, s->preferences());
          switch (metric) {
            case kTimeFirst:
              v.push_back(f->seconds);
              break;
            case kFirstDuration:
              v.push_back(f->duration);
              break;
            case kFirstPenalty:
              v.push_back(f->penalty);
              break;
            case kTimeBest:
              v.push_back(b->seconds);
              break;
            case kBestDuration:
              v.push_back(b->duration);
              break;
            case kBestPenalty:
              v.push_back(b->penalty);
              break;
            default:
              break;
          }
        }
      }
      const Stat st = stat_of(v);
      m << (has ? cell(st) : "not run") << " | " << cell(paper.cells[metric][i]) << " | ";
      if (has) {
        c << "2," << side << "," << kMetricKeys[metric] << "," << kColumns[i] << "," << st.n << ","
          << (st.n ? csv_number(st.mean) : "") << "," << (st.n ? csv_number(st.sd) : "") << ","
          << csv_number(paper.cells[metric][i].mean) << "," << csv_number(paper.cells[metric][i].sd) << "\n";
      }
    }
    m << "\n";
  }
  m << "\n";
}

// ---- Optimality gap and headline -------------------------------------------

const RunResults* reference_run(const SweepResults& s, const SweepResults* reference, const std::string& problem) {
  if (reference) return reference->find("reference", problem);
  return s.find("reference", problem);
}

void gap_table(const std::vector<SweepResults>& sweeps, const SweepResults* reference, std::ostringstream& m,
               std::ostringstream& c) {
  m << "## Optimality gap\n\nBest plan duration divided by the whole-roadmap optimum (`reference`: every "
       "candidate DPRM node in one exact planner call, the objective of the sweep). Gap 1 = optimal for "
       "the roadmap; below 1 means the approach's own waypoints (off the DPRM) did better.\n\n";
  c << "sweep,approach,n,mean,median,max,gap_at_most_1,within_5_percent\n";
  bool any = false;
  for (const SweepResults& s : sweeps) {
    std::vector<std::string> approaches = present_columns(s);
    m << "### " << describe_sweep(s) << "\n\n| approach | n | mean gap | median | max | gap <= 1 | within 5 % |\n"
      << "|---|---:|---:|---:|---:|---:|---:|\n";
    for (const std::string& a : approaches) {
      std::vector<double> gaps;
      for (const auto& [p, r] : s.runs.at(a)) {
        const SolutionRow* b = best_by(r, kEnd, s.preferences());
        const RunResults* ref = reference_run(s, reference, p);
        const SolutionRow* rb = ref ? best_by(*ref, kEnd, s.preferences()) : nullptr;
        if (b && rb && rb->duration > 0) gaps.push_back(b->duration / rb->duration);
      }
      if (gaps.empty()) {
        m << "| " << a << " | 0 | - | - | - | - | - |\n";
        continue;
      }
      any = true;
      std::sort(gaps.begin(), gaps.end());
      const Stat st = stat_of(gaps);
      const double median =
          gaps.size() % 2 ? gaps[gaps.size() / 2] : 0.5 * (gaps[gaps.size() / 2 - 1] + gaps[gaps.size() / 2]);
      const auto optimal =
          std::size_t(std::count_if(gaps.begin(), gaps.end(), [](double g) { return g <= kOptimalGap; }));
      const auto near = std::size_t(std::count_if(gaps.begin(), gaps.end(), [](double g) { return g <= kNearGap; }));
      m << "| " << a << " | " << gaps.size() << " | " << fixed(st.mean, 4) << " | " << fixed(median, 4) << " | "
        << fixed(gaps.back(), 4) << " | " << optimal << " (" << percent(optimal, gaps.size()) << ") | " << near << " ("
        << percent(near, gaps.size()) << ") |\n";
      c << s.file.filename().string() << "," << a << "," << gaps.size() << "," << csv_number(st.mean) << ","
        << csv_number(median) << "," << csv_number(gaps.back()) << "," << optimal << "," << near << "\n";
    }
    m << "\n";
  }
  if (!any) m << "No `reference` runs: add `reference` to `taws bench --approaches` (or give `--reference DB`).\n\n";
}

// Per approach: what it solved, what it did not and why.
void headline_outcomes(const SweepResults& s, const std::vector<std::string>& problems, std::ostringstream& m) {
  const bool prefs = s.preferences();
  for (const char* a : kColumns) {
    if (!s.has(a)) continue;
    std::size_t solved = 0;
    std::vector<std::string> unsolvable, other;
    std::size_t crashed = 0, overrun = 0, errors = 0, violations = 0;
    for (const std::string& p : problems) {
      const RunResults* r = s.find(a, p);
      if (!r) continue;
      if (best_by(*r, kEnd, prefs)) {
        ++solved;
        violations += static_cast<std::size_t>(r->run.hard_violations);
      } else if (r->run.result == "unsolvable") {
        unsolvable.push_back(p);
      } else {
        other.push_back(p + " (" + r->run.status + (r->run.result.empty() ? "" : "/" + r->run.result) + ")");
      }
      crashed += r->run.status == kRunCrashed;
      overrun += r->run.status == kRunOverrun;
      errors += r->run.status == kRunError;
    }
    m << "- **" << a << "**: solved " << solved << " of " << s.runs.at(a).size() << "; reported unsolvable "
      << unsolvable.size();
    if (!unsolvable.empty() && unsolvable.size() <= 5) {
      m << " (";
      for (std::size_t i = 0; i < unsolvable.size(); ++i) m << (i ? ", " : "") << unsolvable[i];
      m << ")";
    }
    m << "; no plan otherwise " << other.size();
    if (!other.empty() && other.size() <= 5) {
      m << " (";
      for (std::size_t i = 0; i < other.size(); ++i) m << (i ? ", " : "") << other[i];
      m << ")";
    }
    m << "; crashed " << crashed << ", overrun " << overrun << ", error " << errors
      << "; hard-constraint violations in best plans " << violations << ".\n";
  }
}

// TAWS's best durations against each baseline's, and against both.
void headline_durations(const SweepResults& s, const std::vector<std::string>& problems,
                        const std::vector<std::string>& baselines, std::ostringstream& m) {
  const bool prefs = s.preferences();
  const auto best_duration = [&](const std::string& a, const std::string& p) -> double {
    const RunResults* r = s.find(a, p);
    const SolutionRow* b = r ? best_by(*r, kEnd, prefs) : nullptr;
    return b ? b->duration : kEnd;
  };
  std::size_t both_any = 0, both_wins = 0;
  for (const std::string& b : baselines) {
    std::size_t n = 0, wins = 0, common = 0, common_wins = 0, near = 0;
    for (const std::string& p : problems) {
      const double t = best_duration("taws", p), d = best_duration(b, p);
      if (std::isinf(t) && std::isinf(d)) continue;
      ++n;
      wins += !std::isinf(t) && no_worse(t, d);
      near += !std::isinf(t) && no_worse(t, d * kNearDuration);
      if (!std::isinf(t) && !std::isinf(d)) {
        ++common;
        common_wins += no_worse(t, d);
      }
    }
    m << "- TAWS best duration <= " << b << "'s on " << wins << " of " << n << " problems (" << percent(wins, n)
      << "; a problem only one of them solved counts for that one); on the " << common
      << " both solved: " << common_wins << " (" << percent(common_wins, common) << "); within 2 % of " << b
      << "'s or better: " << near << " (" << percent(near, n) << ").\n";
  }
  if (baselines.size() == 2) {
    for (const std::string& p : problems) {
      const double t = best_duration("taws", p);
      double other = kEnd;
      for (const std::string& b : baselines) other = std::min(other, best_duration(b, p));
      if (std::isinf(t) && std::isinf(other)) continue;
      ++both_any;
      both_wins += !std::isinf(t) && no_worse(t, other);
    }
    m << "- TAWS best duration <= both baselines' on " << both_wins << " of " << both_any << " problems ("
      << percent(both_wins, both_any) << ").\n";
  }
}

// Penalties, and TAWS's times against FWPG's, on the problems all of them solved.
void headline_common(const SweepResults& s, const std::vector<std::string>& baselines, std::ostringstream& m) {
  const bool prefs = s.preferences();
  std::vector<std::string> all = {"taws"};
  all.insert(all.end(), baselines.begin(), baselines.end());
  const std::vector<std::string> common = solved_by_all(s, all, kEnd);
  if (prefs) {
    m << "- Mean best-plan penalty (Eq. 2) on the " << common.size() << " problems all solved:";
    for (const std::string& a : all) {
      std::vector<double> v;
      for (const std::string& p : common) v.push_back(best_by(*s.find(a, p), kEnd, prefs)->penalty);
      const Stat st = stat_of(v);
      m << " " << a << " " << fixed(st.mean, 3) << " (sd " << fixed(st.sd, 3) << ")";
    }
    m << ".\n";
  }
  if (s.has("fwpg")) {
    const std::vector<std::string> tf = solved_by_all(s, {"taws", "fwpg"}, kEnd);
    double taws_first = 0, taws_best = 0, fwpg = 0, duration_ratio = 0;
    for (const std::string& p : tf) {
      const RunResults& t = *s.find("taws", p);
      const RunResults& f = *s.find("fwpg", p);
      taws_first += first_solution(t)->seconds;
      taws_best += best_by(t, kEnd, prefs)->seconds;
      fwpg += best_by(f, kEnd, prefs)->seconds;
      duration_ratio += best_by(t, kEnd, prefs)->duration / best_by(f, kEnd, prefs)->duration;
    }
    if (!tf.empty() && fwpg > 0) {
      m << "- On the " << tf.size() << " problems TAWS and FWPG both solved: TAWS's first solution in "
        << fixed(100.0 * taws_first / fwpg, 0) << " % and its best in " << fixed(100.0 * taws_best / fwpg, 0)
        << " % of FWPG's mean time (paper: 17 % and 62 %); TAWS's best duration "
        << fixed(100.0 * duration_ratio / double(tf.size()), 0) << " % of FWPG's on average (paper: 88 %).\n";
    }
  }
}

void headline(const SweepResults& s, std::ostringstream& m) {
  const std::vector<std::string> problems = s.problems();
  m << "### " << describe_sweep(s) << "\n\n";
  headline_outcomes(s, problems, m);
  if (!s.has("taws")) return;
  std::vector<std::string> baselines;
  for (const char* b : {"fwpg", "pprm"})
    if (s.has(b)) baselines.push_back(b);
  headline_durations(s, problems, baselines, m);
  headline_common(s, baselines, m);
  m << "\n";
}

// ---- Figures -----------------------------------------------------------------

constexpr double kChartWidth = 680.0, kChartHeight = 460.0;
constexpr double kLeft = 70.0, kRight = 20.0, kBottom = 60.0, kTop = 60.0;
constexpr double kTitlePx = 15.0, kLabelPx = 12.0, kTickPx = 11.0;
constexpr double kPointPx = 3.2;

struct Series {
  std::string name;
  std::string colour;
  std::vector<std::pair<double, double>> points;
};

double nice_step(double range) {
  constexpr int kTargetTicks = 6;
  const double raw = range / kTargetTicks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10.0 * mag;
}

std::string tick_text(double v, double step) {
  const int digits = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  return fixed(v, digits);
}

std::string chart_svg(const std::string& title, const std::string& x_label, const std::string& y_label,
                      const std::vector<Series>& series, bool diagonal, const std::string& note) {
  double x1 = 0.0, y1 = 0.0;
  for (const auto& s : series)
    for (const auto& [x, y] : s.points) {
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  if (diagonal) x1 = y1 = std::max(x1, y1);
  x1 = x1 > 0 ? x1 * 1.05 : 1.0;
  y1 = y1 > 0 ? y1 * 1.05 : 1.0;
  const double x_step = nice_step(x1), y_step = nice_step(y1);
  x1 = std::ceil(x1 / x_step) * x_step;
  y1 = std::ceil(y1 / y_step) * y_step;
  const double w = kChartWidth - kLeft - kRight, h = kChartHeight - kBottom - kTop;
  const auto X = [&](double x) { return kLeft + x / x1 * w; };
  const auto Y = [&](double y) { return kBottom + y / y1 * h; };
  Svg svg(0.0, 0.0, kChartWidth, kChartHeight, 1.0);
  svg.rect(0, 0, kChartWidth, kChartHeight, "#ffffff");
  svg.rect(kLeft, kBottom, kLeft + w, kBottom + h, "#fafafa");
  for (double x = 0; x <= x1 + 1e-9; x += x_step) {
    svg.line(X(x), kBottom, X(x), kBottom + h, "#e0e0e0", 1.0);
    const std::string t = tick_text(x, x_step);
    svg.text(X(x) - 0.3 * kTickPx * double(t.size()), kBottom - 16, t, kTickPx, "#333333");
  }
  for (double y = 0; y <= y1 + 1e-9; y += y_step) {
    svg.line(kLeft, Y(y), kLeft + w, Y(y), "#e0e0e0", 1.0);
    const std::string t = tick_text(y, y_step);
    svg.text(kLeft - 8 - 0.6 * kTickPx * double(t.size()), Y(y) - 4, t, kTickPx, "#333333");
  }
  svg.line(kLeft, kBottom, kLeft + w, kBottom, "#333333", 1.2);
  svg.line(kLeft, kBottom, kLeft, kBottom + h, "#333333", 1.2);
  if (diagonal) svg.line(X(0), Y(0), X(x1), Y(y1), "#888888", 1.0);
  for (const auto& s : series)
    for (const auto& [x, y] : s.points) svg.circle(X(x), Y(y), kPointPx, s.colour, "none", 0.0, 0.75);
  svg.text(kLeft, kChartHeight - 22, title, kTitlePx, "#000000");
  svg.text(kLeft, kChartHeight - kTop + 12 + 4, y_label, kLabelPx, "#333333");
  svg.text(kLeft + w / 2 - 0.3 * kLabelPx * double(x_label.size()), 26, x_label, kLabelPx, "#333333");
  // The legend in the plot's top right corner, as wide as its longest entry.
  std::vector<std::string> entries;
  std::size_t longest = 0;
  for (const auto& s : series) {
    entries.push_back(s.name + " (" + std::to_string(s.points.size()) + ")");
    longest = std::max(longest, entries.back().size());
  }
  const double lx = kLeft + w - 18 - 0.6 * kLabelPx * double(longest);
  double ly = kBottom + h - 14;
  for (std::size_t i = 0; i < series.size(); ++i) {
    svg.circle(lx, ly + 4, kPointPx + 1, series[i].colour);
    svg.text(lx + 10, ly, entries[i], kLabelPx, "#333333");
    ly -= 16;
  }
  if (!note.empty()) svg.text(kLeft + w - 0.55 * kTickPx * double(note.size()), 8, note, kTickPx, "#777777");
  return svg.str();  // with its XML declaration
}

// Colours per series kind.
constexpr const char* kColourFwpg = "#d95f02";
constexpr const char* kColourPprm = "#7570b3";
constexpr const char* kColourTawsFirst = "#66a61e";
constexpr const char* kColourTaws = "#1b9e77";

// Spreads the variants of one problem size a little along x so that points do not hide each other.
double jitter(const RunRow& r, double offset) {
  return double(r.doughnuts) + offset + 0.04 * (double(r.variant) - 4.5);
}

std::string figure3(const SweepResults& s) {
  Series pts{"problems solved by both", kColourTaws, {}};
  std::size_t below = 0;
  for (const std::string& p : solved_by_all(s, {"taws", "fwpg"}, kEnd)) {
    const double f = best_by(*s.find("fwpg", p), kEnd, s.preferences())->duration;
    const double t = best_by(*s.find("taws", p), kEnd, s.preferences())->duration;
    pts.points.emplace_back(f, t);
    below += no_worse(t, f);
  }
  return chart_svg(
      "Figure 3: best plan duration, TAWS (y) vs FWPG (x)", "FWPG best plan duration (s)",
      "TAWS best plan duration (s)", {pts}, true,
      "on or below the line (TAWS no longer): " + std::to_string(below) + " of " + std::to_string(pts.points.size()));
}

std::string figure_vs_size(const SweepResults& s, int which) {
  // 4: time to solution; 5: penalty; 6: duration.
  std::vector<Series> series;
  const bool prefs = s.preferences();
  const auto add = [&](const char* approach, const char* name, const char* colour, double offset, bool first) {
    if (!s.has(approach)) return;
    Series out{name, colour, {}};
    const std::vector<std::string> both = solved_by_all(s, {"taws", "fwpg"}, kEnd);
    for (const std::string& p : s.has("fwpg") && s.has("taws") ? both : s.problems()) {
      const RunResults* r = s.find(approach, p);
      const SolutionRow* sol = r ? (first ? first_solution(*r) : best_by(*r, kEnd, prefs)) : nullptr;
      if (!sol) continue;
      const double y = which == 4 ? sol->seconds : which == 5 ? sol->penalty : sol->duration;
      out.points.emplace_back(jitter(r->run, offset), y);
    }
    series.push_back(std::move(out));
  };
  if (which == 4) {
    add("fwpg", "FWPG", kColourFwpg, -0.2, false);
    add("taws", "TAWS first", kColourTawsFirst, 0.0, true);
    add("taws", "TAWS best", kColourTaws, 0.2, false);
    return chart_svg("Figure 4: time to solution vs problem size", "doughnuts in the problem (NN)",
                     "seconds since the run started", series, false, "problems solved by TAWS and FWPG");
  }
  add("fwpg", "FWPG", kColourFwpg, -0.2, false);
  add("pprm", "PPRM", kColourPprm, 0.0, false);
  add("taws", "TAWS", kColourTaws, 0.2, false);
  if (which == 5) {
    return chart_svg("Figure 5: preference penalty (Eq. 2) of the best plan vs problem size",
                     "doughnuts in the problem (NN)", "penalty", series, false,
                     prefs ? "problems solved by TAWS and FWPG" : "no preferences in this sweep");
  }
  return chart_svg("Figure 6: best plan duration vs problem size", "doughnuts in the problem (NN)", "plan duration (s)",
                   series, false, "problems solved by TAWS and FWPG");
}

}  // namespace

const RunResults* SweepResults::find(const std::string& approach, const std::string& problem) const {
  const auto a = runs.find(approach);
  if (a == runs.end()) return nullptr;
  const auto p = a->second.find(problem);
  return p == a->second.end() ? nullptr : &p->second;
}

std::vector<std::string> SweepResults::problems() const {
  std::map<std::pair<int, int>, std::string> order;
  for (const auto& [_, by_problem] : runs)
    for (const auto& [p, r] : by_problem) order[{r.run.doughnuts, r.run.variant}] = p;
  std::vector<std::string> out;
  for (const auto& [_, p] : order) out.push_back(p);
  return out;
}

SweepResults load_sweep(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) fail(file.string(), "", "no such results database");
  const ResultsDb db(file, true);
  SweepResults s;
  s.file = file;
  s.meta = db.meta();
  if (const auto it = s.meta.find("prefs_kind"); it != s.meta.end()) s.prefs_kind = it->second;
  for (RunRow& r : db.runs()) {
    if (r.status == kRunRunning) continue;
    const std::string a = r.approach, p = r.problem;
    s.runs[a][p].run = std::move(r);
  }
  for (SolutionRow& sol : db.solutions()) {
    auto a = s.runs.find(sol.approach);
    if (a == s.runs.end()) continue;
    auto p = a->second.find(sol.problem);
    if (p == a->second.end()) continue;
    p->second.solutions.push_back(std::move(sol));
  }
  return s;
}

const SolutionRow* best_by(const RunResults& run, double t, bool preferences) {
  const SolutionRow* best = nullptr;
  for (const SolutionRow& s : run.solutions) {
    if (s.seconds > t) break;
    if (!best) {
      best = &s;
      continue;
    }
    // The SPEC §7 order (as better_solution): lowest penalty with preferences, then shortest.
    constexpr double kPenaltyTie = 1e-9;
    if (preferences) {
      const double scale = std::max({1.0, std::abs(s.penalty), std::abs(best->penalty)});
      if (s.penalty < best->penalty - kPenaltyTie * scale) {
        best = &s;
        continue;
      }
      if (best->penalty < s.penalty - kPenaltyTie * scale) continue;
    }
    if (s.duration < best->duration) best = &s;
  }
  return best;
}

Stat stat_of(const std::vector<double>& v) {
  Stat s;
  s.n = v.size();
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(ss / double(v.size() - 1));
  }
  return s;
}

Tables build_tables(const std::vector<SweepResults>& sweeps, const ReportOptions& options) {
  Tables t;
  if (sweeps.empty()) throw Error("report: expected at least one results database");
  const SweepResults& main = *table1_sweep(sweeps);
  table1(main, checkpoints_of(main, options), t.table1_md, t.table1_csv);

  std::ostringstream m, c;
  m << "## Table 2: accounting for hard constraints (left) and for constraints and preferences (right)\n\n"
       "Ours beside the paper's (Keren et al. 2021, Table 2). At the end of each run; statistics on the problems "
       "every approach solved (n); penalty = Eq. 2 over the preference plugins at the plan's waypoints.\n\n";
  c << "table,side,metric,approach,n,mean,sd,paper_mean,paper_sd\n";
  table2_side(sweep_of_kind(sweeps, {"hard"}), kPaperTable2Hard, "constraints", "Constraints (hard preferences only)",
              m, c);
  table2_side(sweep_of_kind(sweeps, {"hard+soft", "soft"}), kPaperTable2Prefs, "preferences",
              "Constraints and preferences", m, c);
  t.table2_md = m.str();
  t.table2_csv = c.str();

  std::optional<SweepResults> reference;
  if (options.reference) reference = load_sweep(*options.reference);
  std::ostringstream gm, gc;
  gap_table(sweeps, reference ? &*reference : nullptr, gm, gc);
  t.gap_md = gm.str();
  t.gap_csv = gc.str();

  std::ostringstream hm;
  hm << "## Headline\n\n";
  for (const SweepResults& s : sweeps) headline(s, hm);
  t.headline_md = hm.str();
  return t;
}

std::vector<std::filesystem::path> write_report(const std::vector<SweepResults>& sweeps,
                                                const std::filesystem::path& dir, const ReportOptions& options) {
  const Tables t = build_tables(sweeps, options);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) fail(dir.string(), "", "cannot create the report directory: " + ec.message());
  std::vector<std::filesystem::path> files;
  const auto put = [&](const std::string& name, const std::string& text) {
    write_file_atomic(dir / name, text);
    files.push_back(dir / name);
  };
  put("table1.md", t.table1_md);
  put("table1.csv", t.table1_csv);
  put("table2.md", t.table2_md);
  put("table2.csv", t.table2_csv);
  put("gap.md", t.gap_md);
  put("gap.csv", t.gap_csv);
  const SweepResults& main = *table1_sweep(sweeps);
  const SweepResults* pref = sweep_of_kind(sweeps, {"hard+soft", "soft", "hard"});
  if (!pref) pref = &main;
  put("figure3.svg", figure3(main));
  put("figure4.svg", figure_vs_size(main, 4));
  put("figure5.svg", figure_vs_size(*pref, 5));
  put("figure6.svg", figure_vs_size(*pref, 6));
  std::string report = "# taws benchmark report\n\n" + t.headline_md + t.table1_md + "\n" + t.table2_md + t.gap_md +
                       "## Figures\n\n"
                       "![Figure 3](figure3.svg)\n![Figure 4](figure4.svg)\n![Figure 5](figure5.svg)\n"
                       "![Figure 6](figure6.svg)\n";
  put("report.md", report);
  return files;
}

}  // namespace taws
