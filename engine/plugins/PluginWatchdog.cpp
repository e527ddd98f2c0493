#include "plugins/PluginWatchdog.h"

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "taws/core/Format.h"

namespace taws {

namespace {
using Clock = std::chrono::steady_clock;
std::atomic<double> call_limit{kDefaultPluginCallLimit};
}  // namespace

void set_plugin_call_limit(double seconds) { call_limit.store(seconds > 0.0 ? seconds : 0.0); }
double plugin_call_limit() { return call_limit.load(); }

// One thread for the process, started by the first watched call and never
// joined (it may have to outlive static destructors; it sleeps when idle).
class PluginWatchdog {
 public:
  static PluginWatchdog& instance() {
    static PluginWatchdog* dog = new PluginWatchdog;  // leaked on purpose, see above
    return *dog;
  }

  void add(PluginCallWatch* w) {
    std::lock_guard lock(mutex_);
    w->next_ = head_;
    if (head_) head_->prev_ = w;
    head_ = w;
    if (!started_) {
      started_ = true;
      std::thread([this] { run(); }).detach();
    }
    // Calls share one limit, so only a call into an idle watchdog moves its wake-up earlier.
    if (w->deadline_ < wake_at_) cv_.notify_one();
  }

  void remove(PluginCallWatch* w) {
    std::lock_guard lock(mutex_);
    if (w->prev_) w->prev_->next_ = w->next_;
    else head_ = w->next_;
    if (w->next_) w->next_->prev_ = w->prev_;
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    while (true) {
      const Clock::time_point now = Clock::now();
      wake_at_ = Clock::time_point::max();
      for (const PluginCallWatch* w = head_; w; w = w->next_) {
        if (now >= w->deadline_) overrun(*w, now);
        if (w->deadline_ < wake_at_) wake_at_ = w->deadline_;
      }
      if (wake_at_ == Clock::time_point::max()) cv_.wait(lock);
      else cv_.wait_until(lock, wake_at_);
    }
  }

  [[noreturn]] static void overrun(const PluginCallWatch& w, Clock::time_point now) {
    const double ran = std::chrono::duration<double>(now - w.start_).count();
    const std::string message = "taws: error: " + w.thunk_(w.describe_) + ": " + w.callback_ +
                                " has been running for " + format_double(std::round(ran * 10.0) / 10.0) +
                                " s, over its limit of " + format_double(w.limit_) +
                                " s (plugins.call_limit); stopping the process\n";
    std::fputs(message.c_str(), stderr);
    std::fflush(stderr);
    // The plugin's thread cannot be stopped safely; leave without running
    // destructors that could wait on it.
    std::_Exit(kExitPluginOverrun);
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  PluginCallWatch* head_ = nullptr;
  Clock::time_point wake_at_ = Clock::time_point::max();
  bool started_ = false;
};

PluginCallWatch::PluginCallWatch(const char* callback, const void* describe, Thunk thunk)
    : callback_(callback), describe_(describe), thunk_(thunk), limit_(plugin_call_limit()) {
  if (limit_ <= 0.0) return;
  start_ = Clock::now();
  deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_));
  PluginWatchdog::instance().add(this);
}

PluginCallWatch::~PluginCallWatch() {
  if (limit_ > 0.0) PluginWatchdog::instance().remove(this);
}

}  // namespace taws
