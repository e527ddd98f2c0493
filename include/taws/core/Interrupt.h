#pragma once
// Cooperative interruption: a signal handler sets the flag; long computations
// (roadmap builds, all-pairs costs, scoring) check it between blocks and throw
// Interrupted, and the anytime loop and planners stop at their next check, so
// that a run stops within a fraction of a second and keeps what it has.
#include <signal.h>
#include <unistd.h>

#include <atomic>

#include "taws/core/Error.h"

namespace taws {

// The exit status of a command stopped by SIGINT or SIGTERM (128 + SIGINT, the shell's convention).
inline constexpr int kInterruptedExitCode = 130;

class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted") {}
};

// Constant-initialised, so that a signal handler may touch it at any time.
inline std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline bool interrupt_requested() { return interrupt_flag().load(std::memory_order_relaxed); }

inline void throw_if_interrupted() {
  if (interrupt_requested()) throw Interrupted();
}

extern "C" {
// The first SIGINT / SIGTERM asks the run to stop (it writes what it has and
// exits with kInterruptedExitCode); a second one, should the run not have
// stopped yet, ends the process at once with the same status. Only
// async-signal-safe calls: a lock-free atomic exchange and _exit.
inline void taws_interrupt_signal_handler(int) {
  if (interrupt_flag().exchange(true)) ::_exit(kInterruptedExitCode);
}
}

// Installs the handler above for SIGINT and SIGTERM. SA_RESTART: blocking
// calls resume, and the flag is polled where it matters.
inline void install_interrupt_handlers() {
  static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
  struct sigaction action {};
  action.sa_handler = taws_interrupt_signal_handler;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

}  // namespace taws
