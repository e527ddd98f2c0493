#include "plugins/PluginWatchdog.h"

#include <cmath>

#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"

namespace taws {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

PluginWatchdog::PluginWatchdog(PluginCallPolicy policy, StopSource overrun)
    : policy_(std::move(policy)), overrun_(std::move(overrun)) {}

PluginWatchdog::~PluginWatchdog() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void PluginWatchdog::add(PluginCallWatch* w) {
  std::lock_guard lock(mutex_);
  w->next_ = head_;
  if (head_) head_->prev_ = w;
  head_ = w;
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
  // Calls share one limit, so only a call into an idle watchdog moves its wake-up earlier.
  if (w->deadline_ < wake_at_) cv_.notify_one();
}

void PluginWatchdog::remove(PluginCallWatch* w) {
  std::lock_guard lock(mutex_);
  if (w->prev_)
    w->prev_->next_ = w->next_;
  else
    head_ = w->next_;
  if (w->next_) w->next_->prev_ = w->prev_;
}

void PluginWatchdog::run() {
  std::unique_lock lock(mutex_);
  while (!quit_) {
    const Clock::time_point now = Clock::now();
    wake_at_ = Clock::time_point::max();
    for (PluginCallWatch* w = head_; w; w = w->next_) {
      if (now >= w->deadline_ && !w->overran_.exchange(true)) {
        overrun_.request_stop();
        const std::string message = w->overrun_message(std::chrono::duration<double>(now - w->start_).count());
        // The handler may end the process (the command line does); the call it
        // reports stays registered meanwhile, so the lock is kept.
        if (policy_.on_overrun)
          policy_.on_overrun(message);
        else
          log_warning(message + "; the run stops");
      }
      if (!w->overran_.load() && w->deadline_ < wake_at_) wake_at_ = w->deadline_;
    }
    if (wake_at_ == Clock::time_point::max())
      cv_.wait(lock);
    else
      cv_.wait_until(lock, wake_at_);
  }
}

PluginCallWatch::PluginCallWatch(PluginWatchdog* dog, const char* callback, const void* describe, Thunk thunk)
    : dog_(dog && dog->limit() > 0.0 ? dog : nullptr), callback_(callback), describe_(describe), thunk_(thunk) {
  if (!dog_) return;
  start_ = Clock::now();
  deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dog_->limit()));
  dog_->add(this);
}

PluginCallWatch::~PluginCallWatch() {
  if (dog_) dog_->remove(this);
}

std::string PluginCallWatch::overrun_message(double ran) const {
  return thunk_(describe_) + ": " + callback_ + " has been running for " +
         format_double(std::round(ran * 10.0) / 10.0) + " s, over its limit of " + format_double(dog_->limit()) +
         " s (plugins.call_limit)";
}

void PluginCallWatch::check() const {
  if (!dog_ || !overran_.load()) return;
  const double ran = std::chrono::duration<double>(Clock::now() - start_).count();
  throw Error(thunk_(describe_) + ": " + callback_ + " ran for " + format_double(std::round(ran * 10.0) / 10.0) +
              " s, over its limit of " + format_double(dog_->limit()) +
              " s (plugins.call_limit); its result is not used");
}

}  // namespace taws
