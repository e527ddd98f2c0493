// The conformance suite every plugin passes (after OMPL's PlannerTest.h):
// contract checks that hold for any activity, preference or collision
// plugin, whatever it computes. Each plugin is loaded from its shared module
// through the host, as a scenario loads it, with representative options.
//
// To cover a new plugin, add one entry to kCases below: its kind, library,
// template and options (YAML). The files it reads live in the scene folder
// (see ConformanceScene).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <set>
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

namespace fs = std::filesystem;

// ---------------------------------------------------------------- cases --

struct PluginCase {
  std::string label;  // the test's name suffix
  PluginKind kind;
  fs::path library;
  std::string name;     // template / back end
  std::string options;  // YAML, relative files against the scene folder
};

fs::path builtin(const std::string& module) {
  return fs::path(TAWS_BINARY_DIR) / "plugins" / ("taws_" + module + ".so");
}

const std::vector<PluginCase> kCases = {
    {"ring_reference", PluginKind::activity, builtin("ring"), "ring",
     "{instances: [{name: a, x: 3, y: 3, radius: 1.3, std_dev: 0.3},"
     " {name: b, x: 7, y: 6.5, radius: 0.8, std_dev: 0.2, duration: 2}]}"},
    {"ring_gaussian_blind", PluginKind::activity, builtin("ring"), "ring",
     "{instances: [{name: a, x: 5, y: 5, radius: 2, std_dev: 0.5}], profile: gaussian,"
     " line_of_sight: false, activity_prefix: ''}"},
    {"sector", PluginKind::activity, builtin("ring"), "sector",
     "{instances: [{name: s, x: 5, y: 5, radius: 1.5, std_dev: 0.3, angle: 3.0, arclen: 2.0},"
     " {name: t, x: 2, y: 8, angle: -1}], profile: gaussian}"},
    {"zone", PluginKind::preference, builtin("zone"), "zone",
     "{hard_regions: [{name: door, x: 6.1, y: 5, radius: 0.6, std_dev: 0.1}],"
     " soft_regions: [{name: hall, x: 3, y: 7, radius: 1.5, std_dev: 0.4}],"
     " regions: [{name: disc, kind: hard, x: 8, y: 2, radius: 0.7},"
     "  {name: ring, kind: soft, shape: ring, x: 2, y: 2, inner: 0.5, outer: 1.5, profile: smooth,"
     "   std_dev: 0.3, epsilon: 0.4},"
     "  {name: poly, kind: soft, shape: polygon, points: [[4, 1], [7, 1.5], [6, 3.5], [4.5, 3]],"
     "   epsilon: 0.25}]}"},
    {"grid_activity", PluginKind::activity, builtin("grid_layer"), "grid_activity",
     "{map: layer.yaml, name: dock, duration: 4, invert: true, unknown: 0.3}"},
    {"grid_preference_cost", PluginKind::preference, builtin("grid_layer"), "grid_preference",
     "{map: layer.yaml, kind: soft, mode: cost, floor: 0.2, unknown: 0.5}"},
    {"grid_preference_hard", PluginKind::preference, builtin("grid_layer"), "grid_preference",
     "{map: layer.yaml, kind: hard, mode: threshold, threshold: 0.6, unknown: 0, outside: 1}"},
    {"rcll_machine", PluginKind::activity, builtin("rcll_machine"), "rcll_machine",
     "{machines: [{name: M1, x: 2.5, y: 5}, {name: M2, x: 8, y: 7, yaw: 1.5707963267948966},"
     " {name: M3, x: 4, y: 2, input: -y, type: CS}], reach: 0.8}"},
    {"planar_arm", PluginKind::collision, builtin("planar_arm"), "planar_arm",
     "{links: 4, link_lengths: [0.5, 0.4, 0.3, 0.2], resolution: 0.05,"
     " obstacles: [{x: 0.8, y: 0.5, radius: 0.3}, {x: -0.6, y: -0.6, radius: 0.4},"
     "  {x: 0.1, y: -1.1, radius: 0.2}]}"},
    {"planar_arm_limits", PluginKind::collision, builtin("planar_arm"), "planar_arm",
     "{links: 3, joint_limits: [[-1, 1], [-2, 0.5], [0, 3]], self_collision: false,"
     " obstacles: [{x: 1.0, y: 1.0, radius: 0.5}]}"},
    // The SDK example (sdk/examples/quiet_zone), built in-tree as well.
    {"example_quiet_zone", PluginKind::preference, fs::path(TAWS_EXAMPLE_PLUGIN), "quiet_zone",
     "{epsilon: 0.3, zones: [{name: nursery, x: 2, y: 3.5, radius: 1.2},"
     " {name: lab, x: 7, y: 7, radius: 2}]}"},
    // A plugin whose functions are host-evaluated primitives only (no evaluate).
    {"shape_preferences", PluginKind::preference, fs::path(TAWS_SHAPES_PLUGIN), "shape_preferences",
     "{shapes: [{name: door, kind: hard, shape: disc, x: 6.1, y: 5, radius: 0.6, inside: 0, outside: 1},"
     " {name: hall, shape: annulus, x: 3, y: 7, inner: 0.5, outer: 1.5, profile: normal_dip, mean: 1,"
     "  std_dev: 0.4, outside: 1, open: true},"
     " {name: poly, shape: polygon, points: [[4, 1], [7, 1.5], [6, 3.5], [4.5, 3]], profile: smooth,"
     "  epsilon: 0.3, std_dev: 0.5},"
     " {name: fan, shape: sector, x: 8, y: 5, inner: 0.2, outer: 2, angle: 3, arclen: 1.5,"
     "  profile: epsilon, epsilon: 0.4, sight: true}]}"},
    {"shape_activities", PluginKind::activity, fs::path(TAWS_SHAPES_PLUGIN), "shape_activities",
     "{shapes: [{name: look, shape: annulus, x: 7, y: 5, inner: 0.5, outer: 2.5, profile: gaussian,"
     "  mean: 1.5, std_dev: 0.5, sight: true},"
     " {name: reach, shape: disc, x: 2, y: 2, radius: 1.5, clip_radius: 1, clip_x: 2.8, clip_y: 2}]}"},
};

