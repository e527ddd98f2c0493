#pragma once
// A time limit on plugin callbacks. Plugins run in-process and cannot be
// stopped safely from outside (no preemption of native code), so a watchdog
// thread notices a call running past its limit, reports it on stderr naming
// the plugin, the instance and the library, and ends the process with
// kExitPluginOverrun. Outputs are written atomically, so nothing half-written
// is left behind.
#include <chrono>
#include <string>

namespace taws {

inline constexpr double kDefaultPluginCallLimit = 60.0;  // seconds (scenario plugins.call_limit)
inline constexpr int kExitPluginOverrun = 3;

// The limit for calls that start from now on, in seconds; 0 = unlimited.
void set_plugin_call_limit(double seconds);
double plugin_call_limit();

// Watches one plugin call while it exists: construct it right before the call.
// `describe` names the plugin ("activity plugin 'ring' (instance ..., LIB)")
// and is called only on an overrun, from the watchdog thread.
class PluginCallWatch {
 public:
  template <class Describe>
  PluginCallWatch(const char* callback, const Describe& describe)
      : PluginCallWatch(callback, &describe, [](const void* d) { return (*static_cast<const Describe*>(d))(); }) {}
  // `describe` must outlive the watch: a temporary would dangle.
  template <class Describe>
  PluginCallWatch(const char* callback, const Describe&& describe) = delete;
  ~PluginCallWatch();
  PluginCallWatch(const PluginCallWatch&) = delete;
  PluginCallWatch& operator=(const PluginCallWatch&) = delete;

 private:
  using Thunk = std::string (*)(const void*);
  PluginCallWatch(const char* callback, const void* describe, Thunk thunk);
  friend class PluginWatchdog;

  const char* callback_;
  const void* describe_;
  Thunk thunk_;
  std::chrono::steady_clock::time_point deadline_;
  std::chrono::steady_clock::time_point start_;
  double limit_ = 0.0;
  PluginCallWatch* prev_ = nullptr;  // the watchdog's list of calls in flight
  PluginCallWatch* next_ = nullptr;
};

}  // namespace taws
