// What an outside plugin author relies on (plugin.h): the host handle kept
// from create() and queried from concurrent evaluate calls, the broadcast
// line-of-sight query, option_get's messages, the C maths library linked by
// taws_add_plugin, ragged option lists refused, and the SDK example's
// listener (the broadcast query and its line-of-sight primitive agreeing).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Error.h"
#include "taws/core/Random.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/PluginOptions.h"

namespace taws {
namespace {

using test::error_of;

namespace fs = std::filesystem;

fs::path authors_plugin() {
  return fs::path(TAWS_AUTHORS_PLUGIN_DIR) / "taws_test_authors.so";
}

// A 10 m x 10 m map (0.05 m cells) with a wall at x in [5, 5.25), y < 7.5.
class AuthorPlugins : public ::testing::Test {
 protected:
  AuthorPlugins()
      : checker_(test::make_grid(kCells, kCells, kResolution, {{100, 0, 105, 150}})),
        host_(&checker_, fs::temp_directory_path()) {}

  std::unique_ptr<ActivityPlugin> probe(const std::string& options) {
    return std::make_unique<ActivityPlugin>(registry_.find(PluginKind::activity, "sight_probe", authors_plugin()),
                                            "probe", test::yaml_value(options), host_, "test.yaml");
  }
  // Configuration-major (x, y) pairs, uniform over the map, fixed seed.
  static std::vector<double> configurations(std::size_t n) {
    Rng rng(kSeed);
    std::vector<double> q(2 * n);
    for (double& v : q) v = rng.uniform(0.1, 9.9);
    return q;
  }
  static std::vector<float> values(const ScoringPlugin& p, const std::vector<double>& q) {
    std::vector<float> out(q.size() / 2);
    p.evaluate(q, 2, 0, 1, out.data(), out.size());
    return out;
  }