std::vector<PluginCase> cases_of(std::initializer_list<PluginKind> kinds) {
  std::vector<PluginCase> out;
  for (const PluginCase& c : kCases)
    if (std::find(kinds.begin(), kinds.end(), c.kind) != kinds.end()) out.push_back(c);
  return out;
}
// Test names and messages show the case's label, not its bytes.
void PrintTo(const PluginCase& c, std::ostream* os) {
  *os << c.label;
}
std::string case_name(const ::testing::TestParamInfo<PluginCase>& info) {
  return info.param.label;
}

// ---------------------------------------------------------------- scene --

// 10 m x 10 m at 5 cm, with a wall at x in [6.0, 6.2), y in [2, 8) that
// blocks some lines of sight, and the files the cases read.
constexpr std::uint32_t kMapCells = 200;
constexpr double kMapResolution = 0.05;
constexpr double kMapSize = kMapCells * kMapResolution;
const std::vector<test::CellRect> kWalls = {{120, 40, 124, 160}};
// The layer image: 20 x 20 pixels of 0.5 m over the map, raw values with
// some unknown (255) pixels.
constexpr std::uint32_t kLayerPixels = 20;
constexpr std::uint8_t kUnknownPixel = 255;

struct ConformanceScene {
  ConformanceScene()
      : checker(test::make_grid(kMapCells, kMapCells, kMapResolution, kWalls)), host(&checker, dir.path()) {
    std::vector<std::uint8_t> pixels;
    for (std::uint32_t y = 0; y < kLayerPixels; ++y)
      for (std::uint32_t x = 0; x < kLayerPixels; ++x)
        pixels.push_back((x * 7 + y * 3) % 17 == 0 ? kUnknownPixel : std::uint8_t((x * 5 + y * 3) % 101));
    test::write_pgm(dir / "layer.pgm", kLayerPixels, kLayerPixels, pixels);
    test::write_text(dir / "layer.yaml",
                     "image: layer.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nmode: raw\nnegate: 0\n"
                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  }
  test::TempDir dir;
  GridCollisionChecker checker;
  PluginHost host;
};

ConformanceScene& scene() {
  static ConformanceScene s;
  return s;
}

PluginRegistry& registry() {
  static PluginRegistry r(PluginSearchOptions{{}, false, false});
  return r;
}

PluginTemplateRef template_of(const PluginCase& c) {
  return registry().find(c.kind, c.name, c.library);
}

// Bit patterns, so that -0.0 != 0.0 and NaN == NaN of the same payload.
std::vector<std::uint32_t> bits(const std::vector<float>& v) {
  std::vector<std::uint32_t> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [](float f) { return std::bit_cast<std::uint32_t>(f); });
  return out;
}

