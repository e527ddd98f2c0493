#include "taws/core/Log.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>

namespace taws {

namespace {
std::atomic<int> level{static_cast<int>(LogLevel::warning)};
std::mutex stderr_mutex;

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void emit(std::string_view prefix, std::string_view message) {
  const std::string safe = printable(message);
  std::lock_guard lock(stderr_mutex);
  std::fprintf(stderr, "taws: %.*s%.*s\n", static_cast<int>(prefix.size()), prefix.data(),
               static_cast<int>(safe.size()), safe.data());
}
}  // namespace

std::string printable(std::string_view text) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

void set_log_level(LogLevel l) {
  level.store(static_cast<int>(l));
}
LogLevel log_level() {
  return static_cast<LogLevel>(level.load());
}
void log_warning(std::string_view m) {
  if (level.load() >= static_cast<int>(LogLevel::warning)) emit("warning: ", m);
}
void log_info(std::string_view m) {
  if (level.load() >= static_cast<int>(LogLevel::info)) emit("", m);
}
void log_debug(std::string_view m) {
  if (level.load() >= static_cast<int>(LogLevel::debug)) emit("debug: ", m);
}

bool Progress::enabled() {
  return ::isatty(STDERR_FILENO) == 1 && level.load() >= static_cast<int>(LogLevel::warning);
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), started_(now_seconds()), active_(enabled()) {}

Progress::~Progress() {
  finish();
}

void Progress::update(std::size_t done) {
  if (!active_ || finished_) return;
  const double t = now_seconds();
  if (last_draw_ >= 0.0 && t - last_draw_ < 0.1 && done < total_) return;
  last_draw_ = t;
  const double elapsed = t - started_;
  const double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::lock_guard lock(stderr_mutex);
  std::fprintf(stderr, "\r%s [%s] %zu/%zu  %.1fs  eta %.1fs ", label_.c_str(), bar.c_str(), done, total_, elapsed, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!active_ || finished_) return;
  finished_ = true;
  std::lock_guard lock(stderr_mutex);
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace taws
