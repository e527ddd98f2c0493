#include "cli/Signals.h"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "cli/Commands.h"

namespace taws::cli {

namespace {

// The handler's view of the stop source's flag: set before the handler is
// installed, never changed afterwards.
std::atomic<bool>* signal_flag = nullptr;

extern "C" void taws_stop_signal_handler(int) {
  // Only async-signal-safe calls: a lock-free atomic exchange and _exit.
  if (signal_flag->exchange(true)) ::_exit(kExitInterrupted);
}

}  // namespace

const StopSource& process_stop() {
  static const StopSource source;
  return source;
}

void install_stop_signals() {
  static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
  signal_flag = process_stop().flag();
  struct sigaction action {};
  action.sa_handler = taws_stop_signal_handler;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: blocking calls resume, and the flag is polled where it matters.
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

PluginCallPolicy exiting_call_policy(double limit) {
  PluginCallPolicy policy;
  policy.call_limit = limit;
  policy.on_overrun = [](const std::string& message) {
    const std::string line = "taws: error: " + message + "; stopping the process\n";
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
    // The plugin's thread cannot be stopped safely; leave without running
    // destructors that could wait on it.
    std::_Exit(kExitPluginOverrun);
  };
  return policy;
}

}  // namespace taws::cli
