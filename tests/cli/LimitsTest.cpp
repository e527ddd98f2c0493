// Limits checked up front: a map too large, a roadmap too large for 32-bit
// ids or for this machine's memory, an all-pairs matrix over its budget — each
// refused with one line naming the field and the sizes, exit status 2, nothing
// written, and long before memory could run out.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include "support/TestSupport.h"
#include "taws/map/MapIO.h"

namespace taws {
namespace {

using test::run_command;
using test::TempDir;

std::size_t file_count(const std::filesystem::path& dir) {
  return std::size_t(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()));
}

TEST(Limits, OversizedInputsAreRefusedUpFrontWithOneLine) {
  TempDir dir;
  save_ros_map(test::make_grid(60, 40, 0.05, {{0, 0, 60, 1}}), dir / "map.yaml");
  // A PGM header claiming 100000 x 100000 pixels (10^10 cells) over a few bytes.
  test::write_text(dir / "huge.pgm", "P5\n100000 100000\n255\n" + std::string(16, '\xfe'));
  test::write_text(dir / "huge.yaml",
                   "image: huge.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
                   "free_thresh: 0.196\n");
  test::write_text(dir / "big-scenario.yaml",
                   "map: map.yaml\nrobot: {start: [1, 1]}\nroadmap: {strategy: batch, nodes: 3000000000, k: 12}\n"
                   "activities: [{plugin: ring, options: {instances: [{name: d1, x: 2, y: 1}]}}]\n"
                   "task: {groups: [{activities: [d1]}]}\n");
  struct Case {
    const char* name;
    std::string args, needle;
  };
  const std::string out = " --out " + (dir / "o.taws").string();
  const std::string roadmap = test::taws_program().string() + " roadmap --map ";
  const std::vector<Case> cases = {
      {"map dimensions", roadmap + (dir / "huge.yaml").string() + out,
       "huge.pgm: size: 100000x100000 exceeds the limit of 268435456 cells"},
      {"node ids", roadmap + (dir / "map.yaml").string() + " --nodes 5000000000" + out,
       "--nodes: expected at most 4294967294 nodes, got 5000000000"},
      {"roadmap memory", roadmap + (dir / "map.yaml").string() + " --nodes 4000000000" + out,
       "--nodes: a roadmap of 4000000000 nodes needs about "},
      {"all-pairs budget",
       roadmap + (dir / "map.yaml").string() +
           " --strategy batch --nodes 2000 --apsp floyd-warshall --memory-budget 1" + out,
       "-byte matrix, above the memory budget of 1048576 bytes"},
      {"scenario roadmap", test::taws_program().string() + " plan " + (dir / "big-scenario.yaml").string(),
       "big-scenario.yaml: roadmap.nodes: a roadmap of 3000000"},
  };
  const std::size_t before = file_count(dir.path());
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_command(c.args);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_LT(seconds, 30.0);  // refused, not attempted
  }
  EXPECT_EQ(file_count(dir.path()), before) << "a refused run wrote a file";
}

}  // namespace
}  // namespace taws
