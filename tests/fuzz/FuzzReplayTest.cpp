// The fuzz targets (fuzz/) replayed as ordinary tests in every build: each
// seed of fuzz/corpus/<reader>/ and each input that once made a reader crash,
// hang or leak (fuzz/regressions/<reader>/) goes through the same code the
// fuzzer runs. A reader may refuse an input with taws::Error; any other
// exception escaping fails the test, and under the sanitizer builds
// (scripts/sanitize.sh) so does any memory or undefined-behaviour report.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

// fuzz/fuzz_<reader>.cpp, compiled here with LLVMFuzzerTestOneInput renamed
// (tests/CMakeLists.txt).
extern "C" {
int taws_fuzz_map(const std::uint8_t* data, std::size_t size);
int taws_fuzz_scenario(const std::uint8_t* data, std::size_t size);
int taws_fuzz_robis(const std::uint8_t* data, std::size_t size);
int taws_fuzz_pddl_problem(const std::uint8_t* data, std::size_t size);
int taws_fuzz_pddl_domain(const std::uint8_t* data, std::size_t size);
int taws_fuzz_plan(const std::uint8_t* data, std::size_t size);
int taws_fuzz_roadmap(const std::uint8_t* data, std::size_t size);
int taws_fuzz_waypoints(const std::uint8_t* data, std::size_t size);
int taws_fuzz_mesh(const std::uint8_t* data, std::size_t size);
}

namespace taws {
namespace {

using FuzzTarget = int (*)(const std::uint8_t*, std::size_t);
const std::filesystem::path kFuzzDir = TAWS_FUZZ_DIR;

std::vector<std::filesystem::path> inputs_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Replays the seeds (at least one per reader) and the recorded findings;
// returns how many inputs ran.
std::size_t replay(const std::string& reader, FuzzTarget target) {
  const auto seeds = inputs_in(kFuzzDir / "corpus" / reader);
  EXPECT_FALSE(seeds.empty()) << "no seed corpus in " << (kFuzzDir / "corpus" / reader);
  auto all = seeds;
  for (const auto& f : inputs_in(kFuzzDir / "regressions" / reader)) all.push_back(f);
  for (const auto& f : all) {
    SCOPED_TRACE(f.string());
    const std::string bytes = read_bytes(f);
    // libFuzzer hands over a buffer of exactly `size` bytes; so do we (ASan sees over-reads).
    const std::vector<std::uint8_t> exact(bytes.begin(), bytes.end());
    EXPECT_EQ(target(exact.data(), exact.size()), 0);
  }
  // The empty input, which every reader must refuse or accept cleanly.
  EXPECT_EQ(target(nullptr, 0), 0);
  return all.size();
}

TEST(FuzzReplay, TheMapReaderSurvivesItsSeedsAndPastFindings) {
  EXPECT_GT(replay("map", taws_fuzz_map), 0u);
}
TEST(FuzzReplay, TheScenarioReaderSurvivesItsSeedsAndPastFindings) {
  EXPECT_GT(replay("scenario", taws_fuzz_scenario), 0u);
}
TEST(FuzzReplay, TheRobisReadersSurviveTheirSeedsAndPastFindings) {
  EXPECT_GT(replay("robis", taws_fuzz_robis), 0u);
}
TEST(FuzzReplay, ThePddlProblemReaderSurvivesItsSeedsAndPastFindings) {
  EXPECT_GT(replay("pddl_problem", taws_fuzz_pddl_problem), 0u);
}
TEST(FuzzReplay, ThePddlDomainReaderSurvivesItsSeedsAndPastFindings) {
  EXPECT_GT(replay("pddl_domain", taws_fuzz_pddl_domain), 0u);
}
TEST(FuzzReplay, ThePlanParserSurvivesItsSeedsAndPastFindings) {
  EXPECT_GT(replay("plan", taws_fuzz_plan), 0u);
}
TEST(FuzzReplay, TheRoadmapLoaderSurvivesItsSeedsAndPastFindings) {
  EXPECT_GT(replay("roadmap", taws_fuzz_roadmap), 0u);
}
TEST(FuzzReplay, TheWaypointFileReaderSurvivesItsSeedsAndPastFindings) {
  EXPECT_GT(replay("waypoints", taws_fuzz_waypoints), 0u);
}
TEST(FuzzReplay, TheMeshReadersSurviveTheirSeedsAndPastFindings) {
  EXPECT_GT(replay("mesh", taws_fuzz_mesh), 0u);
}

}  // namespace
}  // namespace taws
