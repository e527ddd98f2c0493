// Every way a plugin library can fail, one at a time (after SQLite's
// loadext.test): each gives an Error naming the library and the problem, and
// none crashes the host. The misbehaving libraries are tiny modules built from
// tests/plugins/bad/ into the build tree's tests/ folder, never into the
// built-in plugin folder.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Error.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"

namespace taws {
namespace {

using test::error_of;

namespace fs = std::filesystem;

fs::path bad_plugin(const std::string& module) {
  return fs::path(TAWS_BAD_PLUGIN_DIR) / (module + ".so");
}

std::string open_error(const fs::path& file) {
  return error_of([&] { PluginLibrary::open(file); });
}

// "FILE: MESSAGE", the form of every loader error.
std::string expected(const fs::path& file, const std::string& message) {
  return file.string() + ": " + message;
}

// A library that fails one way, and the whole message the loader gives.
struct BrokenLibrary {
  const char* name;     // the test's name
  const char* module;   // built from tests/plugins/bad/
  const char* message;  // after "FILE: "
};

const BrokenLibrary kBrokenLibraries[] = {
    // the file
    {"MissingFile", "does_not_exist", "plugin library not found"},
    {"ASharedObjectWithoutTheEntryPoint", "bad_no_entry",
     "not a taws plugin: no exported taws_plugin_entry entry point"},
    // the entry point
    {"APluginThatRefusesTheHostVersion", "bad_refuses_host",
     "plugin ABI version mismatch: this taws speaks version 1 "
     "(bad-entry was built for ABI version 2, the host speaks 1)"},
    {"ALibraryDeclaringAnotherVersion", "bad_declares_v2",
     "plugin ABI version mismatch: the library was built for version 2, "
     "this taws speaks version 1"},
    {"AFailingInitWithAMessage", "bad_init_fails",
     "plugin initialisation failed: licence file /etc/bad-entry.lic not found"},
    {"AFailingInitWithoutAMessage", "bad_init_fails_silently",
     "plugin initialisation failed (TAWS_STATUS_UNSUPPORTED, and the plugin gave no message)"},
    {"AnEntryPointThatThrows", "bad_throwing_entry", "plugin entry point threw an exception across the C boundary"},
    // the library table
    {"NoLibraryTable", "bad_no_table", "plugin returned no library table or a truncated one"},
    {"ATruncatedLibraryTable", "bad_truncated_table", "plugin returned no library table or a truncated one"},
    {"ALibraryWithoutAName", "bad_no_name", "plugin library table has no name"},
    {"ATemplateMissingACallback", "bad_missing_callback", "malformed plugin table: activity template 0 is incomplete"},
    {"ANullTemplate", "bad_null_template", "malformed plugin table: activity template 0 is incomplete"},
    {"ATruncatedTemplate", "bad_truncated_template", "malformed plugin table: collision back end 0 is incomplete"},
    {"ATemplateCountWithoutAList", "bad_count_without_list",
     "malformed plugin table: preference template list missing"},
    {"TwoTemplatesOfOneName", "bad_duplicate_names",
     "malformed plugin table: two activity templates named 'bad_activity'"},
    {"AnOptionCountWithoutAList", "bad_options_without_list",
     "malformed plugin table: template 'bad_preference' has no option list"},
};

class BrokenLibraryTest : public testing::TestWithParam<BrokenLibrary> {};

TEST_P(BrokenLibraryTest, IsRefusedWithItsReason) {
  const fs::path file = bad_plugin(GetParam().module);
  EXPECT_EQ(open_error(file), expected(file, GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(PluginLoaderFailure, BrokenLibraryTest, testing::ValuesIn(kBrokenLibraries),
                         [](const testing::TestParamInfo<BrokenLibrary>& test) {
                           return std::string(test.param.name);
                         });

// ------------------------------------------------------------ the file --

TEST(PluginLoaderFailure, ADirectory) {
  EXPECT_EQ(open_error(TAWS_BAD_PLUGIN_DIR),
            expected(TAWS_BAD_PLUGIN_DIR, "is a directory, expected a plugin library (.so)"));
}

TEST(PluginLoaderFailure, ATextFileNamedSo) {
  test::TempDir dir;
  const fs::path file = dir / "notes.so";
  // Longer than an ELF header, so that the loader reads one and refuses it.
  test::write_text(file,
                   "This is a text file, not a shared object, whatever its name says.\n"
                   "A loader must refuse it with a message, not crash.\n");
  const std::string msg = open_error(file);
  const std::string prefix = expected(file, "cannot load plugin library (not a shared object for this system?): ");
  EXPECT_EQ(msg.substr(0, prefix.size()), prefix) << msg;
  EXPECT_NE(msg.find("invalid ELF header"), std::string::npos) << msg;  // what dlopen said
}

TEST(PluginLoaderFailure, ATruncatedSharedObject) {
  // The first bytes of a real plugin: an ELF header and nothing behind it.
  test::TempDir dir;
  const fs::path file = dir / "truncated.so";
  {
    std::ifstream in(bad_plugin("faulty"), std::ios::binary);
    std::vector<char> head(100);
    in.read(head.data(), std::streamsize(head.size()));
    std::ofstream out(file, std::ios::binary);
    out.write(head.data(), in.gcount());
  }
  const std::string msg = open_error(file);
  EXPECT_EQ(msg.rfind(expected(file, "cannot load plugin library"), 0), 0u) << msg;
}

// ----------------------------------------------------- the search path --

TEST(PluginLoaderFailure, DiscoveryListsEveryFailureAndKeepsTheGoodLibraries) {
  PluginRegistry registry(PluginSearchOptions{{TAWS_BAD_PLUGIN_DIR}, false, false});
  std::vector<std::string> errors;
  const auto libraries = registry.discover(&errors);
  ASSERT_EQ(libraries.size(), 1u);  // faulty.so loads; its instances misbehave later
  EXPECT_EQ(libraries[0]->name(), "taws-test-faulty");
  // Every other module of tests/plugins/bad fails, each with its own file named.
  EXPECT_GE(errors.size(), 15u);
  for (const std::string& e : errors) EXPECT_EQ(e.rfind(TAWS_BAD_PLUGIN_DIR, 0), 0u) << e;
}

TEST(PluginLoaderFailure, FindReportsWhatWasSearchedAndWhatFailed) {
  PluginRegistry registry(PluginSearchOptions{{TAWS_BAD_PLUGIN_DIR}, false, false});
  const std::string msg = error_of([&] { registry.find(PluginKind::activity, "nowhere", {}); });
  EXPECT_EQ(msg.rfind("no activity plugin named 'nowhere' in " + std::string(TAWS_BAD_PLUGIN_DIR), 0), 0u) << msg;
  EXPECT_NE(msg.find("libraries that failed to load: "), std::string::npos) << msg;
  const std::string wrong_kind =
      error_of([&] { registry.find(PluginKind::collision, "faulty_activity", bad_plugin("faulty")); });
  EXPECT_EQ(wrong_kind, expected(bad_plugin("faulty"), "provides no collision plugin named 'faulty_activity'"));
}

TEST(PluginLoaderFailure, AnUnknownNameIsReportedWhereTheScenarioAsksForItWithTheSearchPathResolved) {
  // A relative entry is shown absolute, a missing one marked.
  test::TempDir dir;
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  PluginRegistry registry(PluginSearchOptions{{"plugins", TAWS_BAD_PLUGIN_DIR}, false, false});
  const std::string msg =
      error_of([&] { registry.find(PluginKind::preference, "crowd", {}, "scene.yaml: preferences[0]"); });
  fs::current_path(cwd);
  const std::string resolved = fs::weakly_canonical(dir.path()).string() + "/plugins (missing), ";
  EXPECT_EQ(msg.rfind("scene.yaml: preferences[0]: no preference plugin named 'crowd' in " + resolved +
                          std::string(TAWS_BAD_PLUGIN_DIR) + " (give its library",
                      0),
            0u)
      << msg;
  // With an explicit library too.
  EXPECT_EQ(
      error_of(
          [&] { registry.find(PluginKind::preference, "crowd", bad_plugin("faulty"), "scene.yaml: preferences[0]"); }),
      "scene.yaml: preferences[0]: " + expected(bad_plugin("faulty"), "provides no preference plugin named 'crowd'"));
}

// ------------------------------------------------- misbehaving instances --

// A free 10 m x 10 m map for the faulty activities and preferences.
class FaultyInstance : public ::testing::Test {
 protected:
  FaultyInstance()
      : checker_(test::make_grid(kCells, kCells, kResolution, {})), host_(&checker_, fs::temp_directory_path()) {}

  PluginTemplateRef faulty(PluginKind kind, const std::string& name) {
    return registry_.find(kind, name, bad_plugin("faulty"));
  }
  std::unique_ptr<ActivityPlugin> activity(const std::string& fault) {
    return std::make_unique<ActivityPlugin>(faulty(PluginKind::activity, "faulty_activity"), "bad",
                                            test::yaml_value("{fault: " + fault + "}"), host_, "test.yaml");
  }
  std::unique_ptr<PreferencePlugin> preference(const std::string& fault) {
    return std::make_unique<PreferencePlugin>(faulty(PluginKind::preference, "faulty_preference"), "bad",
                                              test::yaml_value("{fault: " + fault + "}"), host_, "test.yaml");
  }
  std::unique_ptr<PluginCollisionChecker> backend(const std::string& fault) {
    return std::make_unique<PluginCollisionChecker>(faulty(PluginKind::collision, "faulty_backend"), "bad",
                                                    test::yaml_value("{fault: " + fault + "}"),
                                                    fs::temp_directory_path(), "test.yaml");
  }

  // Both functions at (1, 2) and (3, 4).
  static void evaluate(const ScoringPlugin& p) {
    const std::vector<double> configs = {1, 2, 3, 4};
    std::vector<float> out(4);
    p.evaluate(configs, 2, 0, 2, out.data(), 2);
  }

  std::string context(const char* kind, const char* name) const {
    return std::string(kind) + " plugin '" + name + "' (instance 'bad', " + bad_plugin("faulty").string() + "): ";
  }
  std::string activity_context() const { return context("activity", "faulty_activity"); }
  std::string preference_context() const { return context("preference", "faulty_preference"); }
  std::string backend_context() const { return context("collision", "faulty_backend"); }

  static constexpr std::uint32_t kCells = 200;
  static constexpr double kResolution = 0.05;
  PluginRegistry registry_{PluginSearchOptions{{}, false, false}};
  GridCollisionChecker checker_;
  PluginHost host_;
};

TEST_F(FaultyInstance, WellBehavedInstancesWork) {
  // The control: with fault 'none' everything works, so each failure below is its fault's.
  const auto a = activity("none");
  EXPECT_EQ(a->activities().size(), 2u);
  EXPECT_NO_THROW(evaluate(*a));
  const auto p = preference("none");
  EXPECT_EQ(p->preferences().size(), 2u);
  EXPECT_NO_THROW(evaluate(*p));
  const auto b = backend("none");
  EXPECT_EQ(b->dimension(), 2u);
  const double q[2] = {1, 1}, r[2] = {4, 5};
  EXPECT_TRUE(b->point_valid(q));
  EXPECT_TRUE(b->motion_valid(q, r));
  EXPECT_DOUBLE_EQ(b->distance(q, r), 5.0);
}

TEST_F(FaultyInstance, AnOptionValueTheHostRefuses) {
  // The host checks the declared choices before the plugin sees anything.
  const std::string msg = error_of([&] { activity("sometimes"); });
  const std::string prefix = "test.yaml: plugin 'faulty_activity': option 'fault': expected one of none|create_fails|";
  const std::string suffix = ", got 'sometimes'";
  EXPECT_EQ(msg.rfind(prefix, 0), 0u) << msg;
  ASSERT_GE(msg.size(), suffix.size());
  EXPECT_EQ(msg.substr(msg.size() - suffix.size()), suffix) << msg;
}

TEST_F(FaultyInstance, CreateFailsWithAMessage) {
  EXPECT_EQ(error_of([&] { activity("create_fails"); }),
            activity_context() + "option 'fault': refusing to create (as asked)");
  EXPECT_EQ(error_of([&] { preference("create_fails"); }),
            preference_context() + "option 'fault': refusing to create (as asked)");
  EXPECT_EQ(error_of([&] { backend("create_fails"); }),
            backend_context() + "option 'fault': refusing to create (as asked)");
}

TEST_F(FaultyInstance, CreateFailsSilentlyOrMakesNoInstance) {
  EXPECT_EQ(error_of([&] { activity("create_fails_silently"); }),
            activity_context() + "create failed (TAWS_STATUS_ERROR, and the plugin gave no message)");
  EXPECT_EQ(error_of([&] { activity("create_fails_odd_status"); }),
            activity_context() + "create failed (unknown status 42, and the plugin gave no message)");
  EXPECT_EQ(error_of([&] { activity("create_no_instance"); }),
            activity_context() + "create returned TAWS_STATUS_OK but no instance");
}

TEST_F(FaultyInstance, CreateThrows) {
  EXPECT_EQ(error_of([&] { activity("create_throws"); }),
            activity_context() + "create threw an exception across the C boundary");
  EXPECT_EQ(error_of([&] { backend("create_throws"); }),
            backend_context() + "create threw an exception across the C boundary");
}

TEST_F(FaultyInstance, CountingOrDescribingTheFunctionsFails) {
  EXPECT_EQ(error_of([&] { activity("count_fails"); }),
            activity_context() + "activity_count failed: the function table is corrupt");
  EXPECT_EQ(error_of([&] { activity("info_fails"); }),
            activity_context() + "activity_info(0) failed: no such activity");
  EXPECT_EQ(error_of([&] { activity("null_id"); }), activity_context() + "activity 0 id is empty");
  EXPECT_EQ(error_of([&] { activity("duplicate_ids"); }), activity_context() + "two activities with id 'f0'");
  EXPECT_EQ(error_of([&] { activity("bad_duration"); }),
            activity_context() + "activity 'f0' has duration -1, expected a finite number >= 0");
  EXPECT_EQ(error_of([&] { preference("neither_kind"); }),
            preference_context() + "preference 'f0' is neither hard nor soft");
}

// The callbacks the host makes while it builds an instance, distances and
// destroy. DISABLED until engine/plugins/PluginHost.cpp guards them as it
// guards create, evaluate and the checks: today an exception from
// activity_count / activity_info / preference_count / preference_info /
// space_info / distances escapes as a bare std::exception (no library named,
// the instance leaked), and one from destroy terminates the process.
TEST_F(FaultyInstance, CountingOrDescribingThrows) {
  EXPECT_EQ(error_of([&] { activity("count_throws"); }),
            activity_context() + "activity_count threw an exception across the C boundary");
  EXPECT_EQ(error_of([&] { activity("info_throws"); }),
            activity_context() + "activity_info threw an exception across the C boundary");
  EXPECT_EQ(error_of([&] { preference("count_throws"); }),
            preference_context() + "preference_count threw an exception across the C boundary");
  EXPECT_EQ(error_of([&] { preference("info_throws"); }),
            preference_context() + "preference_info threw an exception across the C boundary");
}

TEST_F(FaultyInstance, CollisionSpaceInfoOrDistanceThrows) {
  EXPECT_EQ(error_of([&] { backend("space_throws"); }),
            backend_context() + "space_info threw an exception across the C boundary");
  const auto b = backend("distance_throws");
  const double q[2] = {1, 1}, r[2] = {4, 5};
  EXPECT_EQ(error_of([&] { b->distance(q, r); }),
            backend_context() + "distances threw an exception across the C boundary");
}

TEST_F(FaultyInstance, DestroyThrows) {
  // Destructors cannot throw: the host notes it and goes on (no std::terminate).
  auto a = activity("destroy_throws");
  EXPECT_NO_THROW(evaluate(*a));
  a.reset();
  SUCCEED() << "the host survived a throwing destroy";
}

TEST_F(FaultyInstance, EvaluateFails) {
  const auto a = activity("evaluate_fails");
  EXPECT_EQ(error_of([&] { evaluate(*a); }), activity_context() + "evaluate failed: lookup table missing");
}

TEST_F(FaultyInstance, BareFailuresNameTheStatus) {
  // A failure status without a message: the host names the callback and the status.
  EXPECT_EQ(error_of([&] { evaluate(*activity("evaluate_fails_silently")); }),
            activity_context() + "evaluate failed (TAWS_STATUS_OUT_OF_MEMORY, and the plugin gave no message)");
  EXPECT_EQ(error_of([&] { activity("count_fails_silently"); }),
            activity_context() + "activity_count failed (TAWS_STATUS_UNSUPPORTED, and the plugin gave no message)");
  EXPECT_STREQ(to_string(TAWS_STATUS_INVALID_ARGUMENT), "TAWS_STATUS_INVALID_ARGUMENT");
  EXPECT_STREQ(PluginHost::api()->status_name(TAWS_STATUS_ABI_MISMATCH), "TAWS_STATUS_ABI_MISMATCH");
  EXPECT_STREQ(PluginHost::api()->status_name(static_cast<taws_status>(99)), "unknown status");
}

TEST_F(FaultyInstance, EvaluateThrows) {
  const auto a = activity("evaluate_throws");
  EXPECT_EQ(error_of([&] { evaluate(*a); }), activity_context() + "evaluate threw an exception across the C boundary");
  const auto u = activity("evaluate_throws_unknown");  // not even a std::exception
  EXPECT_EQ(error_of([&] { evaluate(*u); }), activity_context() + "evaluate threw an exception across the C boundary");
  const auto p = preference("evaluate_throws");
  EXPECT_EQ(error_of([&] { evaluate(*p); }),
            preference_context() + "evaluate threw an exception across the C boundary");
  // The instance is still usable after a failed call (nothing was left half-done in the host).
  EXPECT_EQ(error_of([&] { evaluate(*a); }), activity_context() + "evaluate threw an exception across the C boundary");
}

TEST_F(FaultyInstance, ActivityValueNaN) {
  const auto a = activity("nan");
  EXPECT_EQ(error_of([&] { evaluate(*a); }),
            activity_context() + "returned NaN (or no value) for activity 'f1' at (3, 4), expected a value in [0, 1]");
}

TEST_F(FaultyInstance, ActivityValueAboveOne) {
  const auto a = activity("above_one");
  EXPECT_EQ(error_of([&] { evaluate(*a); }),
            activity_context() + "returned 1.5 for activity 'f1' at (3, 4), expected a value in [0, 1]");
}

TEST_F(FaultyInstance, ActivityValueNegative) {
  const auto a = activity("negative");
  EXPECT_EQ(error_of([&] { evaluate(*a); }),
            activity_context() + "returned -0.5 for activity 'f1' at (3, 4), expected a value in [0, 1]");
}

TEST_F(FaultyInstance, ActivityValueUnwritten) {
  const auto a = activity("unwritten");
  EXPECT_EQ(error_of([&] { evaluate(*a); }),
            activity_context() + "returned NaN (or no value) for activity 'f1' at (3, 4), expected a value in [0, 1]");
}

TEST_F(FaultyInstance, PreferenceValueNegative) {
  const auto p = preference("negative");
  EXPECT_EQ(error_of([&] { evaluate(*p); }),
            preference_context() + "returned -0.5 for soft preference 'f1' at (3, 4), expected a value in [0, 1]");
}

TEST_F(FaultyInstance, PreferenceValueNaNInfiniteOrUnwritten) {
  for (const char* fault : {"nan", "unwritten"}) {
    const auto p = preference(fault);
    EXPECT_EQ(error_of([&] { evaluate(*p); }), preference_context() +
                                                   "returned NaN (or no value) for soft preference 'f1' "
                                                   "at (3, 4), expected a value in [0, 1]")
        << fault;
  }
  const auto p = preference("infinite");
  EXPECT_EQ(error_of([&] { evaluate(*p); }),
            preference_context() + "returned inf for soft preference 'f1' at (3, 4), expected a value in [0, 1]");
}

TEST_F(FaultyInstance, ASoftPreferenceAboveOneIsRefusedWhereItIsReturned) {
  // Soft: [0, 1] (1 neutral); 1.5 would make a negative stopping cost later.
  const auto p = preference("soft_above_one");
  EXPECT_EQ(error_of([&] { evaluate(*p); }),
            preference_context() + "returned 1.5 for soft preference 'f1' at (3, 4), expected a value in [0, 1]");
}

TEST_F(FaultyInstance, AHardPreferenceIsZeroOrOne) {
  const auto half = preference("hard_half");
  EXPECT_TRUE(half->preferences()[1].hard);
  EXPECT_EQ(
      error_of([&] { evaluate(*half); }),
      preference_context() + "returned 0.5 for hard preference 'f1' at (3, 4), expected 0 (forbidden) or 1 (allowed)");
  const auto none = preference("hard_none");
  EXPECT_EQ(error_of([&] { evaluate(*none); }), "");
}

TEST_F(FaultyInstance, CollisionSpaceInfoFails) {
  EXPECT_EQ(error_of([&] { backend("space_fails"); }),
            backend_context() + "space_info failed: the robot model is missing");
  EXPECT_EQ(error_of([&] { backend("zero_dimension"); }),
            backend_context() + "space_info failed: no dimension or no bounds");
  EXPECT_EQ(error_of([&] { backend("no_bounds"); }),
            backend_context() + "space_info failed: no dimension or no bounds");
}

TEST_F(FaultyInstance, CollisionBadBounds) {
  EXPECT_EQ(error_of([&] { backend("inverted_bounds"); }),
            backend_context() + "space_info gave invalid bounds on axis 1");
  EXPECT_EQ(error_of([&] { backend("nan_bounds"); }), backend_context() + "space_info gave invalid bounds on axis 0");
}

// Batches small enough for one call and large enough for the host's parallel split.
constexpr std::size_t kSmallBatch = 3, kLargeBatch = 2000;

TEST_F(FaultyInstance, CollisionValuesOtherThanZeroOrOne) {
  const auto points = backend("points_non_binary");
  const auto motions = backend("motions_non_binary");
  for (std::size_t n : {kSmallBatch, kLargeBatch}) {
    const std::vector<double> q(2 * n, 1.0);
    std::vector<std::uint8_t> valid(n);
    EXPECT_EQ(error_of([&] { points->check_points(q, valid); }),
              backend_context() + "check_points returned a value other than 0 or 1")
        << n;
    EXPECT_EQ(error_of([&] { motions->check_motions(q, q, valid); }),
              backend_context() + "check_motions returned a value other than 0 or 1")
        << n;
  }
}

TEST_F(FaultyInstance, CollisionCheckFailsOrThrows) {
  const auto fails = backend("points_fail");
  const auto points = backend("points_throw");
  const auto motions = backend("motions_throw");
  for (std::size_t n : {kSmallBatch, kLargeBatch}) {
    const std::vector<double> q(2 * n, 1.0);
    std::vector<std::uint8_t> valid(n);
    EXPECT_EQ(error_of([&] { fails->check_points(q, valid); }),
              backend_context() + "check_points failed: the scene is not loaded");
    EXPECT_EQ(error_of([&] { points->check_points(q, valid); }),
              backend_context() + "check_points threw an exception across the C boundary");
    EXPECT_EQ(error_of([&] { motions->check_motions(q, q, valid); }),
              backend_context() + "check_motions threw an exception across the C boundary");
  }
}

TEST_F(FaultyInstance, CollisionDistanceNegative) {
  const auto b = backend("bad_distance");
  const double q[2] = {1, 1}, r[2] = {4, 5};
  EXPECT_EQ(error_of([&] { b->distance(q, r); }), backend_context() + "distances returned -1");
}

}  // namespace
}  // namespace taws
