#pragma once
// A program run in the background by a test, without a shell, to be signalled
// and timed: the interruption tests of `taws plan` and `taws bench`.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace taws::test {

class ChildProcess {
 public:
  // Starts argv[0] (a path) with stdout and stderr sent to the given files.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& out,
               const std::filesystem::path& err);
  ~ChildProcess();  // a child still running is killed and reaped
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  // True once the child has installed a handler for `signal` (/proc/PID/status SigCgt).
  bool catches(int signal) const;
  // Polls catches() for up to `seconds`.
  bool wait_until_catches(int signal, double seconds) const;
  void send(int signal) const;
  // Waits up to `seconds` for the child to end; true when it did.
  bool wait(double seconds);
  bool running() const { return !reaped_; }
  // The exit status, or -1 when it was killed by a signal or is still running.
  int exit_code() const;
  // The signal that killed it, or 0.
  int term_signal() const;

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

}  // namespace taws::test
