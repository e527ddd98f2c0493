#include "taws/planners/ExternalPlanner.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>

#include "planners/Subprocess.h"
#include "taws/core/Error.h"
#include "taws/core/Log.h"
#include "taws/pddl/PlanParser.h"
#include "taws/planners/EmbeddedPlanner.h"

namespace taws {

namespace {

// How much of each output stream messages and last_output() keep.
constexpr std::size_t kOutputTail = 4096;
// Longest line quoted in a message.
constexpr std::size_t kQuotedLine = 300;

// Fast Downward's driver exit codes (driver/returncodes.py).
constexpr int kFdTranslateUnsolvable = 10;
constexpr int kFdSearchUnsolvable = 11;
constexpr int kFdSearchUnsolvedIncomplete = 12;
constexpr int kFdTranslateOutOfMemory = 20;
constexpr int kFdTranslateOutOfTime = 21;
constexpr int kFdSearchOutOfMemory = 22;
constexpr int kFdSearchOutOfTime = 23;
constexpr int kFdSearchOutOfMemoryAndTime = 24;
// coreutils `timeout` (a planner wrapped in it, as in many planner scripts): the command timed out.
constexpr int kTimeoutCommandExpired = 124;

// A private directory (mkdtemp: mode 0700), removed with everything in it.
class PrivateDir {
 public:
  PrivateDir() {
    // TMPDIR, else /tmp; a TMPDIR that names no directory is said so (not a bare filesystem_error).
    const char* env = std::getenv("TMPDIR");
    const std::filesystem::path base = env && *env ? std::filesystem::path(env) : std::filesystem::path("/tmp");
    std::error_code ec;
    if (!std::filesystem::is_directory(base, ec)) {
      throw Error("external planner: " + std::string(env && *env ? "TMPDIR: '" : "'") + base.string() +
                  "' is not a directory (set TMPDIR to a writable folder)");
    }
    std::string pattern = (base / "taws-planner-XXXXXX").string();
    if (!::mkdtemp(pattern.data()))
      throw Error("external planner: cannot create a temporary directory in " + base.string() + ": " +
                  std::string(strerror(errno)));
    path_ = pattern;
  }
  ~PrivateDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  PrivateDir(const PrivateDir&) = delete;
  PrivateDir& operator=(const PrivateDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string read_bounded(const std::filesystem::path& p, std::uint64_t limit) {
  // The planner wrote this file: a FIFO or a device planted there is refused without blocking.
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return {};
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(p, ec);
  std::ifstream in(p, std::ios::binary);
  if (!in || ec) return {};
  std::string s(static_cast<std::size_t>(std::min<std::uint64_t>(size, limit)), '\0');
  in.read(s.data(), std::streamsize(s.size()));
  s.resize(std::size_t(in.gcount()));
  return s;
}

// Scratch files for one call: no fsync (write_file_atomic's durability costs
// tenths of a second per call and the folder is gone afterwards).
void write_scratch(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw Error(p.string() + ": cannot write the planner's input");
}

std::string tail(const std::string& s, std::size_t n) {
  return s.size() <= n ? s : s.substr(s.size() - n);
}

std::string last_line(const std::string& s) {
  std::size_t end = s.size();
  while (end > 0) {
    std::size_t b = s.rfind('\n', end - 1);
    b = b == std::string::npos ? 0 : b + 1;
    std::string line = s.substr(b, end - b);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.front()))) line.erase(line.begin());
    if (!line.empty()) return line.size() > kQuotedLine ? line.substr(0, kQuotedLine) + "..." : line;
    if (b == 0) break;
    end = b - 1;
  }
  return {};
}

// The number of a plan file's name: "plan" or "plan.SOL" -> -1; "plan.3" (Fast Downward's
// anytime searches), "plan_3", "plan_3.SOL" (LPG-td) -> 3; other names (a planner's logs such
// as "planner.log", backups) -> nullopt.
std::optional<long> plan_file_number(std::string name) {
  for (const char* suffix : {".SOL", ".sol"}) {
    const std::size_t n = ::strlen(suffix);
    if (name.size() > n && name.compare(name.size() - n, n, suffix) == 0) {
      name.resize(name.size() - n);
      break;
    }
  }
  if (name == "plan") return -1;
  if (name.size() < 6 || name.rfind("plan", 0) != 0 || (name[4] != '.' && name[4] != '_')) return std::nullopt;
  if (name.find_first_not_of("0123456789", 5) != std::string::npos) return std::nullopt;
  return std::strtol(name.c_str() + 5, nullptr, 10);
}

// Plan files the planner wrote: "plan", "plan.1", "plan.2", "plan_1.SOL", ... in order (numbers
// ascending).
std::vector<std::filesystem::path> plan_files(const std::filesystem::path& dir) {
  std::vector<std::pair<std::pair<long, std::string>, std::filesystem::path>> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const std::optional<long> number = plan_file_number(name);
    if (!number || !e.is_regular_file()) continue;
    found.push_back({{*number, name}, e.path()});
  }
  std::sort(found.begin(), found.end());
  std::vector<std::filesystem::path> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

std::string signal_name(int s) {
  const char* d = strsignal(s);
  return "signal " + std::to_string(s) + (d ? " (" + std::string(d) + ")" : "");
}

struct Candidate {
  std::string source;  // "stdout plan 2", "plan.1", ...
  std::vector<PlanAction> actions;
  std::string unreadable;  // a plan file that did not parse
};

}  // namespace

