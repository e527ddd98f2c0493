#pragma once
// One stop token for every long operation, in the spirit of OMPL's
// PlannerTerminationCondition: a deadline, any number of external stop
// requests (StopSource) and a call budget, combined by value. Roadmap
// builders, nearest neighbours, travel costs, scoring, planners, the anytime
// loop, the refinement and the benchmark all take one and stop at their next
// check once it says so.
//
// The library keeps no stop state of its own: whoever owns the process (the
// command line, a Python or ROS face, a test) makes a StopSource, hands its
// tokens down, and calls request_stop() from any thread, or from a signal
// handler through flag().
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "taws/core/Error.h"

namespace taws {

// What a stopped long computation throws; cause() says why.
enum class StopCause { none, requested, deadline, call_limit };
const char* to_string(StopCause cause);

class Interrupted : public Error {
 public:
  explicit Interrupted(StopCause cause = StopCause::requested)
      : Error(cause == StopCause::requested ? "interrupted" : std::string("stopped: ") + to_string(cause)),
        cause_(cause) {}
  StopCause cause() const { return cause_; }

 private:
  StopCause cause_;
};

class StopToken;

// The owner's side of an external stop request. Copies share one request.
class StopSource {
 public:
  StopSource() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  // Any thread; also a signal handler through flag() (one lock-free store).
  void request_stop() const noexcept { flag_->store(true, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return flag_->load(std::memory_order_relaxed); }
  // The request flag itself, for a signal handler: it lives as long as this
  // source or any token made from it.
  std::atomic<bool>* flag() const noexcept { return flag_.get(); }
  StopToken token() const;

 private:
  friend class StopToken;
  std::shared_ptr<std::atomic<bool>> flag_;
};

class StopToken {
 public:
  using Clock = std::chrono::steady_clock;

  // Never stops.
  StopToken() = default;
  // A token with only a deadline, `seconds` from now.
  static StopToken after(double seconds) { return StopToken().with_timeout(seconds); }

  // The earlier of this token's deadline and `t`.
  StopToken with_deadline(Clock::time_point t) const {
    StopToken s = *this;
    s.at_ = finite_ ? std::min(at_, t) : t;
    s.finite_ = true;
    return s;
  }
  StopToken with_timeout(double seconds) const {
    return with_deadline(Clock::now() +
                         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds)));
  }
  // Also stops when `source` is asked to (up to kMaxSources sources per token).
  StopToken with_source(const StopSource& source) const;
  // Also stops after `max_calls` calls counted by count_call() on this token
  // or any copy made after this one (a fresh counter).
  StopToken with_call_limit(std::size_t max_calls) const {
    StopToken s = *this;
    s.calls_ = std::make_shared<CallBudget>(max_calls);
    return s;
  }
  // Both tokens' conditions: the earlier deadline, every source, this call budget (else the other's).
  StopToken combined(const StopToken& other) const;
  // The same sources and call budget, without a deadline (for work a deadline
  // must not cut short, such as building a roadmap the run then reports on).
  StopToken without_deadline() const {
    StopToken s = *this;
    s.finite_ = false;
    s.at_ = {};
    return s;
  }

  // The same deadline and sources, without the call budget (for work that is
  // not a counted call, such as refining the plans the calls found).
  StopToken without_call_limit() const {
    StopToken s = *this;
    s.calls_.reset();
    return s;
  }

  // One call made (a planner call of the anytime loop).
  void count_call() const noexcept {
    if (calls_) calls_->used.fetch_add(1, std::memory_order_relaxed);
  }
  std::size_t calls() const noexcept { return calls_ ? calls_->used.load(std::memory_order_relaxed) : 0; }

  // Why the token says stop now (none while it does not).
  StopCause cause() const noexcept {
    if (interrupted()) return StopCause::requested;
    if (calls_ && calls_->used.load(std::memory_order_relaxed) >= calls_->limit) return StopCause::call_limit;
    if (finite_ && Clock::now() >= at_) return StopCause::deadline;
    return StopCause::none;
  }
  bool stop_requested() const noexcept { return cause() != StopCause::none; }
  // An external request (not the deadline, not the call budget).
  bool interrupted() const noexcept {
    for (std::size_t i = 0; i < count_; ++i)
      if (sources_[i]->load(std::memory_order_relaxed)) return true;
    return false;
  }
  bool finite() const noexcept { return finite_; }
  Clock::time_point deadline() const noexcept { return at_; }
  // Seconds to the deadline: 0 once stopped for any reason, 1e300 without a deadline.
  double remaining() const noexcept {
    if (interrupted()) return 0.0;
    if (calls_ && calls_->used.load(std::memory_order_relaxed) >= calls_->limit) return 0.0;
    if (!finite_) return 1e300;
    return std::max(0.0, std::chrono::duration<double>(at_ - Clock::now()).count());
  }
  // Throws Interrupted(cause) once the token says stop: the check long
  // computations make between blocks of work.
  void throw_if_stopped() const {
    if (const StopCause c = cause(); c != StopCause::none) throw Interrupted(c);
  }

  static constexpr std::size_t kMaxSources = 4;

 private:
  struct CallBudget {
    explicit CallBudget(std::size_t l) : limit(l) {}
    std::size_t limit;
    std::atomic<std::size_t> used{0};
  };
  bool finite_ = false;
  Clock::time_point at_{};
  // Shared owners of the request flags (few: the process's, a host's overrun flag, a caller's).
  std::shared_ptr<std::atomic<bool>> sources_[kMaxSources];
  std::size_t count_ = 0;
  std::shared_ptr<CallBudget> calls_;
};

inline StopToken StopSource::token() const {
  return StopToken().with_source(*this);
}

}  // namespace taws
