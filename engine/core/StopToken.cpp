#include "taws/core/StopToken.h"

#include <stdexcept>

namespace taws {

const char* to_string(StopCause cause) {
  switch (cause) {
    case StopCause::none:
      return "none";
    case StopCause::requested:
      return "stop requested";
    case StopCause::deadline:
      return "deadline reached";
    case StopCause::call_limit:
      return "call limit reached";
  }
  return "none";
}

StopToken StopToken::with_source(const StopSource& source) const {
  StopToken s = *this;
  for (std::size_t i = 0; i < s.count_; ++i)
    if (s.sources_[i] == source.flag_) return s;
  if (s.count_ == kMaxSources) throw std::logic_error("StopToken: more than 4 stop sources joined in one token");
  s.sources_[s.count_++] = source.flag_;
  return s;
}

StopToken StopToken::combined(const StopToken& other) const {
  StopToken s = other.finite_ ? with_deadline(other.at_) : *this;
  for (std::size_t i = 0; i < other.count_; ++i) {
    bool known = false;
    for (std::size_t j = 0; j < s.count_; ++j) known = known || s.sources_[j] == other.sources_[i];
    if (known) continue;
    if (s.count_ == kMaxSources) throw std::logic_error("StopToken: more than 4 stop sources joined in one token");
    s.sources_[s.count_++] = other.sources_[i];
  }
  if (!s.calls_) s.calls_ = other.calls_;
  return s;
}

}  // namespace taws
