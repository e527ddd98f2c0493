#pragma once
// Cooperative interruption: a signal handler sets the flag; long computations
// (roadmap builds, all-pairs costs, scoring) check it between blocks and throw
// Interrupted, so that a run stops within a fraction of a second.
#include <atomic>

#include "core/Error.h"

namespace taws {

class Interrupted : public Error {
 public:
  Interrupted() : Error("interrupted") {}
};

inline std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline bool interrupt_requested() { return interrupt_flag().load(std::memory_order_relaxed); }

inline void throw_if_interrupted() {
  if (interrupt_requested()) throw Interrupted();
}

}  // namespace taws
