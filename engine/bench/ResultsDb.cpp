#include "taws/bench/ResultsDb.h"

#include <sqlite3.h>

#include <utility>

#include "taws/core/Error.h"

namespace taws {

namespace {

// Writers of one database (the sweep and its run processes) wait this long for
// each other's transactions.
constexpr int kBusyTimeoutMs = 60000;

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs(
  approach TEXT NOT NULL,
  problem TEXT NOT NULL,
  doughnuts INTEGER NOT NULL,
  variant INTEGER NOT NULL,
  status TEXT NOT NULL,
  result TEXT,
  message TEXT,
  stop_reason TEXT,
  attempt INTEGER NOT NULL DEFAULT 0,
  started_at TEXT,
  wall_seconds REAL,
  roadmap_seconds REAL,
  roadmap_nodes INTEGER,
  planner_calls INTEGER,
  mean_waypoints REAL,
  solutions INTEGER,
  first_seconds REAL,
  first_duration REAL,
  first_penalty REAL,
  best_seconds REAL,
  best_duration REAL,
  best_penalty REAL,
  best_distance REAL,
  best_waypoints INTEGER,
  hard_violations INTEGER,
  proven_optimal INTEGER,
  host TEXT,
  worker TEXT,
  PRIMARY KEY(approach, problem));
CREATE TABLE IF NOT EXISTS solutions(
  approach TEXT NOT NULL,
  problem TEXT NOT NULL,
  idx INTEGER NOT NULL,
  seconds REAL NOT NULL,
  duration REAL NOT NULL,
  penalty REAL NOT NULL,
  distance REAL,
  waypoints INTEGER,
  call INTEGER,
  hard_violations INTEGER,
  PRIMARY KEY(approach, problem, idx));
)sql";

constexpr const char* kRunColumns =
    "approach, problem, doughnuts, variant, status, result, message, stop_reason, attempt, started_at, "
    "wall_seconds, roadmap_seconds, roadmap_nodes, planner_calls, mean_waypoints, solutions, first_seconds, "
    "first_duration, first_penalty, best_seconds, best_duration, best_penalty, best_distance, best_waypoints, "
    "hard_violations, proven_optimal, host, worker";

// A prepared statement with positional binding and typed reads.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::filesystem::path& file) : db_(db), file_(file) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) fail_here("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(const std::string& v) {
    sqlite3_bind_text(stmt_, ++arg_, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(const char* v) { return bind(std::string(v)); }
  Statement& bind(double v) {
    sqlite3_bind_double(stmt_, ++arg_, v);
    return *this;
  }
  Statement& bind(long long v) {
    sqlite3_bind_int64(stmt_, ++arg_, v);
    return *this;
  }
  Statement& bind(int v) { return bind(static_cast<long long>(v)); }
  Statement& bind(bool v) { return bind(static_cast<long long>(v ? 1 : 0)); }
  template <class T>
  Statement& bind(const std::optional<T>& v) {
    if (v) return bind(*v);
    sqlite3_bind_null(stmt_, ++arg_);
    return *this;
  }

  // True while there is a row to read.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail_here("step");
  }
  void run() {
    while (step()) {
    }
  }

  bool null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p ? std::string(reinterpret_cast<const char*>(p), std::size_t(sqlite3_column_bytes(stmt_, col)))
             : std::string();
  }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  long long integer(int col) const { return sqlite3_column_int64(stmt_, col); }
  std::optional<double> opt_real(int col) const { return null(col) ? std::nullopt : std::optional<double>(real(col)); }
  std::optional<long long> opt_integer(int col) const {
    return null(col) ? std::nullopt : std::optional<long long>(integer(col));
  }

 private:
  [[noreturn]] void fail_here(const char* what) const {
    fail(file_.string(), "", std::string("SQLite ") + what + " failed: " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  std::filesystem::path file_;
  sqlite3_stmt* stmt_ = nullptr;
  int arg_ = 0;
};

RunRow read_run(const Statement& s) {
  RunRow r;
  int c = 0;
  r.approach = s.text(c++);
  r.problem = s.text(c++);
  r.doughnuts = static_cast<int>(s.integer(c++));
  r.variant = static_cast<int>(s.integer(c++));
  r.status = s.text(c++);
  r.result = s.text(c++);
  r.message = s.text(c++);
  r.stop_reason = s.text(c++);
  r.attempt = static_cast<int>(s.integer(c++));
  r.started_at = s.text(c++);
  r.wall_seconds = s.real(c++);
  r.roadmap_seconds = s.opt_real(c++);
  r.roadmap_nodes = s.opt_integer(c++);
  r.planner_calls = s.integer(c++);
  r.mean_waypoints = s.real(c++);
  r.solutions = s.integer(c++);
  r.first_seconds = s.opt_real(c++);
  r.first_duration = s.opt_real(c++);
  r.first_penalty = s.opt_real(c++);
  r.best_seconds = s.opt_real(c++);
  r.best_duration = s.opt_real(c++);
  r.best_penalty = s.opt_real(c++);
  r.best_distance = s.opt_real(c++);
  r.best_waypoints = s.opt_integer(c++);
  r.hard_violations = s.integer(c++);
  r.proven_optimal = s.integer(c++) != 0;
  r.host = s.text(c++);
  r.worker = s.text(c++);
  return r;
}

void bind_run_values(Statement& s, const RunRow& r) {
  s.bind(r.doughnuts)
      .bind(r.variant)
      .bind(r.status)
      .bind(r.result)
      .bind(r.message)
      .bind(r.stop_reason)
      .bind(r.attempt)
      .bind(r.started_at)
      .bind(r.wall_seconds)
      .bind(r.roadmap_seconds)
      .bind(r.roadmap_nodes)
      .bind(r.planner_calls)
      .bind(r.mean_waypoints)
      .bind(r.solutions)
      .bind(r.first_seconds)
      .bind(r.first_duration)
      .bind(r.first_penalty)
      .bind(r.best_seconds)
      .bind(r.best_duration)
      .bind(r.best_penalty)
      .bind(r.best_distance)
      .bind(r.best_waypoints)
      .bind(r.hard_violations)
      .bind(r.proven_optimal)
      .bind(r.host)
      .bind(r.worker);
}

}  // namespace

