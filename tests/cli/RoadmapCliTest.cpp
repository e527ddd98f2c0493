#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/TestSupport.h"
#include "taws/map/MapIO.h"

namespace taws {
namespace {

using test::run_command;
using test::TempDir;

class RoadmapCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const OccupancyGrid g = test::make_grid(120, 80, 0.05, {{0, 0, 120, 1}, {58, 0, 62, 50}});
    save_ros_map(g, dir_ / "map.yaml");
  }
  std::string taws() const { return test::taws_program().string(); }
  std::string map() const { return (dir_ / "map.yaml").string(); }
  std::size_t file_count() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_.path())) ++n;
    return n;
  }
  TempDir dir_;
};

TEST_F(RoadmapCli, PrintsOneJsonSummaryAndWritesTheRequestedFiles) {
  const auto r =
      run_command(taws() + " roadmap --map " + map() + " --start 1,1 --min-separation 0.3 --casting-distance 0.6 " +
                  "--connect-radius 0.8 --attempts 20000 --out " + (dir_ / "r.taws").string() + " --json " +
                  (dir_ / "r.json").string() + " --graphml " + (dir_ / "r.graphml").string() + " --svg " +
                  (dir_ / "r.svg").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"nodes", "edges", "connected", "build_seconds", "apsp_seconds", "apsp_method"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["nodes"].get<int>(), 20);
  EXPECT_TRUE(j["connected"].get<bool>());
  for (const char* f : {"r.taws", "r.json", "r.graphml", "r.svg"}) EXPECT_TRUE(std::filesystem::exists(dir_ / f)) << f;
  const auto rj = nlohmann::json::parse(std::ifstream(dir_ / "r.json"));
  EXPECT_EQ(rj["nodes"].size(), j["nodes"].get<std::size_t>());

  // --load gives the same roadmap back without building.
  const auto l = run_command(taws() + " roadmap --map " + map() + " --start 1,1 --load " + (dir_ / "r.taws").string());
  ASSERT_EQ(l.status, 0) << l.err;
  const auto lj = nlohmann::json::parse(l.out);
  EXPECT_EQ(lj["nodes"], j["nodes"]);
  EXPECT_EQ(lj["edges"], j["edges"]);
  EXPECT_EQ(lj["strategy"], "loaded");
}

TEST_F(RoadmapCli, BatchStrategyWithKNearest) {
  const auto r = run_command(taws() + " roadmap --map " + map() + " --start 1,1 --strategy batch --nodes 500 --k 8");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["strategy"], "batch");
  EXPECT_GT(j["nodes"].get<int>(), 400);
}

struct BadCase {
  std::string name;
  std::string setup;  // file to write: "name=content"
  std::string args;
  std::string needle;
};

TEST_F(RoadmapCli, BadInputGivesOneLineErrorNonZeroExitAndWritesNothing) {
  test::write_text(dir_ / "trunc.pgm", std::string("P5\n10 10\n255\n") + std::string(20, '\xfe'));
  test::write_text(
      dir_ / "trunc.yaml",
      "image: trunc.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  test::write_text(dir_ / "nokey.yaml",
                   "image: map.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  test::write_text(
      dir_ / "negres.yaml",
      "image: map.pgm\nresolution: -1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  test::write_text(
      dir_ / "nopgm.yaml",
      "image: gone.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const std::size_t before = file_count();
  const std::string out = " --out " + (dir_ / "o.taws").string() + " --svg " + (dir_ / "o.svg").string();
  const std::vector<BadCase> cases = {
      {"missing pgm", "", "--map " + (dir_ / "nopgm.yaml").string(), "gone.pgm: file not found"},
      {"truncated pgm", "", "--map " + (dir_ / "trunc.yaml").string(), "trunc.pgm: truncated PGM"},
      {"missing key", "", "--map " + (dir_ / "nokey.yaml").string(), "nokey.yaml: resolution"},
      {"bad resolution", "", "--map " + (dir_ / "negres.yaml").string(),
       "negres.yaml: resolution: expected a positive"},
      {"missing yaml", "", "--map " + (dir_ / "none.yaml").string(), "none.yaml: file not found"},
      {"start outside", "", "--map " + map() + " --start 50,50", "start: (50, 50) is outside the map"},
      {"start in obstacle", "", "--map " + map() + " --start 3,1", "start: (3, 1) is in an obstacle"},
      {"start garbage", "", "--map " + map() + " --start '1;1'", "--start: expected numbers"},
      {"zero nodes", "", "--map " + map() + " --start 1,1 --nodes 0", "nodes: expected at least 1"},
      {"unknown flag", "", "--map " + map() + " --frobnicate 3", "frobnicate"},
      {"bad strategy", "", "--map " + map() + " --strategy spiral", "--strategy"},
      {"missing output dir", "", "--map " + map() + " --json " + (dir_ / "nodir" / "x.json").string(),
       "does not exist"},
  };
  for (const BadCase& c : cases) {
    const auto r = run_command(taws() + " roadmap " + c.args + out);
    EXPECT_NE(r.status, 0) << c.name;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
  }
  EXPECT_EQ(file_count(), before) << "a failed run wrote a file";
}

}  // namespace
}  // namespace taws
