#pragma once
// The benchmark's results database (SQLite, WAL): one row per run keyed by
// (approach, problem), one row per solution of the run's anytime trace (the
// first and every improvement) with its time stamp, and the
// sweep's settings. Every row is written in its own transaction as it happens,
// so a sweep killed at any moment keeps everything it finished; a run row goes
// running -> done | crashed | overrun | error, and a row left `running` by a
// killed sweep is redone on resume.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace taws {

// Run statuses (the harness's view; `result` holds the planner's).
inline constexpr const char* kRunRunning = "running";
inline constexpr const char* kRunDone = "done";
inline constexpr const char* kRunCrashed = "crashed";
inline constexpr const char* kRunOverrun = "overrun";
inline constexpr const char* kRunError = "error";

struct RunRow {
  std::string approach;  // taws | fwpg | pprm | reference
  std::string problem;   // e.g. simple_house_05doughnuts_variant03
  int doughnuts = 0;
  int variant = 0;
  std::string status = kRunRunning;
  std::string result;  // solved | unsolvable | timeout | error (empty until done)
  std::string message;
  std::string stop_reason;
  int attempt = 0;
  std::string started_at;  // UTC, ISO 8601
  double wall_seconds = 0.0;
  std::optional<double> roadmap_seconds;
  std::optional<long long> roadmap_nodes;
  long long planner_calls = 0;
  double mean_waypoints = 0.0;
  long long solutions = 0;
  std::optional<double> first_seconds, first_duration, first_penalty;
  std::optional<double> best_seconds, best_duration, best_penalty, best_distance;
  std::optional<long long> best_waypoints;
  long long hard_violations = 0;  // in the best plan
  bool proven_optimal = false;
  std::string host;
  std::string worker;  // "shard I/N" or "rank R/P"
};

struct SolutionRow {
  std::string approach;
  std::string problem;
  int index = 0;         // order found
  double seconds = 0.0;  // since the run started (DPRM build included for TAWS, FWPG, reference)
  double duration = 0.0;
  double penalty = 0.0;
  double distance = 0.0;
  long long waypoints = 0;
  long long call = 0;
  long long hard_violations = 0;
};

class ResultsDb {
 public:
  // Opens (creating when allowed) the database and its schema. Throws Error naming the file.
  explicit ResultsDb(const std::filesystem::path& file, bool read_only = false);
  ~ResultsDb();
  ResultsDb(const ResultsDb&) = delete;
  ResultsDb& operator=(const ResultsDb&) = delete;

  const std::filesystem::path& file() const { return file_; }

  std::map<std::string, std::string> meta() const;
  void set_meta(const std::string& key, const std::string& value);
  // Records `settings` on first use; afterwards throws Error unless every key
  // recorded before has the same value (a resumed sweep must be the same sweep).
  void require_meta(const std::map<std::string, std::string>& settings);

  std::optional<RunRow> run(const std::string& approach, const std::string& problem) const;
  std::vector<RunRow> runs() const;
  // Every solution, ordered by approach, problem and index.
  std::vector<SolutionRow> solutions() const;

  // Starts (or restarts) a run: inserts the row if absent, sets it running,
  // counts the attempt and drops solutions of an earlier unfinished attempt.
  void begin_run(const RunRow& row);
  void add_solution(const SolutionRow& row);
  // Writes every column of the run row.
  void finish_run(const RunRow& row);
  // Marks a run that is still `running` as crashed / overrun / error.
  void mark_failed(const std::string& approach, const std::string& problem, const std::string& status,
                   const std::string& message, double wall_seconds);

  // Copies every finished run (and its solutions) of `other` that this
  // database lacks or holds unfinished; returns how many runs were copied.
  std::size_t merge_from(const std::filesystem::path& other);

 private:
  void exec(const std::string& sql);
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
};

}  // namespace taws