const char* to_string(PlannerPreset preset) {
  switch (preset) {
    case PlannerPreset::popf:
      return "popf";
    case PlannerPreset::optic:
      return "optic";
    case PlannerPreset::lpg:
      return "lpg";
    case PlannerPreset::fast_downward:
      return "fast-downward";
    case PlannerPreset::enhsp:
      return "enhsp";
    case PlannerPreset::custom:
      return "custom";
  }
  return "?";
}

std::optional<PlannerPreset> parse_planner_preset(std::string_view text) {
  for (PlannerPreset p : {PlannerPreset::popf, PlannerPreset::optic, PlannerPreset::lpg, PlannerPreset::fast_downward,
                          PlannerPreset::enhsp, PlannerPreset::custom})
    if (text == to_string(p)) return p;
  return std::nullopt;
}

PddlFlavour preset_flavour(PlannerPreset preset) {
  switch (preset) {
    case PlannerPreset::fast_downward:
      return PddlFlavour::classical;
    case PlannerPreset::enhsp:
      return PddlFlavour::numeric;
    default:
      return PddlFlavour::temporal;
  }
}

std::string preset_template(PlannerPreset preset, std::string_view binary) {
  switch (preset) {
    case PlannerPreset::popf:
      return "{bin} {domain} {problem}";
    // OPTIC keeps improving until the deadline: its last printed plan is taken.
    case PlannerPreset::optic:
      return "{bin} {domain} {problem}";
    case PlannerPreset::lpg:
      return "{bin} -o {domain} -f {problem} -out {plan} -n 1";
    // No shell: the search string needs no quotes.
    case PlannerPreset::fast_downward:
      return "{bin} --plan-file {plan} {domain} {problem} --search astar(lmcut())";
    case PlannerPreset::enhsp: {
      const bool jar = binary.size() >= 4 && binary.substr(binary.size() - 4) == ".jar";
      return std::string(jar ? "java -jar " : "") + "{bin} -o {domain} -f {problem} -planout {plan}";
    }
    case PlannerPreset::custom:
      return "";
  }
  return "";
}

