#pragma once
// Fixtures shared by the test programs.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <typeinfo>
#include <vector>

#include "taws/core/Error.h"
#include "taws/core/Value.h"
#include "taws/map/OccupancyGrid.h"

namespace taws::test {

// Instrumented builds (ASan, TSan) run several times slower: wall-clock bounds
// in tests, which are claims about the product, are multiplied by this.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr double kTimeScale = 4.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr double kTimeScale = 4.0;
#else
inline constexpr double kTimeScale = 1.0;
#endif
#else
inline constexpr double kTimeScale = 1.0;
#endif

// The message of the taws::Error thrown by `f` ("" when it throws none; any
// other exception fails the test, as the engine only ever throws Error).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a " << typeid(e).name() << " instead of taws::Error: " << e.what();
    return e.what();
  }
  return {};
}

// A fresh directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void write_text(const std::filesystem::path& path, const std::string& text);
// The whole file as bytes (empty when it cannot be read).
std::string read_text(const std::filesystem::path& path);
// The bundled generated factory example (examples/factory in the source tree).
std::filesystem::path factory_example_dir();
// A binary PGM (P5, maxval 255) from rows given top row first.
void write_pgm(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height,
               const std::vector<std::uint8_t>& pixels_top_first);

// The reference dataset directory (`.../robis`), or empty when it is absent.
std::filesystem::path robis_dir();
// Calls GTEST_SKIP-style logic: returns true (and records a skip message) when absent.
#define TAWS_REQUIRE_DATASET()                                                                      \
  do {                                                                                              \
    if (::taws::test::robis_dir().empty())                                                          \
      GTEST_SKIP() << "reference dataset not found (set TAWS_DATASET_DIR or place ../shared/data)"; \
  } while (0)

// A free grid of w x h cells with the listed occupied rectangles [x0, x1) x [y0, y1).
struct CellRect {
  std::uint32_t x0, y0, x1, y1;
};
OccupancyGrid make_grid(std::uint32_t w, std::uint32_t h, double resolution, const std::vector<CellRect>& occupied,
                        Pose2 origin = {});

// Plugin options (or any value tree) written as YAML text.
Value yaml_value(const std::string& text);

// Path of the built `taws` program.
std::filesystem::path taws_program();

// Runs a command line through /bin/sh; returns the exit status and captures stdout / stderr.
struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};
CommandResult run_command(const std::string& command_line);

}  // namespace taws::test
