#pragma once
// Monotonic time in seconds, the only clock the engine uses.
#include <atomic>
#include <chrono>

namespace taws {

class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;
  Stopwatch() : start_(Clock::now()) {}
  void restart() { start_ = Clock::now(); }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  Clock::time_point started() const { return start_; }

 private:
  Clock::time_point start_;
};

// A point in time after which work should stop; default is "never".
class Deadline {
 public:
  Deadline() = default;
  static Deadline after(double seconds) {
    Deadline d;
    d.finite_ = true;
    d.at_ = Stopwatch::Clock::now() + std::chrono::duration_cast<Stopwatch::Clock::duration>(
                                           std::chrono::duration<double>(seconds));
    return d;
  }
  static Deadline at(Stopwatch::Clock::time_point t) {
    Deadline d;
    d.finite_ = true;
    d.at_ = t;
    return d;
  }
  // A deadline that also expires as soon as `*flag` becomes true (e.g. on SIGINT).
  Deadline with_interrupt(const std::atomic<bool>* flag) const {
    Deadline d = *this;
    d.interrupt_ = flag;
    return d;
  }
  bool interrupted() const { return interrupt_ && interrupt_->load(std::memory_order_relaxed); }
  bool finite() const { return finite_; }
  bool expired() const { return interrupted() || (finite_ && Stopwatch::Clock::now() >= at_); }
  double remaining() const {
    if (interrupted()) return 0.0;
    if (!finite_) return 1e300;
    return std::chrono::duration<double>(at_ - Stopwatch::Clock::now()).count();
  }
  Stopwatch::Clock::time_point time_point() const { return at_; }
  Deadline earlier(const Deadline& other) const {
    Deadline d = !finite_ ? other : !other.finite_ ? *this : (at_ <= other.at_ ? *this : other);
    d.interrupt_ = interrupt_ ? interrupt_ : other.interrupt_;
    return d;
  }

 private:
  bool finite_ = false;
  Stopwatch::Clock::time_point at_{};
  const std::atomic<bool>* interrupt_ = nullptr;
};

}  // namespace taws