  static constexpr std::uint32_t kCells = 200;
  static constexpr double kResolution = 0.05;
  static constexpr std::uint64_t kSeed = 22;
  PluginRegistry registry_{PluginSearchOptions{{}, false, false}};
  GridCollisionChecker checker_;
  PluginHost host_;
};

TEST_F(AuthorPlugins, ACPluginCallingTheMathsLibraryLinksThroughTheHelperAndLoads) {
  // authors.c calls exp and sqrt; taws_add_plugin links libm, so --no-undefined passes.
  const auto p = probe("{target: [2, 5]}");
  const std::vector<double> q = {2, 6, 2, 5};  // 1 m from the target, and on it
  std::vector<float> out(2);
  p->evaluate(q, 2, 0, 1, out.data(), 2);
  EXPECT_FLOAT_EQ(out[0], static_cast<float>(std::exp(-1.0)));
  EXPECT_FLOAT_EQ(out[1], 1.0f);
}

TEST_F(AuthorPlugins, TheBroadcastQueryEqualsOneTargetCopyPerConfiguration) {
  const std::vector<double> q = configurations(3000);
  const std::vector<float> broadcast = values(*probe("{target: [2, 5]}"), q);
  const std::vector<float> pairs = values(*probe("{target: [2, 5], pairs: true}"), q);
  ASSERT_EQ(broadcast, pairs);
  std::size_t blocked = 0;
  for (std::size_t i = 0; i < broadcast.size(); ++i) {
    const bool clear = host_.sight_clear(q[2 * i], q[2 * i + 1], 2, 5, false);
    EXPECT_EQ(broadcast[i] > 0.0f, clear) << i;
    blocked += clear ? 0 : 1;
  }
  EXPECT_GT(blocked, 100u);  // the wall hides a good part of the map
}

TEST_F(AuthorPlugins, TheBroadcastFormOnTheCollisionLayerAndItsMisuse) {
  const std::vector<double> q = configurations(500);
  std::vector<double> x(500), y(500), tx(500, 2.0), ty(500, 5.0);
  for (std::size_t i = 0; i < 500; ++i) {
    x[i] = q[2 * i];
    y[i] = q[2 * i + 1];
  }
  const double* from_axes[2] = {x.data(), y.data()};
  const double* pair_axes[2] = {tx.data(), ty.data()};
  const double one_x = 2.0, one_y = 5.0;
  const double* one_axes[2] = {&one_x, &one_y};
  const taws_batch from{sizeof(taws_batch), 2, 500, from_axes};
  const taws_batch pairs{sizeof(taws_batch), 2, 500, pair_axes};
  const taws_batch one{sizeof(taws_batch), 2, 1, one_axes};
  std::vector<std::uint8_t> a(500), b(500);
  PluginError error;
  taws_segment_query query{sizeof(taws_segment_query), TAWS_LAYER_COLLISION, 0, &from, &pairs, a.data()};
  ASSERT_EQ(PluginHost::api()->segments_clear(host_.handle(), &query, error.handle()), TAWS_STATUS_OK);
  query.flags = TAWS_SEGMENT_BROADCAST_TO;
  query.to = &one;
  query.clear = b.data();
  ASSERT_EQ(PluginHost::api()->segments_clear(host_.handle(), &query, error.handle()), TAWS_STATUS_OK);
  EXPECT_EQ(a, b);
  // Broadcast needs a `to` of exactly one configuration.
  query.to = &pairs;
  EXPECT_EQ(PluginHost::api()->segments_clear(host_.handle(), &query, error.handle()), TAWS_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(error.message(), "segments_clear: TAWS_SEGMENT_BROADCAST_TO needs one configuration in `to`, got 500");
}

TEST_F(AuthorPlugins, TheHostHandleKeptFromCreateServesConcurrentEvaluateCalls) {
  // plugin.h: the handle is valid until destroy() and host queries may be
  // called from concurrent evaluate calls. Eight threads evaluate
  // overlapping slices of one instance; every value equals the serial one.
  const auto p = probe("{target: [2, 5]}");
  const std::vector<double> q = configurations(4000);
  const std::vector<float> serial = values(*p, q);
  constexpr std::size_t kThreads = 8, kSlice = 1000, kRounds = 5;
  std::vector<std::vector<float>> got(kThreads, std::vector<float>(kSlice));
  std::vector<std::string> errors(kThreads);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const std::size_t begin = (t * 400) % (q.size() / 2 - kSlice);
      const std::span<const double> slice(q.data() + 2 * begin, 2 * kSlice);
      for (std::size_t r = 0; r < kRounds && errors[t].empty(); ++r) {
        errors[t] = error_of([&] { p->evaluate(slice, 2, 0, 1, got[t].data(), kSlice); });
        for (std::size_t i = 0; i < kSlice; ++i)
          if (got[t][i] != serial[begin + i]) errors[t] = "value " + std::to_string(begin + i) + " differs";
      }
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t t = 0; t < kThreads; ++t) EXPECT_EQ(errors[t], "") << "thread " << t;
}

TEST_F(AuthorPlugins, TheExampleListenerUsesTheBroadcastQueryAndAgreesWithItsPrimitives) {
  const auto zone = std::make_unique<PreferencePlugin>(
      registry_.find(PluginKind::preference, "quiet_zone", TAWS_EXAMPLE_PLUGIN), "quiet",
      test::yaml_value("{epsilon: 0.25, heard_from: [2, 5], zones: [{name: far, x: 7, y: 5, radius: 2.5},"
                       " {name: near, x: 3, y: 3, radius: 1.5}]}"),
      host_, "test.yaml");
  ASSERT_NE(zone->primitives(), nullptr);
  const std::vector<double> q = configurations(3000);
  const std::size_t n = q.size() / 2;
  std::vector<float> host(2 * n), plugin(2 * n);
  zone->evaluate(q, 2, 0, 2, host.data(), n);
  zone->evaluate_callback(q, 2, 0, 2, plugin.data(), n);
  ASSERT_EQ(host, plugin);
  // Inside 'far', behind the wall the listener does not hear: no cost there.
  std::size_t heard = 0, unheard = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = q[2 * i] - 7, dy = q[2 * i + 1] - 5;
    if (dx * dx + dy * dy >= 2.5 * 2.5) continue;
    const bool clear = host_.sight_clear(q[2 * i], q[2 * i + 1], 2, 5, false);
    EXPECT_EQ(plugin[i], clear ? 0.75f : 1.0f) << i;
    (clear ? heard : unheard) += 1;
  }
  EXPECT_GT(heard, 10u);
  EXPECT_GT(unheard, 10u);
}

// ------------------------------------------------------------ shapes --

TEST_F(AuthorPlugins, AnInstanceHandsOverShapesToDraw) {
  const auto shelf = std::make_unique<ActivityPlugin>(registry_.find(PluginKind::activity, "shelf", authors_plugin()),
                                                      "shelf", Value(), host_, "test.yaml");
  const std::vector<PluginShape>& s = shelf->shapes();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].kind, TAWS_SHAPE_SEGMENT);
  EXPECT_EQ(s[0].points, (std::vector<double>{4, 1, 4, 4}));
  EXPECT_EQ(s[0].function, 0u);
  EXPECT_EQ(s[0].rgba, 0x804020ffu);
  EXPECT_EQ(s[1].kind, TAWS_SHAPE_POLYGON);
  EXPECT_EQ(s[1].points, (std::vector<double>{1, 1, 3, 1, 3, 2, 1, 2}));
  EXPECT_EQ(s[1].function, PluginShape::kNoFunction);
  EXPECT_EQ(s[2].kind, TAWS_SHAPE_LABEL);
  EXPECT_EQ(s[2].text, "shelf A");
  // The SDK example: a disc and a label per zone, and its listener.
  const auto zone = std::make_unique<PreferencePlugin>(
      registry_.find(PluginKind::preference, "quiet_zone", TAWS_EXAMPLE_PLUGIN), "quiet",
      test::yaml_value("{heard_from: [2, 5], zones: [{name: a, x: 7, y: 5, radius: 2}, {name: b, x: 3, y: 3, "
                       "radius: 1}]}"),
      host_, "test.yaml");
  ASSERT_EQ(zone->shapes().size(), 5u);
  EXPECT_EQ(zone->shapes()[2].kind, TAWS_SHAPE_DISC);
  EXPECT_EQ(zone->shapes()[2].radius, 1.0);
  EXPECT_EQ(zone->shapes()[3].text, "b");
  EXPECT_EQ(zone->shapes()[4].kind, TAWS_SHAPE_POINT);
}

