#pragma once
// Runs a program without a shell, in a process group of its own, under a
// wall-clock limit. On expiry (or an interrupt, or output past its bound) the
// whole group gets SIGTERM, then SIGKILL after a short grace. Whenever the
// program ends (killed or by itself), what is left of its group is killed and
// the call waits until no live process of the group is left, so no orphan
// outlives the call; the program is reaped only then, so its group id cannot be
// reused by an unrelated process in between. stdin is /dev/null; stdout and stderr go to files;
// no other descriptor of the caller is inherited (glibc 2.34+).
//
// NOTE: a process that leaves the group on purpose (setsid, setpgid) is out of
// reach, and so is the group when taws itself is killed with SIGKILL.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "taws/core/StopToken.h"
#include "taws/core/Stopwatch.h"

namespace taws {

struct SubprocessOptions {
  std::filesystem::path working_dir;                           // empty: the caller's
  std::filesystem::path stdout_file;                           // required
  std::filesystem::path stderr_file;                           // required
  double grace_seconds = 0.5;                                  // SIGTERM -> SIGKILL
  std::uint64_t output_limit_bytes = std::uint64_t(64) << 20;  // stdout + stderr; past it the group is killed
};

struct SubprocessResult {
  bool started = false;
  std::string start_error;  // when !started: why (e.g. "No such file or directory")
  bool exited = false;      // exited by itself (exit_code valid)
  int exit_code = -1;
  int signal = 0;                   // the signal that ended it, if any
  bool killed_at_deadline = false;  // we stopped it: deadline or interrupt
  bool output_overflow = false;     // we stopped it: too much output
  bool group_left_running = false;  // processes of its group outlived the final SIGKILL wait (should not happen)
  pid_t pid = -1;                   // also the process group id
  double seconds = 0.0;
};

// argv[0] is looked up in PATH when it holds no '/'.
SubprocessResult run_subprocess(const std::vector<std::string>& argv, const StopToken& stop,
                                const SubprocessOptions& options);

// True while some process of group `pgid` is alive (zombies do not count).
bool process_group_alive(pid_t pgid);

}  // namespace taws