std::vector<std::string> planner_argv(std::string_view command_template, const PlannerFiles& files) {
  const std::string where = "planner command '" + std::string(command_template) + "'";
  // Tokens first (so a substituted path with spaces stays one argument), then placeholders.
  std::vector<std::string> tokens;
  std::string current;
  bool have = false;
  char quote = 0;
  for (std::size_t i = 0; i < command_template.size(); ++i) {
    const char c = command_template[i];
    if (quote) {
      if (c == quote)
        quote = 0;
      else if (c == '\\' && quote == '"' && i + 1 < command_template.size())
        current += command_template[++i];
      else
        current += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      have = true;
    } else if (c == '\\' && i + 1 < command_template.size()) {
      current += command_template[++i];
      have = true;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      if (have) tokens.push_back(std::move(current));
      current.clear();
      have = false;
    } else {
      current += c;
      have = true;
    }
  }
  if (quote) throw Error(where + ": unbalanced " + std::string(1, quote) + " quote");
  if (have) tokens.push_back(std::move(current));
  if (tokens.empty()) throw Error(where + ": empty command");
  const std::map<std::string, const std::string*> values = {{"bin", &files.bin},
                                                            {"domain", &files.domain},
                                                            {"problem", &files.problem},
                                                            {"plan", &files.plan},
                                                            {"dir", &files.dir}};
  for (std::string& t : tokens) {
    std::string out;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] != '{') {
        out += t[i];
        continue;
      }
      const std::size_t close = t.find('}', i);
      if (close == std::string::npos) throw Error(where + ": '{' without '}'");
      const std::string key = t.substr(i + 1, close - i - 1);
      const auto it = values.find(key);
      if (it == values.end() || (key == "bin" && files.bin.empty()))
        throw Error(where + ": unknown placeholder {" + key + "} (expected {domain}, {problem}, {plan}, {dir}" +
                    (files.bin.empty() ? "" : ", {bin}") + ")");
      out += *it->second;
      i = close;
    }
    t = std::move(out);
  }
  return tokens;
}

ExternalPlanner::ExternalPlanner(ExternalPlannerOptions options) : options_(std::move(options)) {
  const std::string& c = options_.command;
  if (c.find_first_not_of(" \t") == std::string::npos)
    throw Error(std::string("planner ") + to_string(options_.preset) +
                ": expected the planner's binary path or a command template");
  if (options_.preset == PlannerPreset::custom || c.find('{') != std::string::npos) {
    template_ = c;
  } else {
    template_ = preset_template(options_.preset, c);
  }
  // Parse once now so a bad template fails before any planning.
  PlannerFiles probe{options_.preset == PlannerPreset::custom || c.find('{') != std::string::npos ? "" : c, "d", "p",
                     "o", "t"};
  planner_argv(template_, probe);
}

PddlFlavour ExternalPlanner::flavour() const {
  return options_.flavour.value_or(preset_flavour(options_.preset));
}