TEST_F(AuthorPlugins, AMalformedShapeTableIsRefusedNamingTheShape) {
  const std::string context = "activity plugin 'shelf' (instance 'shelf', " + authors_plugin().string() + "): shapes: ";
  const auto error = [&](const std::string& fault) {
    return error_of([&] {
      ActivityPlugin(registry_.find(PluginKind::activity, "shelf", authors_plugin()), "shelf",
                     test::yaml_value("{fault: " + fault + "}"), host_, "test.yaml");
    });
  };
  EXPECT_EQ(error("unknown_kind"), context + "shape 1: unknown kind 9");
  EXPECT_EQ(error("short_polygon"), context + "shape 1 (polygon): expected 3 to 65536 vertices, got 2");
  EXPECT_EQ(error("nan"), context + "shape 0 (segment): coordinates must be finite, got nan");
  EXPECT_EQ(error("function"), context + "shape 2 (label): function 1, the instance has 1");
  EXPECT_EQ(error("no_text"), context + "shape 2 (label): a label needs text");
}

TEST(PlanSvg, DrawsTheShapesPluginsHandOver) {
  // The bundled factory delivery with the SDK example's quiet zone added, a few planner calls.
  test::TempDir dir;
  for (const char* f : {"factory.yaml", "factory.pgm", "factory.features.yaml"})
    fs::copy_file(test::factory_example_dir() / f, dir / f);
  std::string text = test::read_text(test::factory_example_dir() / "factory-delivery.yaml");
  text = text.substr(0, text.find("anytime:\n")) +
         "anytime: {call_limit: 120, time_limit: 600, max_calls: 2, stop_when_optimal: false}\n";
  const std::string zone = "preferences:\n  - plugin: quiet_zone\n    library: " + std::string(TAWS_EXAMPLE_PLUGIN) +
                           "\n    options: {zones: [{name: quiet_office, x: 5, y: 5, radius: 1.5}]}\n";
  text.replace(text.find("preferences:\n"), std::string("preferences:\n").size(), zone);
  test::write_text(dir / "delivery.yaml", text);
  const auto r = test::run_command(test::taws_program().string() + " plan " + (dir / "delivery.yaml").string() +
                                   " --seed 4 --svg " + (dir / "plan.svg").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string svg = test::read_text(dir / "plan.svg");
  const std::size_t group = svg.find("id=\"plugin-shapes\"");
  ASSERT_NE(group, std::string::npos);
  EXPECT_NE(svg.find(">quiet_office<", group), std::string::npos);
  EXPECT_NE(svg.find("<polygon", group), std::string::npos);
}

// ------------------------------------------------------------ name clash --

TEST(PluginNameClash, AFindWarnsNamingBothWhenAnOpenLibraryFurtherAlongOffersTheName) {
  const fs::path example = fs::absolute(TAWS_EXAMPLE_PLUGIN);
  PluginRegistry registry(PluginSearchOptions{{example.parent_path(), TAWS_AUTHORS_PLUGIN_DIR}, false, false});
  registry.load(authors_plugin());  // already open, as for another instance
  ::testing::internal::CaptureStderr();
  const PluginTemplateRef ref = registry.find(PluginKind::preference, "quiet_zone", {}, "scene.yaml: preferences[0]");
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(ref.library->name(), "example-quiet-zone");
  EXPECT_NE(err.find("scene.yaml: preferences[0]: plugin name clash: preference 'quiet_zone' is offered by " +
                     example.string() + " (used) and by " + authors_plugin().string() +
                     "; give the instance a `library` to choose"),
            std::string::npos)
      << err;
  // Every clash among the libraries of a search path, in search order.
  const std::vector<PluginNameClash> clashes = name_clashes(registry.discover());
  ASSERT_EQ(clashes.size(), 1u);
  EXPECT_EQ(describe(clashes[0]), "preference 'quiet_zone' is offered by " + example.string() + " (used) and by " +
                                      authors_plugin().string());
  // Without the later library open nothing more is opened, and nothing said.
  PluginRegistry fresh(PluginSearchOptions{{example.parent_path(), TAWS_AUTHORS_PLUGIN_DIR}, false, false});
  ::testing::internal::CaptureStderr();
  fresh.find(PluginKind::preference, "quiet_zone");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(fresh.loaded().size(), 1u);
}

// ------------------------------------------------------------ option_get --

const taws_field_decl kFields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, nullptr, 0, 0, "the id"},
    {sizeof(taws_field_decl), "x", TAWS_OPTION_REAL, nullptr, -10, 10, "metres"},
};
const taws_option_decl kOptions[] = {
    {sizeof(taws_option_decl), "radius", TAWS_OPTION_REAL, "1.5", 0, 0, nullptr, "metres", nullptr, 0, nullptr},
    {sizeof(taws_option_decl), "points", TAWS_OPTION_REAL_LIST, "[]", 0, 0, nullptr, "x, y pairs", nullptr, 0, nullptr},
    {sizeof(taws_option_decl), "shelves", TAWS_OPTION_RECORDS, "[]", 0, 0, nullptr, "records", kFields, 2, nullptr},
};

