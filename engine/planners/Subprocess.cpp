#include "planners/Subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace taws {

namespace {

// Checks of deadline and output size: at most kLongestPoll apart. Without a pidfd to
// wake on the program's end, the wait between checks starts short (fast planners
// answer in milliseconds) and doubles up to that.
constexpr auto kFirstPoll = std::chrono::microseconds(500);
constexpr auto kLongestPoll = std::chrono::milliseconds(10);
// How long to wait for the group to vanish after SIGKILL (zombies excluded).
constexpr double kGroupGoneSeconds = 5.0;
// Signals a planner must see with their default action even if taws changed them.
constexpr int kDefaultSignals[] = {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD, SIGALRM, SIGUSR1, SIGUSR2};

std::uint64_t bytes_in(const std::filesystem::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? std::uint64_t(st.st_size) : 0;
}

// True once `pid` has ended. It is left unreaped (a zombie), so its pid, which is
// also the group's id, cannot be given to another process while the group is
// being dealt with.
bool has_ended(pid_t pid, bool block) {
  while (true) {
    siginfo_t info{};
    const int rc = ::waitid(P_PID, id_t(pid), &info, WEXITED | WNOWAIT | (block ? 0 : WNOHANG));
    if (rc == 0) return info.si_pid == pid;  // WNOHANG: si_pid stays 0 while it runs
    if (errno == EINTR) continue;
    return true;  // ECHILD: already reaped elsewhere (SIGCHLD ignored); treat as ended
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

// A pidfd (Linux 5.3+) to sleep on until the program ends; invalid elsewhere,
// and then the caller polls.
class PidFd {
 public:
  explicit PidFd(pid_t pid) {
#ifdef SYS_pidfd_open
    fd_ = int(::syscall(SYS_pidfd_open, pid, 0));
#else
    (void)pid;
#endif
  }
  ~PidFd() {
    if (fd_ >= 0) ::close(fd_);
  }
  PidFd(const PidFd&) = delete;
  PidFd& operator=(const PidFd&) = delete;
  bool valid() const {
    return fd_ >= 0;
  }
  void wait_ms(int ms) const {
    pollfd p{fd_, POLLIN, 0};
    ::poll(&p, 1, ms);  // EINTR or a timeout: the caller checks again
  }

 private:
  int fd_ = -1;
};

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

namespace {

// Standard streams to /dev/null and the output files, the working directory,
// and a new process group with a clean signal state.
void configure_spawn(SpawnSetup& setup, const SubprocessOptions& options) {
  ::posix_spawn_file_actions_addopen(&setup.actions_, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  ::posix_spawn_file_actions_addopen(&setup.actions_, STDOUT_FILENO, options.stdout_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ::posix_spawn_file_actions_addopen(&setup.actions_, STDERR_FILENO, options.stderr_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (!options.working_dir.empty())
    ::posix_spawn_file_actions_addchdir_np(&setup.actions_, options.working_dir.c_str());
#if defined(__GLIBC__) && __GLIBC_PREREQ(2, 34)
  // Nothing else taws holds open (databases, logs, sockets) reaches the planner.
  ::posix_spawn_file_actions_addclosefrom_np(&setup.actions_, STDERR_FILENO + 1);
#endif
  // A new process group (pgid = its pid), an empty signal mask, default signal actions.
  ::posix_spawnattr_setflags(&setup.attr_, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  ::posix_spawnattr_setpgroup(&setup.attr_, 0);
  sigset_t mask;
  sigemptyset(&mask);
  ::posix_spawnattr_setsigmask(&setup.attr_, &mask);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (int s : kDefaultSignals) sigaddset(&defaults, s);
  ::posix_spawnattr_setsigdefault(&setup.attr_, &defaults);
}

// Waits until the program ends (true), or until `stop` or the output bound ends
// the wait (false, with the reason set in r).
bool watch(pid_t pid, const PidFd& pidfd, const StopToken& stop, const SubprocessOptions& options,
           SubprocessResult& r) {
  auto poll = std::chrono::duration_cast<std::chrono::microseconds>(kFirstPoll);
  while (true) {
    if (has_ended(pid, false)) return true;
    if (stop.stop_requested()) {
      r.killed_at_deadline = true;
      return false;
    }
    if (bytes_in(options.stdout_file) + bytes_in(options.stderr_file) > options.output_limit_bytes) {
      r.output_overflow = true;
      return false;
    }
    if (pidfd.valid()) {
      // Wakes the moment the program ends, else at the next check of deadline and output.
      const double left_ms = stop.remaining() * 1e3;
      const auto step = std::chrono::duration_cast<std::chrono::milliseconds>(kLongestPoll).count();
      pidfd.wait_ms(int(std::clamp(std::ceil(left_ms), 1.0, double(step))));
      continue;
    }
    std::this_thread::sleep_for(poll);
    poll = std::min(poll * 2, std::chrono::duration_cast<std::chrono::microseconds>(kLongestPoll));
  }
}

// Ends the program if it still runs, then whatever it left in its group; the
// program itself stays unreaped.
void end_group(pid_t pid, bool ended, const SubprocessOptions& options, SubprocessResult& r) {
  if (!ended) {
    // Ask politely (a planner may flush its best plan), then insist.
    ::kill(-pid, SIGTERM);
    Stopwatch grace;
    while (!ended && grace.seconds() < options.grace_seconds) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      ended = has_ended(pid, false);
    }
    if (!ended) ::kill(-pid, SIGKILL);
    has_ended(pid, true);
  }
  // Whatever the program left behind in its group goes too. The program is not
  // reaped yet, so the group id is still its own and this reaches only that group.
  if (process_group_alive(pid)) {
    ::kill(-pid, SIGKILL);
    Stopwatch wait;
    while (process_group_alive(pid) && wait.seconds() < kGroupGoneSeconds)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    r.group_left_running = process_group_alive(pid);
  }
}

}  // namespace

SubprocessResult run_subprocess(const std::vector<std::string>& argv, const StopToken& stop,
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
  configure_spawn(setup, options);

  std::vector<char*> args;
  args.push_back(program.data());
  std::vector<std::string> copies(argv.begin() + 1, argv.end());
  for (std::string& a : copies) args.push_back(a.data());
  args.push_back(nullptr);

  pid_t pid = -1;
  const bool search_path = program.find('/') == std::string::npos;
  const int rc = search_path
                     ? ::posix_spawnp(&pid, program.c_str(), &setup.actions_, &setup.attr_, args.data(), environ)
                     : ::posix_spawn(&pid, program.c_str(), &setup.actions_, &setup.attr_, args.data(), environ);
  if (rc != 0) {
    r.start_error = std::strerror(rc);
    r.seconds = clock.seconds();
    return r;
  }
  r.started = true;
  r.pid = pid;

  const PidFd pidfd(pid);
  const bool ended = watch(pid, pidfd, stop, options, r);
  end_group(pid, ended, options, r);
  int status = 0;
  reap_blocking(pid, status);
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