namespace {

// How a call without an accepted plan ends.
struct Outcome {
  PlanStatus status;
  std::string message;
};

// The call's files copied to keep_dir/call-N for inspection; a failure is only logged.
void keep_call_files(const std::filesystem::path& dir, const std::filesystem::path& keep_dir, std::size_t call,
                     const std::string& who) {
  std::error_code ec;
  const auto target = keep_dir / ("call-" + std::to_string(call));
  std::filesystem::create_directories(target, ec);
  std::filesystem::copy(
      dir, target, std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) log_warning(who + ": cannot keep its files in " + target.string() + ": " + ec.message());
}

// The plan files the planner wrote, oldest first, each read or its parse error kept.
std::vector<Candidate> plan_file_candidates(const std::filesystem::path& dir, std::uint64_t limit) {
  std::vector<Candidate> candidates;
  for (const auto& f : plan_files(dir)) {
    Candidate c;
    c.source = f.filename().string();
    try {
      c.actions = read_plan_text(read_bounded(f, limit), c.source).actions;
    } catch (const Error& e) {
      c.unreadable = e.what();
    }
    candidates.push_back(std::move(c));
  }
  return candidates;
}

// The newest candidate the validator accepts. A finished planner's last plan is its answer; a
// killed one's last may be cut short, so fall back. `rejection`: why the newest was rejected.
std::optional<Plan> accepted_plan(const std::vector<Candidate>& candidates, const TaskModel& model,
                                  const PddlNames& names, bool use_times, bool stopped, std::string& rejection) {
  for (std::size_t i = candidates.size(); i-- > 0;) {
    const Candidate& c = candidates[i];
    const ExternalPlanCheck check = c.unreadable.empty() ? check_external_plan(c.actions, model, names, use_times)
                                                         : ExternalPlanCheck{false, c.unreadable, {}};
    if (check.valid) return check.plan;
    if (rejection.empty()) rejection = c.source + ": " + check.reason;
    if (!stopped) break;
  }
  return std::nullopt;
}

// A planner that exited by itself: what its message or exit code says, if it says anything.
std::optional<Outcome> exit_outcome(const std::string& who, bool fd, const SubprocessResult& run,
                                    const std::string& unsolvable) {
  if (!unsolvable.empty()) return Outcome{PlanStatus::unsolvable, who + ": " + unsolvable};
  if (fd && (run.exit_code == kFdTranslateUnsolvable || run.exit_code == kFdSearchUnsolvable ||
             run.exit_code == kFdSearchUnsolvedIncomplete))
    return Outcome{PlanStatus::unsolvable, who + ": exit code " + std::to_string(run.exit_code) + " (no plan exists)"};
  if (fd && (run.exit_code == kFdTranslateOutOfTime || run.exit_code == kFdSearchOutOfTime))
    return Outcome{PlanStatus::timeout,
                   who + ": its own time limit ran out (exit code " + std::to_string(run.exit_code) + ")"};
  if (run.exit_code == kTimeoutCommandExpired)
    return Outcome{PlanStatus::timeout, who + ": its own time limit ran out (exit code 124, as `timeout` reports)"};
  // Out of memory is capacity too: the anytime loop should shrink the sample, as after a timeout.
  if (fd && (run.exit_code == kFdTranslateOutOfMemory || run.exit_code == kFdSearchOutOfMemory ||
             run.exit_code == kFdSearchOutOfMemoryAndTime))
    return Outcome{PlanStatus::timeout, who + ": out of memory (exit code " + std::to_string(run.exit_code) + ")"};
  return std::nullopt;
}

// What a call without an accepted plan comes to: the validator's rejection, the planner's own
// verdict, or how the process ended.
Outcome no_plan_outcome(const std::string& who, const ExternalPlannerOptions& options, const SubprocessResult& run,
                        const StopToken& stop, const PlannerOutput& printed, const std::string& out,
                        const std::string& err, const std::string& rejection) {
  const bool stopped = run.killed_at_deadline || run.output_overflow;
  if (!rejection.empty() && !stopped)
    return {PlanStatus::error, who + ": plan rejected by the validator: " + rejection};

  const std::string unsolvable =
      !printed.unsolvable.empty() ? printed.unsolvable : parse_planner_output(err).unsolvable;
  const bool fd = options.preset == PlannerPreset::fast_downward;
  if (!stopped && run.exited) {
    if (std::optional<Outcome> o = exit_outcome(who, fd, run, unsolvable)) return std::move(*o);
  }
  if (run.output_overflow)
    return {PlanStatus::error,
            who + ": stopped after more than " + std::to_string(options.output_limit_bytes >> 20) + " MiB of output"};
  if (run.killed_at_deadline) {
    std::string m = who + (stop.interrupted() ? ": interrupted" : ": no plan within the time limit");
    if (!rejection.empty()) m += " (last printed plan rejected: " + rejection + ")";
    return {PlanStatus::timeout, m};
  }
  const std::string said = last_line(err).empty() ? last_line(out) : last_line(err);
  if (!run.exited && run.signal == SIGXCPU)
    return {PlanStatus::timeout, who + ": its CPU time limit ran out (" + signal_name(run.signal) + ")"};
  if (!run.exited)
    return {PlanStatus::error, who + ": ended by " + signal_name(run.signal) + (said.empty() ? "" : ": " + said)};
  if (run.exit_code != 0)
    return {PlanStatus::error,
            who + ": exit code " + std::to_string(run.exit_code) + (said.empty() ? "" : ": " + said)};
  return {PlanStatus::error, who + ": finished without a plan" + (said.empty() ? "" : ": " + said)};
}

}  // namespace