// ------------------------------------------------- activity / preference --

// Points over the map and a little beyond it: a 0.25 m lattice (hitting cell
// corners and edges exactly) and random points.
constexpr double kLattice = 0.25;
constexpr double kMargin = 0.5;
constexpr std::size_t kRandomPoints = 500;
constexpr std::size_t kThreads = 4;
constexpr int kRepeats = 5;

std::vector<double> test_points() {
  std::vector<double> p;
  for (double x = -kMargin; x <= kMapSize + kMargin; x += kLattice)
    for (double y = -kMargin; y <= kMapSize + kMargin; y += kLattice) p.insert(p.end(), {x, y});
  Rng rng(7);
  for (std::size_t i = 0; i < kRandomPoints; ++i)
    p.insert(p.end(), {rng.uniform(-kMargin, kMapSize + kMargin), rng.uniform(-kMargin, kMapSize + kMargin)});
  return p;
}

class ScoringConformance : public ::testing::TestWithParam<PluginCase> {
 protected:
  static constexpr std::size_t kDim = 2;

  void SetUp() override { plugin_ = make(); }

  std::unique_ptr<ScoringPlugin> make() const {
    const PluginCase& c = GetParam();
    const Value options = test::yaml_value(c.options);
    if (c.kind == PluginKind::activity)
      return std::make_unique<ActivityPlugin>(template_of(c), c.label, options, scene().host, "conformance");
    return std::make_unique<PreferencePlugin>(template_of(c), c.label, options, scene().host, "conformance");
  }

  // All functions at `configs`: out[j * n + i].
  static std::vector<float> evaluate_all(const ScoringPlugin& p, const std::vector<double>& configs) {
    const std::size_t n = configs.size() / kDim, f = p.function_count();
    std::vector<float> out(f * n);
    p.evaluate(configs, kDim, 0, f, out.data(), n);
    return out;
  }

  std::unique_ptr<ScoringPlugin> plugin_;
  const std::vector<double> points_ = test_points();
};

TEST_P(ScoringConformance, HasFunctionsWithIdsAndNames) {
  ASSERT_GT(plugin_->function_count(), 0u);
  std::set<std::string> ids;
  if (const auto* a = dynamic_cast<const ActivityPlugin*>(plugin_.get())) {
    for (const ActivityInstance& i : a->activities()) {
      EXPECT_FALSE(i.name.empty());
      EXPECT_TRUE(std::isfinite(i.duration) && i.duration >= 0) << i.id;
      EXPECT_TRUE(i.anchor.empty() || i.anchor.size() == kDim) << i.id;
      ids.insert(i.id);
    }
  } else {
    for (const PreferenceInstance& i : static_cast<const PreferencePlugin&>(*plugin_).preferences()) {
      EXPECT_FALSE(i.name.empty());
      ids.insert(i.id);
    }
  }
  EXPECT_EQ(ids.size(), plugin_->function_count());
}

