// Determinism: the same inputs and seed give a byte-identical roadmap file and
// plan whether the run uses one worker thread or two (and on a rerun).
#include <gtest/gtest.h>

#include "support/TestSupport.h"
#include "taws/map/MapIO.h"

namespace taws {
namespace {

using test::run_command;
using test::TempDir;

constexpr int kThreadCounts[] = {1, 2, 2};  // the last one: a rerun with the same count

TEST(Determinism, RoadmapFilesAreByteIdenticalWithOneOrTwoThreads) {
  TempDir dir;
  const OccupancyGrid g = test::make_grid(160, 100, 0.05, {{0, 0, 160, 2}, {70, 0, 76, 70}, {110, 40, 150, 46}});
  save_ros_map(g, dir / "map.yaml");
  const std::string base = test::taws_program().string() + " roadmap --map " + (dir / "map.yaml").string();
  const std::pair<const char*, const char*> kCases[] = {
      {"batch-knn-halton", " --strategy batch --nodes 1500 --k 10 --sampler halton --seed 3"},
      {"batch-radius-uniform", " --strategy batch --nodes 1200 --connect radius --connect-radius 0.8 --seed 5"},
      {"expansion", " --strategy expansion --min-separation 0.3 --casting-distance 0.9 --nodes 1000 --seed 7"},
  };
  for (const auto& [name, args] : kCases) {
    SCOPED_TRACE(name);
    std::string first;
    for (const int threads : kThreadCounts) {
      const auto out = dir / (std::string(name) + "-" + std::to_string(threads) + ".taws");
      const auto r = run_command(base + args + " --threads " + std::to_string(threads) + " --out " + out.string());
      ASSERT_EQ(r.status, 0) << r.err;
      const std::string bytes = test::read_text(out);
      ASSERT_GT(bytes.size(), 1000u);
      if (first.empty()) first = bytes;
      EXPECT_TRUE(bytes == first) << "the roadmap built with " << threads << " threads differs";
    }
  }
}

TEST(Determinism, PlansAndRoadmapCachesAreByteIdenticalWithOneOrTwoThreads) {
  TempDir dir;
  for (const char* f : {"factory.yaml", "factory.pgm", "factory.features.yaml"})
    std::filesystem::copy_file(test::factory_example_dir() / f, dir / f);
  // The bundled delivery, stopped after a fixed number of planner calls (each
  // far within its limit) rather than by the clock.
  std::string text = test::read_text(test::factory_example_dir() / "factory-delivery.yaml");
  text = text.substr(0, text.find("anytime:\n"));
  text +=
      "anytime:\n  initial_size: 1\n  step: 3\n  call_limit: 120\n  time_limit: 600\n  max_calls: 4\n"
      "  stop_when_optimal: false\n";
  const std::size_t seed_at = text.find("  seed: 1\nactivities:");
  ASSERT_NE(seed_at, std::string::npos);
  text.insert(seed_at, "  cache: roadmap.taws\n");
  test::write_text(dir / "scenario.yaml", text);
  std::string first_plan, first_roadmap;
  for (const int threads : kThreadCounts) {
    SCOPED_TRACE(threads);
    std::filesystem::remove(dir / "roadmap.taws");
    const auto plan = dir / ("plan-" + std::to_string(threads));
    const auto r = run_command(test::taws_program().string() + " plan " + (dir / "scenario.yaml").string() +
                               " --seed 11 --threads " + std::to_string(threads) + " --plan " + plan.string());
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_NE(r.out.find("\"stop_reason\":\"call limit\""), std::string::npos) << r.out;
    const std::string p = test::read_text(plan), rm = test::read_text(dir / "roadmap.taws");
    ASSERT_FALSE(p.empty());
    ASSERT_FALSE(rm.empty());
    if (first_plan.empty()) first_plan = p, first_roadmap = rm;
    EXPECT_EQ(p, first_plan);
    EXPECT_TRUE(rm == first_roadmap) << "the roadmap cache written with " << threads << " threads differs";
  }
}

}  // namespace
}  // namespace taws
