// `taws plugins`: the listing of the search path (explicit --path entries,
// TAWS_PLUGIN_PATH, the built-in folder, never the current directory), the
// libraries that fail to load, and `taws plugins describe` of one file, as
// text and as JSON.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <set>
#include <string>

#include "support/TestSupport.h"

namespace taws {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The program with TAWS_PLUGIN_PATH unset (or set to `plugin_path`), run in `cwd`.
std::string taws(const std::string& args, const std::string& plugin_path = "", const fs::path& cwd = {}) {
  std::string line = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  line += plugin_path.empty() ? "env -u TAWS_PLUGIN_PATH " : "env TAWS_PLUGIN_PATH='" + plugin_path + "' ";
  return line + test::taws_program().string() + " plugins " + args;
}

fs::path builtin_dir() {
  return fs::weakly_canonical(fs::path(TAWS_BINARY_DIR) / "plugins");
}
fs::path example() {
  return fs::path(TAWS_EXAMPLE_PLUGIN);
}

std::set<std::string> library_names(const json& listing) {
  std::set<std::string> out;
  for (const auto& lib : listing["libraries"]) out.insert(lib["name"].get<std::string>());
  return out;
}

TEST(PluginsCommand, ListsTheBuiltinPluginsWithTemplatesKindsAndOptions) {
  const auto r = test::run_command(taws("--json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["search_path"].size(), 1u);
  EXPECT_EQ(j["search_path"][0]["path"], builtin_dir().string());
  EXPECT_EQ(j["search_path"][0]["source"], "built-in");
  EXPECT_TRUE(j["failures"].empty()) << j["failures"].dump();
  // ring and sector are one library, taws-builtin-ring.
  const std::set<std::string> want = {"taws-builtin-grid-layer", "taws-builtin-planar-arm", "taws-builtin-rcll-machine",
                                      "taws-builtin-ring", "taws-builtin-zone"};
  EXPECT_EQ(library_names(j), want);

  std::set<std::string> kinds;
  for (const auto& lib : j["libraries"]) {
    EXPECT_EQ(lib["abi_version"], 1);
    EXPECT_FALSE(lib["templates"].empty()) << lib["name"];
    for (const auto& t : lib["templates"]) {
      kinds.insert(t["kind"].get<std::string>() + " " + t["name"].get<std::string>());
      for (const auto& o : t["options"]) {
        EXPECT_FALSE(o["help"].get<std::string>().empty()) << t["name"] << " " << o["name"];
        EXPECT_EQ(o["text"].get<std::string>().rfind(o["name"].get<std::string>() + " (", 0), 0u);
      }
    }
  }
  for (const char* k : {"activity ring", "activity sector", "preference zone", "activity grid_activity",
                        "preference grid_preference", "activity rcll_machine", "collision planar_arm"}) {
    EXPECT_TRUE(kinds.count(k)) << k;
  }
}

TEST(PluginsCommand, TextListingNamesTheSearchPathLibrariesAndOptions) {
  const auto r = test::run_command(taws(""));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Search path"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(builtin_dir().string() + " (built-in)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("activity 'ring'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("collision 'planar_arm'"), std::string::npos) << r.out;
  // describe_option's line for an option of the ring.
  EXPECT_NE(r.out.find("line_of_sight (bool, default true)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("failed to load"), std::string::npos) << r.out;
}

TEST(PluginsCommand, ListsLibrariesThatFailToLoadWithTheirError) {
  const auto r = test::run_command(taws("--path " + std::string(TAWS_BAD_PLUGIN_DIR) + " --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["search_path"][0]["source"], "--path");
  EXPECT_TRUE(library_names(j).count("taws-test-faulty"));
  bool found = false;
  for (const auto& f : j["failures"]) {
    const std::string path = f["path"], error = f["error"];
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;  // the error names its file
    if (fs::path(path).filename() == "bad_init_fails.so") {
      found = true;
      EXPECT_EQ(error, path + ": plugin initialisation failed: licence file /etc/bad-entry.lic not found");
    }
  }
  EXPECT_TRUE(found) << r.out;

  const auto text = test::run_command(taws("--path " + std::string(TAWS_BAD_PLUGIN_DIR)));
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("Libraries that failed to load:"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("bad_no_entry.so: not a taws plugin"), std::string::npos) << text.out;
}

TEST(PluginsCommand, SearchesTawsPluginPathAfterExplicitPathsAndNeverTheCurrentDirectory) {
  test::TempDir cwd, env;
  fs::copy_file(example(), cwd / "in_cwd.so");
  fs::copy_file(example(), env / "from_env.so");
  // Empty TAWS_PLUGIN_PATH entries do not mean ".".
  const std::string plugin_path = std::string(":") + env.path().string() + std::string(":");
  const auto r = test::run_command(
      taws("--path " + std::string(TAWS_BAD_PLUGIN_DIR) + "/faulty.so --json", plugin_path, cwd.path()));
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["search_path"].size(), 3u) << j["search_path"].dump();
  EXPECT_EQ(j["search_path"][0]["source"], "--path");
  EXPECT_EQ(j["search_path"][1]["path"], env.path().string());
  EXPECT_EQ(j["search_path"][1]["source"], "TAWS_PLUGIN_PATH");
  EXPECT_EQ(j["search_path"][2]["source"], "built-in");
  std::set<std::string> files;
  for (const auto& lib : j["libraries"]) files.insert(fs::path(lib["path"].get<std::string>()).filename().string());
  EXPECT_TRUE(files.count("faulty.so"));
  EXPECT_TRUE(files.count("from_env.so"));
  EXPECT_FALSE(files.count("in_cwd.so")) << "the current directory was searched";
  EXPECT_EQ(j["libraries"][0]["name"], "taws-test-faulty");  // explicit paths first
}

TEST(PluginsCommand, DescribesOneFile) {
  const auto r = test::run_command(taws("describe " + example().string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("example-quiet-zone 1.0.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("preference 'quiet_zone'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("epsilon (real, default 0.2, range [0, 1])"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("zones (records, required, length [1, 1e+05])"), std::string::npos) << r.out;

  const auto j = test::run_command(taws("describe " + example().string() + " --json"));
  ASSERT_EQ(j.status, 0) << j.err;
  const json d = json::parse(j.out);
  EXPECT_EQ(d["name"], "example-quiet-zone");
  ASSERT_EQ(d["templates"].size(), 1u);
  EXPECT_EQ(d["templates"][0]["kind"], "preference");
  const json& zones = d["templates"][0]["options"][0];
  EXPECT_EQ(zones["name"], "zones");
  EXPECT_EQ(zones["required"], true);
  EXPECT_EQ(zones["default_key"], "quiet_zones");
  EXPECT_EQ(zones["fields"].size(), 4u);
  const json& epsilon = d["templates"][0]["options"][1];
  EXPECT_EQ(epsilon["default"], "0.2");
  EXPECT_EQ(epsilon["bounds"], json::array({0.0, 1.0}));
}

TEST(PluginsCommand, DescribeTextShowsTheBoundsOfRecordFields) {
  const auto r = test::run_command(taws("describe " + example().string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("x (real, required, range [-1e+06, 1e+06])"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("radius (real, required, range [0, 10000])"), std::string::npos) << r.out;
}

TEST(PluginsCommand, ListsTemplateNamesThatTwoLibrariesOffer) {
  // The SDK example and the plugin-author test library both offer 'quiet_zone'.
  const std::string args =
      "--path " + example().parent_path().string() + " --path " + std::string(TAWS_AUTHORS_PLUGIN_DIR);
  const auto r = test::run_command(taws(args + " --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["clashes"].size(), 1u) << r.out;
  EXPECT_EQ(j["clashes"][0]["kind"], "preference");
  EXPECT_EQ(j["clashes"][0]["name"], "quiet_zone");
  const fs::path authors = fs::path(TAWS_AUTHORS_PLUGIN_DIR) / "taws_test_authors.so";
  EXPECT_EQ(j["clashes"][0]["libraries"], json::array({fs::absolute(example()).string(), authors.string()}));
  const auto text = test::run_command(taws(args));
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("preference 'quiet_zone' is offered by " + fs::absolute(example()).string() +
                          " (used) and by " + authors.string()),
            std::string::npos)
      << text.out;
}

TEST(PluginsCommand, CheckRunsTheConformanceChecksOnAnyLibrary) {
  test::TempDir dir;
  test::write_text(dir / "options.yaml",
                   "quiet_zone: {epsilon: 0.3, heard_from: [2, 5],\n"
                   "  zones: [{name: nursery, x: 7, y: 5, radius: 2}, {name: hall, x: 2, y: 2, radius: 1}]}\n");
  const auto r =
      test::run_command(taws("check " + example().string() + " --options " + (dir / "options.yaml").string()));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  for (const char* check :
       {"ok      creates with the given options", "ok      values in range: 2 functions at 2181 configurations",
        "ok      batch equals one at a time", "ok      concurrent evaluation equals serial",
        "ok      deterministic across calls and instances", "ok      NaN configurations",
        "ok      declared primitives equal evaluate"}) {
    EXPECT_NE(r.out.find(check), std::string::npos) << check << "\n" << r.out;
  }
  EXPECT_NE(r.out.find("7 checks, 0 failed"), std::string::npos) << r.out;

  // A library whose preference breaks the range of its kind: exit status 1, the check names it.
  test::write_text(dir / "faulty.yaml", "faulty_preference: {fault: hard_half}\nfaulty_backend: {}\n");
  const auto bad = test::run_command(taws("check " + std::string(TAWS_BAD_PLUGIN_DIR) + "/faulty.so --options " +
                                          (dir / "faulty.yaml").string() + " --json"));
  EXPECT_EQ(bad.status, 1) << bad.out << bad.err;
  const json j = json::parse(bad.out);
  bool found = false;
  for (const auto& c : j["checks"]) {
    if (c["subject"] == "preference 'faulty_preference'" && c["check"] == "values in range") {
      found = true;
      EXPECT_EQ(c["outcome"], "FAILED");
      EXPECT_NE(c["detail"].get<std::string>().find("for hard preference 'f1'"), std::string::npos) << c;
    }
    if (c["subject"] == "collision 'faulty_backend'") {
      EXPECT_EQ(c["outcome"], "ok") << c;
    }
  }
  EXPECT_TRUE(found) << bad.out;
}

TEST(PluginsCommand, EvalPrintsValuesAtConfigurationsAndDrawsAGrid) {
  test::TempDir dir;
  test::write_text(dir / "options.yaml",
                   "quiet_zone: {epsilon: 0.25, zones: [{name: nursery, x: 2, y: 2, radius: 1}]}\n");
  const std::string base = "eval " + example().string() + " quiet_zone --options " + (dir / "options.yaml").string();
  const auto r = test::run_command(taws(base + " --at 2,2.5 --at 5,5"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "x\ty\tnursery\n2\t2.5\t0.75\n5\t5\t1\n");
  const auto svg = test::run_command(taws(base + " --grid --svg " + (dir / "values.svg").string()));
  ASSERT_EQ(svg.status, 0) << svg.err;
  const std::string drawn = test::read_text(dir / "values.svg");
  EXPECT_NE(drawn.find("<svg"), std::string::npos) << drawn.substr(0, 80);
  EXPECT_NE(drawn.find("quiet_zone: nursery"), std::string::npos);
  const auto neither = test::run_command(taws(base));
  EXPECT_EQ(neither.status, 2);
  EXPECT_NE(neither.err.find("give --at X,Y (repeatable) or --grid"), std::string::npos) << neither.err;
}

TEST(PluginsCommand, DescribeOfABadFileFailsWithItsError) {
  test::TempDir dir;
  test::write_text(dir / "text.so", "not a library\n");
  const auto missing = test::run_command(taws("describe " + (dir / "missing.so").string()));
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "taws: error: " + (dir / "missing.so").string() + ": plugin library not found\n");
  const auto text = test::run_command(taws("describe " + (dir / "text.so").string()));
  EXPECT_EQ(text.status, 2);
  EXPECT_NE(text.err.find((dir / "text.so").string() + ": cannot load plugin library"), std::string::npos) << text.err;
  const auto throwing =
      test::run_command(taws("describe " + std::string(TAWS_BAD_PLUGIN_DIR) + "/bad_throwing_entry.so"));
  EXPECT_EQ(throwing.status, 2);
  EXPECT_NE(throwing.err.find("plugin entry point threw an exception across the C boundary"), std::string::npos)
      << throwing.err;
  EXPECT_TRUE(missing.out.empty() && text.out.empty() && throwing.out.empty());
}

}  // namespace
}  // namespace taws