PluginOptions parse(const std::string& yaml) {
  return PluginOptions::parse(kOptions, 3, test::yaml_value(yaml), "crowd", "test.yaml", fs::temp_directory_path());
}

taws_option_query query(std::uint32_t type, const char* name, taws_error* error, const char* field = nullptr,
                        std::uint64_t index = 0) {
  taws_option_query q{};
  q.struct_size = sizeof q;
  q.type = type;
  q.name = name;
  q.field = field;
  q.index = index;
  q.error = error;
  return q;
}

TEST(OptionGet, ReadsEveryKindOfValue) {
  const PluginOptions o = parse("{points: [[1, 2], [3, 4]], shelves: [{name: a, x: 2.5}]}");
  PluginError error;
  auto q = query(TAWS_OPTION_REAL, "radius", error.handle());
  ASSERT_EQ(PluginHost::api()->option_get(o.handle(), &q), TAWS_STATUS_OK);
  EXPECT_EQ(q.real_value, 1.5);
  q = query(TAWS_OPTION_REAL_LIST, "points", error.handle());
  ASSERT_EQ(PluginHost::api()->option_get(o.handle(), &q), TAWS_STATUS_OK);
  ASSERT_EQ(q.list_count, 4u);
  EXPECT_EQ(q.list_values[3], 4.0);
  q = query(TAWS_OPTION_RECORDS, "shelves", error.handle());
  ASSERT_EQ(PluginHost::api()->option_get(o.handle(), &q), TAWS_STATUS_OK);
  EXPECT_EQ(q.list_count, 1u);
  q = query(TAWS_OPTION_REAL, "shelves", error.handle(), "x", 0);
  ASSERT_EQ(PluginHost::api()->option_get(o.handle(), &q), TAWS_STATUS_OK);
  EXPECT_EQ(q.real_value, 2.5);
  q = query(TAWS_OPTION_STRING, "shelves", error.handle(), "name", 0);
  ASSERT_EQ(PluginHost::api()->option_get(o.handle(), &q), TAWS_STATUS_OK);
  EXPECT_STREQ(q.string_value, "a");
  EXPECT_EQ(error.message(), "");
}

