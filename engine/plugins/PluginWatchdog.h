#pragma once
// The time limit on plugin callbacks (PluginCallPolicy, plugins.call_limit).
// Plugins run in-process and cannot be stopped safely from outside (no
// preemption of native code), so a watchdog thread of the plugin host notices
// a call running past its limit: it trips the host's overrun stop source (the
// run stops at its next check), hands the message naming the plugin, the
// instance and the library to the policy's handler (the command line ends the
// process there; the library only logs it), and when the call does return its
// result is refused as that plugin's failure.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "taws/plugins/PluginHost.h"

namespace taws {

class PluginCallWatch;

class PluginWatchdog {
 public:
  PluginWatchdog(PluginCallPolicy policy, StopSource overrun);
  ~PluginWatchdog();
  PluginWatchdog(const PluginWatchdog&) = delete;
  PluginWatchdog& operator=(const PluginWatchdog&) = delete;
  double limit() const { return policy_.call_limit; }

 private:
  friend class PluginCallWatch;
  void add(PluginCallWatch* w);
  void remove(PluginCallWatch* w);
  void run();

  PluginCallPolicy policy_;
  StopSource overrun_;
  std::mutex mutex_;
  std::condition_variable cv_;
  PluginCallWatch* head_ = nullptr;
  std::chrono::steady_clock::time_point wake_at_ = std::chrono::steady_clock::time_point::max();
  bool quit_ = false;
  std::thread thread_;  // started by the first watched call
};

// Watches one plugin call while it exists: construct it right before the
// call, call check() right after it returns. `describe` names the plugin
// ("activity plugin 'ring' (instance ..., LIB)"); it is called only on an
// overrun, from the watchdog thread. A null watchdog (no limit) watches nothing.
class PluginCallWatch {
 public:
  template <class Describe>
  PluginCallWatch(PluginWatchdog* dog, const char* callback, const Describe& describe)
      : PluginCallWatch(dog, callback, &describe, [](const void* d) { return (*static_cast<const Describe*>(d))(); }) {}
  // `describe` must outlive the watch: a temporary would dangle.
  template <class Describe>
  PluginCallWatch(PluginWatchdog* dog, const char* callback, const Describe&& describe) = delete;
  ~PluginCallWatch();
  PluginCallWatch(const PluginCallWatch&) = delete;
  PluginCallWatch& operator=(const PluginCallWatch&) = delete;

  // Throws Error naming the plugin when the call overran its limit.
  void check() const;

 private:
  using Thunk = std::string (*)(const void*);
  PluginCallWatch(PluginWatchdog* dog, const char* callback, const void* describe, Thunk thunk);
  friend class PluginWatchdog;
  std::string overrun_message(double ran) const;

  PluginWatchdog* dog_;
  const char* callback_;
  const void* describe_;
  Thunk thunk_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point deadline_;
  std::atomic<bool> overran_{false};
  PluginCallWatch* prev_ = nullptr;  // the watchdog's list of calls in flight
  PluginCallWatch* next_ = nullptr;
};

}  // namespace taws