TEST_P(ScoringConformance, BatchEqualsOneAtATimeBitForBit) {
  const std::size_t n = points_.size() / kDim, f = plugin_->function_count();
  const std::vector<float> batch = evaluate_all(*plugin_, points_);
  std::vector<float> single(f * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double> one(points_.begin() + std::ptrdiff_t(i * kDim),
                                  points_.begin() + std::ptrdiff_t((i + 1) * kDim));
    for (std::size_t j = 0; j < f; ++j) plugin_->evaluate(one, kDim, j, 1, &single[j * n + i], 1);
  }
  EXPECT_EQ(bits(batch), bits(single));

  // A sub-range of functions into rows with padding (out_stride > count).
  if (f > 1) {
    const std::size_t stride = n + 3;
    std::vector<float> rows((f - 1) * stride, -7.0f);
    plugin_->evaluate(points_, kDim, 1, f - 1, rows.data(), stride);
    for (std::size_t j = 1; j < f; ++j) {
      const std::vector<float> row(rows.begin() + std::ptrdiff_t((j - 1) * stride),
                                   rows.begin() + std::ptrdiff_t((j - 1) * stride + n));
      const std::vector<float> want(batch.begin() + std::ptrdiff_t(j * n), batch.begin() + std::ptrdiff_t((j + 1) * n));
      EXPECT_EQ(bits(row), bits(want)) << "function " << j;
      for (std::size_t pad = n; pad < stride; ++pad)
        EXPECT_EQ(rows[(j - 1) * stride + pad], -7.0f) << "wrote past its row";
    }
  }
}

TEST_P(ScoringConformance, ValuesAreInRangeAndInformative) {
  const std::size_t n = points_.size() / kDim, f = plugin_->function_count();
  const std::vector<float> v = evaluate_all(*plugin_, points_);
  const bool activity = GetParam().kind == PluginKind::activity;
  std::set<float> distinct;
  for (std::size_t j = 0; j < f; ++j) {
    bool hard = false;
    if (!activity) hard = static_cast<const PreferencePlugin&>(*plugin_).preferences()[j].hard;
    for (std::size_t i = 0; i < n; ++i) {
      const float x = v[j * n + i];
      distinct.insert(x);
      if (hard) {
        ASSERT_TRUE(x == 0.0f || x == 1.0f) << "hard preference " << j << " gave " << x;
      } else {
        // Activities are probabilities; soft preferences f in [0, 1] (1 neutral).
        ASSERT_TRUE(x >= 0.0f && x <= 1.0f) << "function " << j << " gave " << x;
      }
    }
  }
  // The representative options must exercise the plugin, not only its default value.
  EXPECT_GT(distinct.size(), 1u) << "every value is the same: pick options whose functions vary over the map";
}