ResultsDb::ResultsDb(const std::filesystem::path& file, bool read_only) : file_(file) {
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(file.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    fail(file.string(), "", "cannot open the results database: " + why);
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  try {
    if (!read_only) {
      // WAL: readers never block the writer. NORMAL: a committed row survives any
      // crash or kill of the process (the sweep's case) without an fsync per row;
      // only a power loss may drop the last rows, whose runs a resume redoes.
      exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
      exec(kSchema);
    } else {
      Statement s(db_, "SELECT count(*) FROM sqlite_master WHERE name IN ('runs', 'solutions', 'meta')", file_);
      if (!s.step() || s.integer(0) != 3) fail(file.string(), "", "not a taws results database (made by taws bench)");
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultsDb::~ResultsDb() {
  if (db_) sqlite3_close(db_);
}

void ResultsDb::exec(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string why = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    fail(file_.string(), "", "SQLite: " + why);
  }
}

std::map<std::string, std::string> ResultsDb::meta() const {
  std::map<std::string, std::string> out;
  Statement s(db_, "SELECT key, value FROM meta", file_);
  while (s.step()) out[s.text(0)] = s.text(1);
  return out;
}

void ResultsDb::set_meta(const std::string& key, const std::string& value) {
  Statement(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)", file_).bind(key).bind(value).run();
}

void ResultsDb::require_meta(const std::map<std::string, std::string>& settings) {
  const auto known = meta();
  for (const auto& [key, value] : settings) {
    const auto it = known.find(key);
    if (it != known.end() && it->second != value) {
      fail(file_.string(), "meta." + key,
           "this database holds a sweep made with '" + it->second + "', not '" + value +
               "' (resume with the same arguments, or write to another --out)");
    }
  }
  exec("BEGIN IMMEDIATE");
  try {
    for (const auto& [key, value] : settings) {
      Statement(db_, "INSERT OR IGNORE INTO meta(key, value) VALUES(?, ?)", file_).bind(key).bind(value).run();
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::optional<RunRow> ResultsDb::run(const std::string& approach, const std::string& problem) const {
  Statement s(db_, std::string("SELECT ") + kRunColumns + " FROM runs WHERE approach = ? AND problem = ?", file_);
  s.bind(approach).bind(problem);
  if (!s.step()) return std::nullopt;
  return read_run(s);
}

std::vector<RunRow> ResultsDb::runs() const {
  std::vector<RunRow> out;
  Statement s(db_, std::string("SELECT ") + kRunColumns + " FROM runs ORDER BY doughnuts, variant, approach", file_);
  while (s.step()) out.push_back(read_run(s));
  return out;
}

std::vector<SolutionRow> ResultsDb::solutions() const {
  std::vector<SolutionRow> out;
  Statement s(db_,
              "SELECT approach, problem, idx, seconds, duration, penalty, distance, waypoints, call, hard_violations "
              "FROM solutions ORDER BY approach, problem, idx",
              file_);
  while (s.step()) {
    SolutionRow r;
    r.approach = s.text(0);
    r.problem = s.text(1);
    r.index = static_cast<int>(s.integer(2));
    r.seconds = s.real(3);
    r.duration = s.real(4);
    r.penalty = s.real(5);
    r.distance = s.real(6);
    r.waypoints = s.integer(7);
    r.call = s.integer(8);
    r.hard_violations = s.integer(9);
    out.push_back(std::move(r));
  }
  return out;
}

void ResultsDb::begin_run(const RunRow& row) {
  exec("BEGIN IMMEDIATE");
  try {
    Statement ins(
        db_, "INSERT OR IGNORE INTO runs(approach, problem, doughnuts, variant, status) VALUES(?, ?, ?, ?, ?)", file_);
    ins.bind(row.approach).bind(row.problem).bind(row.doughnuts).bind(row.variant).bind(kRunRunning).run();
    Statement up(
        db_,
        "UPDATE runs SET status = ?, result = NULL, message = NULL, stop_reason = NULL, attempt = attempt + 1, "
        "started_at = ?, wall_seconds = NULL, solutions = 0, first_seconds = NULL, best_seconds = NULL, "
        "best_duration = NULL, host = ?, worker = ? WHERE approach = ? AND problem = ?",
        file_);
    up.bind(kRunRunning)
        .bind(row.started_at)
        .bind(row.host)
        .bind(row.worker)
        .bind(row.approach)
        .bind(row.problem)
        .run();
    Statement del(db_, "DELETE FROM solutions WHERE approach = ? AND problem = ?", file_);
    del.bind(row.approach).bind(row.problem).run();
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void ResultsDb::add_solution(const SolutionRow& r) {
  Statement s(
      db_,
      "INSERT OR IGNORE INTO solutions(approach, problem, idx, seconds, duration, penalty, distance, waypoints, "
      "call, hard_violations) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
      file_);
  s.bind(r.approach)
      .bind(r.problem)
      .bind(r.index)
      .bind(r.seconds)
      .bind(r.duration)
      .bind(r.penalty)
      .bind(r.distance)
      .bind(r.waypoints)
      .bind(r.call)
      .bind(r.hard_violations)
      .run();
}

void ResultsDb::finish_run(const RunRow& r) {
  Statement s(db_,
              "UPDATE runs SET doughnuts = ?, variant = ?, status = ?, result = ?, message = ?, stop_reason = ?, "
              "attempt = ?, started_at = ?, wall_seconds = ?, roadmap_seconds = ?, roadmap_nodes = ?, "
              "planner_calls = ?, mean_waypoints = ?, solutions = ?, first_seconds = ?, first_duration = ?, "
              "first_penalty = ?, best_seconds = ?, best_duration = ?, best_penalty = ?, best_distance = ?, "
              "best_waypoints = ?, hard_violations = ?, proven_optimal = ?, host = ?, worker = ? "
              "WHERE approach = ? AND problem = ?",
              file_);
  bind_run_values(s, r);
  s.bind(r.approach).bind(r.problem).run();
}

void ResultsDb::mark_failed(const std::string& approach, const std::string& problem, const std::string& status,
                            const std::string& message, double wall_seconds) {
  Statement s(db_,
              "UPDATE runs SET status = ?, message = ?, wall_seconds = ? WHERE approach = ? AND problem = ? AND "
              "status = ?",
              file_);
  s.bind(status).bind(message).bind(wall_seconds).bind(approach).bind(problem).bind(kRunRunning).run();
}

std::size_t ResultsDb::merge_from(const std::filesystem::path& other) {
  {
    // Validates the other file before attaching it.
    const ResultsDb probe(other, true);
    const auto theirs = probe.meta();
    const auto ours = meta();
    for (const auto& [key, value] : theirs) {
      const auto it = ours.find(key);
      if (key != "checkpoints" && key != "approaches" && it != ours.end() && it->second != value) {
        fail(other.string(), "meta." + key,
             "made with '" + value + "', but " + file_.string() + " with '" + it->second + "': not the same sweep");
      }
    }
  }
  Statement(db_, "ATTACH DATABASE ? AS src", file_).bind(other.string()).run();
  std::size_t copied = 0;
  try {
    exec("BEGIN IMMEDIATE");
    exec("CREATE TEMP TABLE IF NOT EXISTS merge_keys(approach TEXT, problem TEXT); DELETE FROM merge_keys;");
    exec(
        "INSERT INTO merge_keys SELECT s.approach, s.problem FROM src.runs s LEFT JOIN main.runs m "
        "ON m.approach = s.approach AND m.problem = s.problem "
        "WHERE s.status != 'running' AND (m.status IS NULL OR m.status = 'running')");
    exec("DELETE FROM main.solutions WHERE (approach, problem) IN (SELECT approach, problem FROM merge_keys)");
    exec(std::string("INSERT OR REPLACE INTO main.runs(") + kRunColumns + ") SELECT " + kRunColumns +
         " FROM src.runs WHERE (approach, problem) IN (SELECT approach, problem FROM merge_keys)");
    exec(
        "INSERT OR IGNORE INTO main.solutions SELECT * FROM src.solutions "
        "WHERE (approach, problem) IN (SELECT approach, problem FROM merge_keys)");
    exec("INSERT OR IGNORE INTO main.meta SELECT * FROM src.meta");
    Statement count(db_, "SELECT count(*) FROM merge_keys", file_);
    if (count.step()) copied = static_cast<std::size_t>(count.integer(0));
    exec("DELETE FROM merge_keys; COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_exec(db_, "DETACH DATABASE src", nullptr, nullptr, nullptr);
    throw;
  }
  exec("DETACH DATABASE src");
  return copied;
}

}  // namespace taws