TEST(OptionGet, DescribesEveryFailure) {
  const PluginOptions o = parse("{shelves: [{name: a, x: 2.5}]}");
  const auto failure = [&](taws_option_query q) {
    PluginError error;
    q.error = error.handle();
    EXPECT_EQ(PluginHost::api()->option_get(o.handle(), &q), TAWS_STATUS_INVALID_ARGUMENT);
    return error.message();
  };
  EXPECT_EQ(failure(query(TAWS_OPTION_REAL, "radios", nullptr)),
            "option 'radios': the plugin declares no such option (declared: points, radius, shelves)");
  EXPECT_EQ(failure(query(TAWS_OPTION_INT, "radius", nullptr)), "option 'radius' is a real option, asked for as int");
  EXPECT_EQ(failure(query(TAWS_OPTION_REAL, "shelves", nullptr, "x", 3)),
            "option 'shelves': record 3 does not exist (1 records)");
  EXPECT_EQ(failure(query(TAWS_OPTION_REAL, "shelves", nullptr, "z", 0)),
            "option 'shelves': records have no field 'z' (fields: name, x)");
  EXPECT_EQ(failure(query(TAWS_OPTION_BOOL, "shelves", nullptr, "x", 0)),
            "option 'shelves': record 0: field 'x' is a real option, asked for as bool");
  EXPECT_EQ(failure(query(TAWS_OPTION_REAL, "radius", nullptr, "x", 0)),
            "option 'radius' is a real option, not records (asked for field 'x')");
  // Without an error handle the status alone tells.
  auto q = query(TAWS_OPTION_INT, "radius", nullptr);
  EXPECT_EQ(PluginHost::api()->option_get(o.handle(), &q), TAWS_STATUS_INVALID_ARGUMENT);
}

// ------------------------------------------------------- option messages --

TEST(OptionMessages, RaggedNestedListsAreRefusedNotFlattened) {
  EXPECT_EQ(error_of([] { parse("{points: [[1, 2], [1]]}"); }),
            "test.yaml: plugin 'crowd': option 'points': a ragged nested list: element [1] is a list of 1, element "
            "[0] is a list of 2 (every row must have the same length)");
  EXPECT_EQ(error_of([] { parse("{points: [1, [2, 3]]}"); }),
            "test.yaml: plugin 'crowd': option 'points': a ragged nested list: element [1] is a list of 2, element "
            "[0] is a number (every row must have the same length)");
  EXPECT_EQ(error_of([] { parse("{points: [[[1, 2], [3, 4]], [[5, 6], [7]]]}"); }),
            "test.yaml: plugin 'crowd': option 'points': a ragged nested list: element [1][1] is a list of 1, "
            "element [1][0] is a list of 2 (every row must have the same length)");
  const PluginOptions o = parse("{points: [[1, 2], [3, 4], [5, 6]]}");
  EXPECT_EQ(std::get<std::vector<double>>(o.find("points")->scalar), (std::vector<double>{1, 2, 3, 4, 5, 6}));
}

TEST(OptionMessages, TheTextDescriptionShowsRecordFieldBounds) {
  EXPECT_EQ(describe_option(kOptions[2]),
            "shelves (records, default []): records — fields: name (string, required), x (real, required, range "
            "[-10, 10])");
}

}  // namespace
}  // namespace taws
