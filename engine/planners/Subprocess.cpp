#include "planners/Subprocess.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace taws {

namespace {

// Poll interval: short at first (fast planners answer in milliseconds), then capped.
constexpr auto kFirstPoll = std::chrono::microseconds(500);
constexpr auto kLongestPoll = std::chrono::milliseconds(10);
// How long to wait for the group to vanish after SIGKILL (zombies excluded).
constexpr double kGroupGoneSeconds = 5.0;
// Signals a planner must see with their default action even if taws changed them.
constexpr int kDefaultSignals[] = {SIGPIPE, SIGINT,  SIGTERM, SIGHUP, SIGQUIT,
                                   SIGCHLD, SIGALRM, SIGUSR1, SIGUSR2};

std::uint64_t bytes_in(const std::filesystem::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? std::uint64_t(st.st_size) : 0;
}

// Reaps `pid` if it has ended; true when reaped (status filled).
bool try_reap(pid_t pid, int& status) {
  while (true) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) return true;
    if (w == 0) return false;
    if (errno == EINTR) continue;
    status = 0;  // ECHILD: already reaped elsewhere (SIGCHLD ignored); treat as ended
    return true;
  }
}

void reap_blocking(pid_t pid, int& status) {
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      status = 0;
      return;
    }
  }
}

class SpawnSetup {
 public:
  SpawnSetup() {
    ::posix_spawn_file_actions_init(&actions_);
    ::posix_spawnattr_init(&attr_);
  }
  ~SpawnSetup() {
    ::posix_spawn_file_actions_destroy(&actions_);
    ::posix_spawnattr_destroy(&attr_);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
  posix_spawn_file_actions_t actions_;
  posix_spawnattr_t attr_;
};

}  // namespace

bool process_group_alive(pid_t pgid) {
  if (pgid <= 0) return false;
  if (::kill(-pgid, 0) != 0 && errno == ESRCH) return false;
  // Something is in the group: find a member that is not a zombie.
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 1));
    char state = '?';
    long ppid = 0, pgrp = 0;
    if (!(rest >> state >> ppid >> pgrp)) continue;
    if (pgrp == pgid && state != 'Z' && state != 'X') return true;
  }
  return false;
}

SubprocessResult run_subprocess(const std::vector<std::string>& argv, const Deadline& deadline,
                                const SubprocessOptions& options) {
  Stopwatch clock;
  SubprocessResult r;
  if (argv.empty() || argv[0].empty()) {
    r.start_error = "empty command";
    return r;
  }
  // The child changes directory before exec: make a relative program path absolute first.
  std::string program = argv[0];
  if (program.find('/') != std::string::npos && program[0] != '/')
    program = std::filesystem::absolute(program).lexically_normal().string();

  SpawnSetup setup;
  ::posix_spawn_file_actions_addopen(&setup.actions_, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  ::posix_spawn_file_actions_addopen(&setup.actions_, STDOUT_FILENO, options.stdout_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ::posix_spawn_file_actions_addopen(&setup.actions_, STDERR_FILENO, options.stderr_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (!options.working_dir.empty())
    ::posix_spawn_file_actions_addchdir_np(&setup.actions_, options.working_dir.c_str());
  // A new process group (pgid = its pid), an empty signal mask, default signal actions.
  ::posix_spawnattr_setflags(
      &setup.attr_, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  ::posix_spawnattr_setpgroup(&setup.attr_, 0);
  sigset_t mask;
  sigemptyset(&mask);
  ::posix_spawnattr_setsigmask(&setup.attr_, &mask);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (int s : kDefaultSignals) sigaddset(&defaults, s);
  ::posix_spawnattr_setsigdefault(&setup.attr_, &defaults);

  std::vector<char*> args;
  args.push_back(program.data());
  std::vector<std::string> copies(argv.begin() + 1, argv.end());
  for (std::string& a : copies) args.push_back(a.data());
  args.push_back(nullptr);

  pid_t pid = -1;
  const bool search_path = program.find('/') == std::string::npos;
  const int rc = search_path ? ::posix_spawnp(&pid, program.c_str(), &setup.actions_, &setup.attr_,
                                              args.data(), environ)
                             : ::posix_spawn(&pid, program.c_str(), &setup.actions_, &setup.attr_,
                                             args.data(), environ);
  if (rc != 0) {
    r.start_error = std::strerror(rc);
    r.seconds = clock.seconds();
    return r;
  }
  r.started = true;
  r.pid = pid;

  int status = 0;
  bool reaped = false;
  auto poll = std::chrono::duration_cast<std::chrono::microseconds>(kFirstPoll);
  while (true) {
    if (try_reap(pid, status)) {
      reaped = true;
      break;
    }
    if (deadline.expired()) {
      r.killed_at_deadline = true;
      break;
    }
    if (bytes_in(options.stdout_file) + bytes_in(options.stderr_file) >
        options.output_limit_bytes) {
      r.output_overflow = true;
      break;
    }
    std::this_thread::sleep_for(poll);
    poll = std::min(poll * 2, std::chrono::duration_cast<std::chrono::microseconds>(kLongestPoll));
  }
  if (!reaped) {
    // Ask politely (a planner may flush its best plan), then insist.
    ::kill(-pid, SIGTERM);
    Stopwatch grace;
    while (!reaped && grace.seconds() < options.grace_seconds) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      reaped = try_reap(pid, status);
    }
    ::kill(-pid, SIGKILL);
    if (!reaped) reap_blocking(pid, status);
  }
  // Whatever the program left behind in its group goes too (the group id stays
  // reserved while any member lives, so this reaches only that group).
  if (process_group_alive(pid)) {
    ::kill(-pid, SIGKILL);
    Stopwatch wait;
    while (process_group_alive(pid) && wait.seconds() < kGroupGoneSeconds)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    r.group_left_running = process_group_alive(pid);
  }
  if (WIFEXITED(status)) {
    r.exited = true;
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  r.seconds = clock.seconds();
  return r;
}

}  // namespace taws
