// Recorded results: roadmaps, plans, exports and bench outcomes for fixed
// inputs and seeds, compared byte for byte against files recorded in
// tests/golden/data. Timing fields (anything named *seconds, the phases, the
// ISA) are dropped from JSON before the comparison; every other byte counts.
//
// A change that is meant to alter results rewrites the files with
//   TAWS_GOLDEN_UPDATE=1 build/tests/test_golden
// and the diff of tests/golden/data goes into the same commit, explained.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/TinyDataset.h"
#include "support/TestSupport.h"
#include "taws/bench/BenchReport.h"
#include "taws/bench/ResultsDb.h"

namespace taws {
namespace {

namespace fs = std::filesystem;

fs::path golden_dir() {
  return fs::path(TAWS_SOURCE_DIR) / "tests" / "golden" / "data";
}

bool updating() {
  const char* v = std::getenv("TAWS_GOLDEN_UPDATE");
  return v && std::string(v) == "1";
}

// FNV-1a, 64 bits: large outputs (pictures) are recorded by size and digest.
std::string digest(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%zu bytes, fnv1a64 %016llx\n", bytes.size(), static_cast<unsigned long long>(h));
  return buf;
}

void strip_timing(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      const bool timing = k == "phases" || k == "isa" || (k.size() >= 7 && k.compare(k.size() - 7, 7, "seconds") == 0);
      if (timing) {
        it = j.erase(it);
      } else {
        strip_timing(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& x : j) strip_timing(x);
  }
}

std::string timeless_json(const std::string& text) {
  nlohmann::json j = nlohmann::json::parse(text);
  strip_timing(j);
  return j.dump(1) + "\n";
}

// The run's temporary folder, named in some outputs, becomes "DIR".
std::string relocated(std::string text, const fs::path& dir) {
  const std::string from = dir.string();
  for (std::size_t at; (at = text.find(from)) != std::string::npos;) text.replace(at, from.size(), "DIR");
  return text;
}

// Compares `actual` with the recorded file `name` (or records it).
void expect_golden(const std::string& name, const std::string& actual) {
  const fs::path file = golden_dir() / name;
  if (updating()) {
    fs::create_directories(file.parent_path());
    test::write_text(file, actual);
    return;
  }
  ASSERT_TRUE(fs::exists(file)) << file << " is not recorded (TAWS_GOLDEN_UPDATE=1 records it)";
  const std::string expected = test::read_text(file);
  EXPECT_TRUE(actual == expected) << name << " differs from the recorded result (" << actual.size() << " vs "
                                  << expected.size() << " bytes)";
}

std::string taws() {
  return test::taws_program().string();
}

test::CommandResult run_ok(const std::string& command) {
  test::CommandResult r = test::run_command(command);
  EXPECT_EQ(r.status, 0) << command << "\n" << r.err;
  return r;
}

void copy_factory(const test::TempDir& dir) {
  for (const char* f : {"factory.yaml", "factory.pgm", "factory.features.yaml"})
    fs::copy_file(test::factory_example_dir() / f, dir / f);
}

TEST(Golden, RoadmapsAndTheirExportsAreAsRecorded) {
  test::TempDir dir;
  copy_factory(dir);
  const std::pair<const char*, const char*> kCases[] = {
      {"batch-knn-halton", " --strategy batch --nodes 1500 --k 10 --sampler halton --seed 3 --robot-radius 0.2"},
      {"batch-radius-uniform", " --strategy batch --nodes 1200 --connect radius --connect-radius 0.8 --seed 5"},
      {"expansion", " --strategy expansion --min-separation 0.3 --casting-distance 0.9 --nodes 800 --seed 7"},
  };
  for (const auto& [name, args] : kCases) {
    SCOPED_TRACE(name);
    const std::string n = name;
    const auto r = run_ok(taws() + " roadmap --map " + (dir / "factory.yaml").string() + args + " --out " +
                          (dir / (n + ".taws")).string() + " --json " + (dir / (n + ".json")).string() + " --graphml " +
                          (dir / (n + ".graphml")).string() + " --svg " + (dir / (n + ".svg")).string());
    ASSERT_EQ(r.status, 0);
    expect_golden("roadmap/" + n + ".stdout.json", relocated(timeless_json(r.out), dir.path()));
    expect_golden("roadmap/" + n + ".taws.digest", digest(test::read_text(dir / (n + ".taws"))));
    expect_golden("roadmap/" + n + ".json.digest", digest(test::read_text(dir / (n + ".json"))));
    expect_golden("roadmap/" + n + ".graphml.digest", digest(test::read_text(dir / (n + ".graphml"))));
    expect_golden("roadmap/" + n + ".svg.digest", digest(test::read_text(dir / (n + ".svg"))));
  }
}

// The bundled delivery, stopped after a fixed number of planner calls.
std::string factory_scenario(std::size_t max_calls) {
  std::string text = test::read_text(test::factory_example_dir() / "factory-delivery.yaml");
  text = text.substr(0, text.find("anytime:\n"));
  text += "anytime:\n  initial_size: 1\n  step: 3\n  call_limit: 120\n  time_limit: 600\n  max_calls: " +
          std::to_string(max_calls) + "\n  stop_when_optimal: false\n";
  return text;
}

TEST(Golden, FactoryPlansAreAsRecorded) {
  test::TempDir dir;
  copy_factory(dir);
  test::write_text(dir / "scenario.yaml", factory_scenario(6));
  for (const std::string mode : {"taws", "reference"}) {
    SCOPED_TRACE(mode);
    const std::string extra = mode == "reference" ? " --reference" : "";
    const auto r = run_ok(taws() + " plan " + (dir / "scenario.yaml").string() + " --seed 11" + extra + " --plan " +
                          (dir / "plan.txt").string() + " --json " + (dir / "plan.json").string() + " --svg " +
                          (dir / "plan.svg").string());
    ASSERT_EQ(r.status, 0);
    expect_golden("plan/factory-" + mode + ".stdout.json", relocated(timeless_json(r.out), dir.path()));
    expect_golden("plan/factory-" + mode + ".json",
                  relocated(timeless_json(test::read_text(dir / "plan.json")), dir.path()));
    expect_golden("plan/factory-" + mode + ".plan", test::read_text(dir / "plan.txt"));
    expect_golden("plan/factory-" + mode + ".svg.digest", digest(test::read_text(dir / "plan.svg")));
  }
}

TEST(Golden, ConvertedRobisPlansAndExportsAreAsRecorded) {
  test::TempDir dir;
  test::write_tiny_dataset(dir.path());
  const fs::path data = dir.path();
  const auto conv =
      run_ok(taws() + " convert robis --map " + (data / "maps/simple_house.yaml").string() + " --objects " +
             (data / "object_config/simple_house_04doughnuts_variant01.yaml").string() + " --problem " +
             (data / "pddl_problems/problem_1goal_simple_house_04doughnuts_variant01.yaml.pddl").string() +
             " --prefs " + (data / "prefs/prefs_test.yaml").string() + " -o " + (dir / "tiny.yaml").string());
  ASSERT_EQ(conv.status, 0);
  // The scenario names its inputs by absolute path: compare it with the folder replaced.
  expect_golden("robis/tiny.scenario.yaml", relocated(test::read_text(dir / "tiny.yaml"), dir.path()));
  const auto r =
      run_ok(taws() + " plan " + (dir / "tiny.yaml").string() + " --seed 5 --plan " + (dir / "tiny.plan").string());
  ASSERT_EQ(r.status, 0);
  nlohmann::json out = nlohmann::json::parse(r.out);
  // A run stopped by the clock is not reproducible; this one must stop on its own.
  ASSERT_NE(out["stop_reason"], "time limit") << r.out;
  expect_golden("robis/tiny.stdout.json", relocated(timeless_json(r.out), dir.path()));
  expect_golden("robis/tiny.plan", test::read_text(dir / "tiny.plan"));

  const auto e = run_ok(taws() + " export-pddl " + (dir / "tiny.yaml").string() + " --waypoints 6 --seed 4 -o " +
                        (dir / "export").string());
  ASSERT_EQ(e.status, 0);
  // Its file sizes depend on the length of the temporary folder's name (model.json names the scenario).
  nlohmann::json exported = nlohmann::json::parse(e.out);
  for (auto& [file, size] : exported["files"].items()) size = 0;
  expect_golden("robis/export.stdout.json", relocated(timeless_json(exported.dump()), dir.path()));
  for (const auto& entry : fs::directory_iterator(dir / "export"))
    expect_golden("robis/export/" + entry.path().filename().string(),
                  relocated(test::read_text(entry.path()), dir.path()));
}

TEST(Golden, BenchOutcomesAndTimelessTablesAreAsRecorded) {
  test::TempDir dir;
  test::write_tiny_dataset(dir.path());
  const fs::path db = dir / "sweep.db";
  const auto r = run_ok(taws() + " bench --no-progress --dataset " + dir.path().string() +
                        " --approaches taws,fwpg,reference --problems 1,2,4 --variants 0-1 --time-limit 5"
                        " --checkpoints 5,10 --prefs prefs_test.yaml --out " +
                        db.string());
  ASSERT_EQ(r.status, 0);
  std::ostringstream outcomes;
  for (const RunRow& row : ResultsDb(db, true).runs()) {
    outcomes << row.approach << " " << row.problem << " " << row.status << " " << row.result << " "
             << (row.best_duration ? std::to_string(*row.best_duration) : "-") << " "
             << (row.best_penalty ? std::to_string(*row.best_penalty) : "-") << " "
             << (row.best_distance ? std::to_string(*row.best_distance) : "-") << " " << row.solutions << " "
             << row.hard_violations << " " << (row.roadmap_nodes ? std::to_string(*row.roadmap_nodes) : "-") << "\n";
  }
  expect_golden("bench/outcomes.txt", outcomes.str());
  expect_golden("bench/tables.csv", test::timeless_tables(db));
}

}  // namespace
}  // namespace taws