TEST_P(ScoringConformance, ConcurrentEvaluationEqualsSerial) {
  // Each thread its own chunk of the points, evaluated repeatedly.
  const std::size_t n = points_.size() / kDim, chunk = n / kThreads;
  std::vector<std::vector<double>> chunks(kThreads);
  std::vector<std::vector<float>> serial(kThreads), parallel(kThreads);
  for (std::size_t t = 0; t < kThreads; ++t) {
    chunks[t].assign(points_.begin() + std::ptrdiff_t(t * chunk * kDim),
                     points_.begin() + std::ptrdiff_t((t + 1) * chunk * kDim));
    serial[t] = evaluate_all(*plugin_, chunks[t]);
  }
  std::vector<std::thread> threads;
  std::vector<int> mismatches(kThreads, 0);
  for (std::size_t t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int r = 0; r < kRepeats; ++r) {
        parallel[t] = evaluate_all(*plugin_, chunks[t]);
        if (bits(parallel[t]) != bits(serial[t])) ++mismatches[t];
      }
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

TEST_P(ScoringConformance, DeterministicAcrossCallsAndInstances) {
  const std::vector<float> first = evaluate_all(*plugin_, points_);
  EXPECT_EQ(bits(evaluate_all(*plugin_, points_)), bits(first));
  const auto again = make();
  ASSERT_EQ(again->function_count(), plugin_->function_count());
  EXPECT_EQ(bits(evaluate_all(*again, points_)), bits(first));
}

// The host's evaluation of declared primitives and the plugin's own evaluate
// give the same values bit for bit (plugin.h: the host may use either).
TEST_P(ScoringConformance, DeclaredPrimitivesEqualEvaluateBitForBit) {
  if (!plugin_->primitives() || !plugin_->has_evaluate_callback()) {
    GTEST_SKIP() << "declares no primitives, or has no evaluate of its own";
  }
  const std::size_t n = points_.size() / kDim, f = plugin_->function_count();
  const std::vector<float> host = evaluate_all(*plugin_, points_);
  std::vector<float> own(f * n);
  plugin_->evaluate_callback(points_, kDim, 0, f, own.data(), n);
  EXPECT_EQ(bits(host), bits(own));
}

INSTANTIATE_TEST_SUITE_P(Plugins, ScoringConformance,
                         ::testing::ValuesIn(cases_of({PluginKind::activity, PluginKind::preference})), case_name);

// ------------------------------------------------------------- collision --

constexpr std::size_t kConfigs = 1200;  // > the host's parallel grain (256)
constexpr double kOutside = 0.1;        // share of configurations drawn beyond the bounds

class CollisionConformance : public ::testing::TestWithParam<PluginCase> {
 protected:
  void SetUp() override {
    const PluginCase& c = GetParam();
    checker_ = std::make_unique<PluginCollisionChecker>(template_of(c), c.label, test::yaml_value(c.options),
                                                        scene().dir.path(), "conformance");
    dim_ = checker_->dimension();
    Rng rng(11);
    from_ = draw(rng);
    // Half the motions short (mostly valid), half long (often not).
    to_ = from_;
    for (std::size_t i = 0; i < kConfigs; ++i)
      for (std::size_t d = 0; d < dim_; ++d) {
        const double span = checker_->bounds().upper[d] - checker_->bounds().lower[d];
        const double step = i % 2 ? rng.uniform(-0.05, 0.05) * span : rng.uniform(-0.5, 0.5) * span;
        to_[i * dim_ + d] = from_[i * dim_ + d] + step;
      }
  }

  std::vector<double> draw(Rng& rng) const {
    const Bounds& b = checker_->bounds();
    std::vector<double> q(kConfigs * dim_);
    for (std::size_t i = 0; i < kConfigs; ++i) {
      const bool outside = rng.uniform() < kOutside;
      for (std::size_t d = 0; d < dim_; ++d) {
        const double span = b.upper[d] - b.lower[d];
        q[i * dim_ + d] =
            outside ? rng.uniform(b.lower[d] - span, b.upper[d] + span) : rng.uniform(b.lower[d], b.upper[d]);
      }
    }
    return q;
  }

  std::vector<std::uint8_t> points(const std::vector<double>& q) const {
    std::vector<std::uint8_t> v(q.size() / dim_);
    checker_->check_points(q, v);
    return v;
  }
  std::vector<std::uint8_t> motions(const std::vector<double>& a, const std::vector<double>& b) const {
    std::vector<std::uint8_t> v(a.size() / dim_);
    checker_->check_motions(a, b, v);
    return v;
  }
  std::vector<double> config(const std::vector<double>& q, std::size_t i) const {
    return {q.begin() + std::ptrdiff_t(i * dim_), q.begin() + std::ptrdiff_t((i + 1) * dim_)};
  }

  std::unique_ptr<PluginCollisionChecker> checker_;
  std::size_t dim_ = 0;
  std::vector<double> from_, to_;
};

TEST_P(CollisionConformance, BoundsAreAFiniteBox) {
  const Bounds& b = checker_->bounds();
  ASSERT_GT(dim_, 0u);
  ASSERT_EQ(b.upper.size(), dim_);
  for (std::size_t d = 0; d < dim_; ++d) {
    EXPECT_TRUE(std::isfinite(b.lower[d]) && std::isfinite(b.upper[d])) << "axis " << d;
    EXPECT_LT(b.lower[d], b.upper[d]) << "axis " << d;
  }
  EXPECT_FALSE(checker_->describe().empty());
}

TEST_P(CollisionConformance, PointBatchEqualsSingleAndIsZeroOrOne) {
  const std::vector<std::uint8_t> batch = points(from_);
  std::size_t valid = 0;
  for (std::size_t i = 0; i < kConfigs; ++i) {
    ASSERT_LE(batch[i], 1u);
    valid += batch[i];
    EXPECT_EQ(points(config(from_, i))[0], batch[i]) << "configuration " << i;
  }
  // Representative options give a scene with both valid and invalid configurations.
  EXPECT_GT(valid, 0u);
  EXPECT_LT(valid, kConfigs);
}

TEST_P(CollisionConformance, MotionBatchEqualsSingleAndIsZeroOrOne) {
  const std::vector<std::uint8_t> batch = motions(from_, to_);
  for (std::size_t i = 0; i < kConfigs; ++i) {
    ASSERT_LE(batch[i], 1u);
    EXPECT_EQ(motions(config(from_, i), config(to_, i))[0], batch[i]) << "motion " << i;
  }
}

TEST_P(CollisionConformance, MotionsIncludeTheirEndpoints) {
  const std::vector<std::uint8_t> m = motions(from_, to_), a = points(from_), b = points(to_);
  for (std::size_t i = 0; i < kConfigs; ++i) {
    if (m[i]) {
      EXPECT_TRUE(a[i] && b[i]) << "motion " << i << " valid with an invalid endpoint";
    }
  }
  // A motion that stays put is exactly as valid as its configuration.
  EXPECT_EQ(motions(from_, from_), a);
}

TEST_P(CollisionConformance, ConcurrentAndRepeatedChecksAgree) {
  const std::vector<std::uint8_t> p = points(from_), m = motions(from_, to_);
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int r = 0; r < kRepeats; ++r) {
        if (points(from_) != p || motions(from_, to_) != m) ++mismatches[t];
      }
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t t = 0; t < kThreads; ++t) EXPECT_EQ(mismatches[t], 0) << "thread " << t;
}

