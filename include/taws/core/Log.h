#pragma once
// Diagnostics on stderr. Progress lines are drawn only when stderr is a terminal.
#include <cstddef>
#include <string>
#include <string_view>

namespace taws {

enum class LogLevel { quiet = 0, warning = 1, info = 2, debug = 3 };

void set_log_level(LogLevel level);
LogLevel log_level();
void log_warning(std::string_view message);
void log_info(std::string_view message);
void log_debug(std::string_view message);

// `text` safe to print on a terminal: control bytes (escape sequences,
// carriage returns, backspaces, DEL; not newlines and tabs) as \xNN, so that a file name or a
// planner's output quoted in a message cannot drive the terminal. Every log
// line and every error the command line prints passes through it.
std::string printable(std::string_view text);

// A single-line progress bar with rate and ETA, redrawn at most ten times a second.
class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  void update(std::size_t done);
  void finish();
  static bool enabled();

 private:
  std::string label_;
  std::size_t total_;
  double started_;
  double last_draw_ = -1.0;
  bool active_;
  bool finished_ = false;
};

}  // namespace taws