PlannerResult ExternalPlanner::solve(const TaskModel& model, const StopToken& stop) {
  Stopwatch clock;
  PlannerResult result;
  const auto done = [&](PlanStatus status, std::string message = {}) {
    return result.finish(status, std::move(message), clock.seconds());
  };
  const std::string who = std::string("external planner ") + to_string(options_.preset);
  ++calls_;
  last_output_.clear();
  PddlNames names;
  PddlText text;
  try {
    validate_model(model);
    bool required = false;
    for (const auto& g : model.goal) required = required || g.at_least > 0;
    if (!required) {
      // Nothing to do: staying put is the plan; no planner needed (some reject an empty goal).
      result.plan = evaluate_plan(model, {});
      result.optimal = true;
      return done(PlanStatus::solved);
    }
    names = make_pddl_names(model, options_.vocabulary);
    text = write_pddl(model, names, flavour());
  } catch (const Error& e) {
    return done(PlanStatus::error, who + ": " + e.what());
  }

  std::optional<PrivateDir> dir;
  try {
    dir.emplace();
  } catch (const Error& e) {
    return done(PlanStatus::error, e.what());
  }
  const std::filesystem::path domain = dir->path() / "domain.pddl", problem = dir->path() / "problem.pddl",
                              plan = dir->path() / "plan";
  std::vector<std::string> argv;
  try {
    write_scratch(domain, text.domain);
    write_scratch(problem, text.problem);
    const bool uses_bin = options_.preset != PlannerPreset::custom && options_.command.find('{') == std::string::npos;
    argv = planner_argv(template_, {uses_bin ? options_.command : "", domain.string(), problem.string(), plan.string(),
                                    dir->path().string()});
  } catch (const Error& e) {
    return done(PlanStatus::error, who + ": " + e.what());
  }

  SubprocessOptions so;
  so.working_dir = dir->path();  // planners such as Fast Downward write scratch files into their
                                 // working directory
  so.stdout_file = dir->path() / "stdout.txt";
  so.stderr_file = dir->path() / "stderr.txt";
  so.grace_seconds = options_.grace_seconds;
  so.output_limit_bytes = options_.output_limit_bytes;
  const SubprocessResult run = run_subprocess(argv, stop, so);
  if (!options_.keep_dir.empty()) keep_call_files(dir->path(), options_.keep_dir, calls_, who);
  if (!run.started) return done(PlanStatus::error, who + ": cannot run '" + argv[0] + "': " + run.start_error);
  const std::string out = read_bounded(so.stdout_file, options_.output_limit_bytes);
  const std::string err = read_bounded(so.stderr_file, options_.output_limit_bytes);
  last_output_ = tail(out, kOutputTail) + tail(err, kOutputTail);
  if (run.group_left_running)
    log_warning(who + ": processes of its group outlived SIGKILL (pgid " + std::to_string(run.pid) + ")");

  // Candidate plans, oldest first: the plan files it wrote, else the plans it printed.
  std::vector<Candidate> candidates = plan_file_candidates(dir->path(), options_.output_limit_bytes);
  const PlannerOutput printed = parse_planner_output(out);
  if (candidates.empty()) {
    for (std::size_t i = 0; i < printed.plans.size(); ++i)
      candidates.push_back({"printed plan " + std::to_string(i + 1), printed.plans[i].actions, ""});
  }
  const bool stopped = run.killed_at_deadline || run.output_overflow;
  std::string rejection;
  if (std::optional<Plan> p =
          accepted_plan(candidates, model, names, flavour() == PddlFlavour::temporal, stopped, rejection)) {
    result.plan = std::move(*p);
    return done(PlanStatus::solved);
  }
  Outcome o = no_plan_outcome(who, options_, run, stop, printed, out, err, rejection);
  return done(o.status, std::move(o.message));
}

}  // namespace taws