TEST_P(CollisionConformance, DistanceIsAMetricOnSamples) {
  for (std::size_t i = 0; i < kConfigs; i += 7) {
    const double* a = &from_[i * dim_];
    const double* b = &to_[i * dim_];
    const double ab = checker_->distance(a, b);
    EXPECT_TRUE(std::isfinite(ab) && ab >= 0.0) << ab;
    EXPECT_EQ(checker_->distance(a, a), 0.0);
    EXPECT_DOUBLE_EQ(ab, checker_->distance(b, a));
  }
}

TEST_P(CollisionConformance, BatchedMotionCostsEqualSingleDistances) {
  std::vector<std::uint8_t> valid(kConfigs);
  for (std::size_t i = 0; i < kConfigs; ++i) valid[i] = i % 3 != 0;
  std::vector<float> cost(kConfigs, -1.0f);
  checker_->motion_costs(from_, to_, valid, cost);
  for (std::size_t i = 0; i < kConfigs; ++i) {
    const float want = valid[i] ? static_cast<float>(checker_->distance(&from_[i * dim_], &to_[i * dim_])) : -1.0f;
    ASSERT_EQ(cost[i], want) << "motion " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Plugins, CollisionConformance, ::testing::ValuesIn(cases_of({PluginKind::collision})),
                         case_name);

// ---------------------------------------------------------- declarations --

// One option declaration as the host sees a record field, to validate the field's default.
taws_option_decl as_option(const taws_field_decl& f) {
  return {sizeof(taws_option_decl),
          f.name,
          f.type,
          f.default_value,
          f.min_value,
          f.max_value,
          nullptr,
          f.help,
          nullptr,
          0,
          nullptr};
}

bool numeric(taws_option_type t) {
  return t == TAWS_OPTION_INT || t == TAWS_OPTION_REAL || t == TAWS_OPTION_REAL_LIST || t == TAWS_OPTION_RECORDS;
}

// Help text, a default that the host accepts, and real bounds (never the
// host's (0, 0) = unbounded) for numbers, lists and record sets.
void expect_sensible(const char* name, taws_option_type type, const char* default_value, double lo, double hi,
                     const char* help, const taws_option_decl& as_decl) {
  SCOPED_TRACE(std::string("option or field '") + (name ? name : "(null)") + "'");
  ASSERT_NE(name, nullptr);
  EXPECT_NE(*name, '\0');
  ASSERT_NE(help, nullptr);
  EXPECT_GE(std::string(help).size(), 8u) << "help text too short to help";
  if (numeric(type)) {
    EXPECT_TRUE(std::isfinite(lo) && std::isfinite(hi));
    EXPECT_LT(lo, hi) << "unbounded or empty range";
  }
  if (default_value) {
    EXPECT_NO_THROW(PluginOptions::parse(&as_decl, 1, Value(), "conformance", "default", scene().dir.path()))
        << "the default '" << default_value << "' does not validate";
  }
  EXPECT_FALSE(describe_option(as_decl).empty());
}

class DeclarationConformance : public ::testing::TestWithParam<PluginCase> {};

TEST_P(DeclarationConformance, EveryOptionHasHelpADefaultThatValidatesAndBounds) {
  const PluginTemplateRef ref = template_of(GetParam());
  EXPECT_EQ(ref.name(), GetParam().name);
  EXPECT_FALSE(ref.description().empty());
  EXPECT_FALSE(ref.library->name().empty());
  EXPECT_FALSE(ref.library->version().empty());
  std::set<std::string> names;
  for (std::uint32_t i = 0; i < ref.option_count(); ++i) {
    const taws_option_decl& d = ref.options()[i];
    EXPECT_EQ(d.struct_size, sizeof(taws_option_decl));
    expect_sensible(d.name, d.type, d.default_value, d.min_value, d.max_value, d.help, d);
    if (d.name) {
      EXPECT_TRUE(names.insert(d.name).second) << "two options named " << d.name;
    }
    if (d.choices && d.default_value) {
      // The default is one of the choices (the host accepts it, above).
      EXPECT_NE(std::string(d.choices).find(YAML::Load(d.default_value).as<std::string>()), std::string::npos);
    }
    if (d.type != TAWS_OPTION_RECORDS) {
      EXPECT_EQ(d.field_count, 0u) << d.name;
      continue;
    }
    ASSERT_GT(d.field_count, 0u) << d.name << ": records without fields";
    ASSERT_NE(d.fields, nullptr);
    std::set<std::string> fields;
    for (std::uint32_t f = 0; f < d.field_count; ++f) {
      const taws_field_decl& fd = d.fields[f];
      EXPECT_EQ(fd.struct_size, sizeof(taws_field_decl));
      EXPECT_NE(fd.type, TAWS_OPTION_RECORDS);
      EXPECT_NE(fd.type, TAWS_OPTION_PATH);
      expect_sensible(fd.name, fd.type, fd.default_value, fd.min_value, fd.max_value, fd.help, as_option(fd));
      if (fd.name) {
        EXPECT_TRUE(fields.insert(fd.name).second) << "two fields named " << fd.name;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Plugins, DeclarationConformance, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace taws
