// Host-evaluated score primitives (plugin.h, taws_score_primitives): a
// third-party-style plugin that only declares them (tests/plugins/shapes) is
// scored by the host's batched path and equals a brute-force evaluation of
// plugin.h's rules; the built-in ring, sector and zone declarations equal the
// plugins' own evaluate bit for bit on random configurations; malformed
// declarations are refused at load; plugins built against the frozen
// version-1 header (tests/plugins/abi_v1) load and work unchanged. Also the
// loader's one-library-at-a-time lookup and the batched distances callback.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

#include "plugins/PluginWatchdog.h"
#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/collision/GridTraversal.h"
#include "taws/core/Error.h"
#include "taws/core/Random.h"
#include "taws/plugins/PluginHost.h"
#include "taws/plugins/PluginLoader.h"
#include "taws/plugins/RoadmapScores.h"
#include "taws/plugins/ScorePrimitives.h"
#include "taws/roadmap/Roadmap.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace taws {
namespace {

namespace fs = std::filesystem;

fs::path builtin(const std::string& module) {
  return fs::path(TAWS_BINARY_DIR) / "plugins" / ("taws_" + module + ".so");
}
const fs::path kShapes = TAWS_SHAPES_PLUGIN;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

std::vector<std::uint32_t> bits(const std::vector<float>& v) {
  std::vector<std::uint32_t> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = std::bit_cast<std::uint32_t>(v[i]);
  return out;
}

// 10 m x 10 m at 5 cm with walls that block some lines of sight, origin rotated
// a little so that every step of the world-to-grid map matters.
constexpr std::uint32_t kCells = 200;
constexpr double kResolution = 0.05;
const std::vector<test::CellRect> kWalls = {{120, 40, 124, 160}, {20, 100, 90, 103}, {60, 20, 66, 26}};

struct Scene {
  Scene()
      : checker(test::make_grid(kCells, kCells, kResolution, kWalls, {0.0, 0.0, 0.0})), host(&checker, dir.path()) {}
  test::TempDir dir;
  GridCollisionChecker checker;
  PluginHost host;
};

Scene& scene() {
  static Scene s;
  return s;
}

PluginRegistry& registry() {
  static PluginRegistry r(PluginSearchOptions{{}, false, false});
  return r;
}

std::unique_ptr<ScoringPlugin> make(PluginKind kind, const fs::path& library, const std::string& name,
                                    const std::string& yaml, const std::string& instance = "test",
                                    const PluginHost& host = scene().host) {
  const PluginTemplateRef ref = registry().find(kind, name, library);
  if (kind == PluginKind::activity) {
    return std::make_unique<ActivityPlugin>(ref, instance, test::yaml_value(yaml), host, "test.yaml");
  }
  return std::make_unique<PreferencePlugin>(ref, instance, test::yaml_value(yaml), host, "test.yaml");
}

// Random configurations over the map and a little beyond, some on the 5 cm
// lattice (cell corners) and some exactly at given centres.
std::vector<double> random_configs(Rng& rng, std::size_t n, const std::vector<std::array<double, 2>>& centres) {
  std::vector<double> c;
  for (std::size_t i = 0; i < n; ++i) {
    double x = rng.uniform(-0.5, 10.5), y = rng.uniform(-0.5, 10.5);
    if (i % 7 == 0) x = std::round(x / kResolution) * kResolution, y = std::round(y / kResolution) * kResolution;
    if (i % 11 == 0 && !centres.empty()) {
      const auto& q = centres[rng.below(centres.size())];
      const double r = rng.uniform(0.0, 2.5), a = rng.uniform(-std::numbers::pi, std::numbers::pi);
      x = q[0] + r * std::cos(a), y = q[1] + r * std::sin(a);
    }
    if (i % 97 == 0 && !centres.empty()) x = centres[i % centres.size()][0], y = centres[i % centres.size()][1];
    c.insert(c.end(), {x, y});
  }
  return c;
}

// All functions of `p` at `configs`, out[j * n + i]: through the host
// (ScoringPlugin::evaluate) or the plugin's own evaluate.
std::vector<float> host_values(const ScoringPlugin& p, const std::vector<double>& configs) {
  const std::size_t n = configs.size() / 2;
  std::vector<float> out(p.function_count() * n, -1.0f);
  p.evaluate(configs, 2, 0, p.function_count(), out.data(), n);
  return out;
}
std::vector<float> own_values(const ScoringPlugin& p, const std::vector<double>& configs) {
  const std::size_t n = configs.size() / 2;
  std::vector<float> out(p.function_count() * n, -1.0f);
  p.evaluate_callback(configs, 2, 0, p.function_count(), out.data(), n);
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// ------------------------------------------------ brute force of plugin.h --

// One record of the shapes plugin and plugin.h's rules for it, one
// configuration at a time, written out plainly.
struct Shape {
  std::string name;
  std::string kind = "soft";
  std::string shape = "disc";
  double x = 0, y = 0, radius = 1, inner = 0, outer = 1, angle = 0, arclen = 1;
  std::vector<double> points;
  bool open = false;
  double clip_radius = 0, clip_x = 0, clip_y = 0;
  std::string profile = "values";
  double inside = 1, outside = 0, epsilon = 0.1, mean = 1, std_dev = 0.3;
  bool sight = false;

  std::string yaml() const {
    std::string s = "{name: " + name + ", kind: " + kind + ", shape: " + shape + ", x: " + num(x) + ", y: " + num(y) +
                    ", radius: " + num(radius) + ", inner: " + num(inner) + ", outer: " + num(outer) +
                    ", angle: " + num(angle) + ", arclen: " + num(arclen) + ", open: " + (open ? "true" : "false") +
                    ", clip_radius: " + num(clip_radius) + ", clip_x: " + num(clip_x) + ", clip_y: " + num(clip_y) +
                    ", profile: " + profile + ", inside: " + num(inside) + ", outside: " + num(outside) +
                    ", epsilon: " + num(epsilon) + ", mean: " + num(mean) + ", std_dev: " + num(std_dev) +
                    ", sight: " + (sight ? "true" : "false") + ", points: [";
    for (std::size_t i = 0; i < points.size(); ++i) s += (i ? ", " : "") + num(points[i]);
    return s + "]}";
  }
};

double max2(double a, double b) {
  return a < b ? b : a;
}

struct Place {
  bool in;
  double s;  // distance to the region, 0 inside
};

Place round_place(double X, double Y, double cx, double cy, double inner, double outer, bool open) {
  const double dx = X - cx, dy = Y - cy, d2 = dx * dx + dy * dy, d = std::sqrt(d2);
  const double s = max2(max2(inner - d, d - outer), 0.0);
  if (open) return {(inner <= 0 || d2 > inner * inner) && d2 < outer * outer, s};
  return {!(s > 0), s};
}

Place polygon_place(double X, double Y, const std::vector<double>& v) {
  const std::size_t n = v.size() / 2;
  int crossings = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n; ++k) {
    const double x0 = v[2 * k], y0 = v[2 * k + 1], x1 = v[2 * ((k + 1) % n)], y1 = v[2 * ((k + 1) % n) + 1];
    const double ex = x1 - x0, ey = y1 - y0;
    if ((y0 > Y) != (y1 > Y) && X < x0 + (Y - y0) * (ey != 0 ? ex / ey : 0)) ++crossings;
    const double wx = X - x0, wy = Y - y0, l2 = ex * ex + ey * ey;
    double t = (wx * ex + wy * ey) * (l2 > 0 ? 1 / l2 : 0);
    t = t < 0 ? 0 : (1 < t ? 1 : t);
    const double qx = wx - t * ex, qy = wy - t * ey;
    best = std::min(best, qx * qx + qy * qy);
  }
  const bool in = crossings % 2 == 1;
  return {in, in ? 0.0 : std::sqrt(best)};
}

// The exact traversal over the occupied cells, without the host's shortcuts.
bool brute_sight(double X, double Y, double tx, double ty) {
  const OccupancyGrid& g = scene().checker.grid();
  double x0, y0, x1, y1;
  g.world_to_grid(X, Y, x0, y0);
  g.world_to_grid(tx, ty, x1, y1);
  return segment_clear({scene().host.sight_mask().data(), g.width(), g.height()}, x0, y0, x1, y1, true);
}

float brute_force(const Shape& s, double X, double Y, bool activity) {
  Place place{true, 0.0};
  if (s.shape == "disc") place = round_place(X, Y, s.x, s.y, 0.0, s.radius, s.open);
  if (s.shape == "annulus" || s.shape == "sector") place = round_place(X, Y, s.x, s.y, s.inner, s.outer, s.open);
  if (s.shape == "sector") {
    const double dx = X - s.x, dy = Y - s.y, d = std::sqrt(dx * dx + dy * dy);
    const double c = 0.5 * s.arclen >= std::numbers::pi ? -2.0 : std::cos(0.5 * s.arclen);
    place.in = place.in && dx * std::cos(s.angle) + dy * std::sin(s.angle) >= d * c;
  }
  if (s.shape == "polygon") place = polygon_place(X, Y, s.points);
  bool in = place.in;
  if (s.clip_radius > 0) in = in && round_place(X, Y, s.clip_x, s.clip_y, 0.0, s.clip_radius, false).in;
  const double dx = X - s.x, dy = Y - s.y, u = std::sqrt(dx * dx + dy * dy) - s.mean;
  const double k = -0.5 / (s.std_dev * s.std_dev);
  float v;
  if (s.profile == "default") {
    v = in ? 1.0f : 0.0f;
  } else if (s.profile == "epsilon") {
    v = in ? static_cast<float>(1.0 - s.epsilon) : 1.0f;
  } else if (s.profile == "gaussian") {
    v = in ? static_cast<float>(std::exp(k * u * u)) : static_cast<float>(s.outside);
  } else if (s.profile == "normal_dip") {
    const double p = 1.0 / (s.std_dev * std::sqrt(2.0 * std::numbers::pi));
    double f = 1.0 - p * std::exp(k * u * u);
    f = f < 0 ? 0 : (1 < f ? 1 : f);
    v = in ? static_cast<float>(f) : static_cast<float>(s.outside);
  } else if (s.profile == "smooth") {
    v = static_cast<float>(1.0 - s.epsilon * std::exp(k * place.s * place.s));
  } else {
    v = in ? static_cast<float>(s.inside) : static_cast<float>(s.outside);
  }
  const float blocked = activity ? 0.0f : 1.0f;
  if (s.sight && v != blocked && !brute_sight(X, Y, s.x, s.y)) v = blocked;
  return v;
}

// Random shapes of every kind; `activity` keeps values in [0, 1].
std::vector<Shape> random_shapes(Rng& rng, std::size_t count, bool activity) {
  const char* shapes[] = {"disc", "annulus", "sector", "polygon", "none"};
  const char* profiles[] = {"values", "epsilon", "gaussian", "normal_dip", "smooth", "default"};
  std::vector<Shape> out;
  for (std::size_t j = 0; j < count; ++j) {
    Shape s;
    s.name = "s" + std::to_string(j);
    s.kind = j % 3 == 0 ? "hard" : "soft";
    s.shape = shapes[j % 5];
    s.profile = profiles[(j / 5 + j) % 6];
    // Centres on cell corners for some: the lattice ties of the reference data.
    s.x = j % 4 == 0 ? 0.05 * double(20 + rng.below(160)) : rng.uniform(1.0, 9.0);
    s.y = j % 4 == 0 ? 0.05 * double(20 + rng.below(160)) : rng.uniform(1.0, 9.0);
    s.radius = rng.uniform(0.2, 2.0);
    s.inner = j % 6 == 1 ? -rng.uniform(0.0, 0.5) : rng.uniform(0.0, 1.0);
    s.outer = std::max(s.inner, 0.0) + rng.uniform(0.2, 2.0);
    s.angle = rng.uniform(-6.5, 6.5);
    s.arclen = j % 7 == 2 ? 6.5 : rng.uniform(0.2, 4.0);
    s.open = rng.below(2) == 1;
    if (s.shape == "polygon") {
      // A star-shaped polygon around (x, y), either orientation.
      const std::size_t n = 3 + rng.below(6);
      const double sign = rng.below(2) ? 1.0 : -1.0;
      for (std::size_t k = 0; k < n; ++k) {
        const double a = sign * 2.0 * std::numbers::pi * (double(k) + rng.uniform(0.0, 0.6)) / double(n);
        const double r = rng.uniform(0.4, 2.0);
        s.points.insert(s.points.end(), {s.x + r * std::cos(a), s.y + r * std::sin(a)});
      }
    }
    if (s.profile == "smooth" && s.shape == "sector") s.shape = "annulus";
    if (s.profile == "smooth" && s.shape == "none") s.shape = "disc";
    if (j % 5 == 3 && s.profile != "smooth") {
      s.clip_radius = rng.uniform(0.5, 2.0);
      s.clip_x = s.x + rng.uniform(-1.0, 1.0);
      s.clip_y = s.y + rng.uniform(-1.0, 1.0);
    }
    if ((s.profile == "gaussian" || s.profile == "normal_dip") && s.shape == "none") s.shape = "disc";
    s.inside = rng.uniform(0.0, 1.0);
    s.outside = rng.uniform(0.0, 1.0);
    s.epsilon = rng.uniform(0.0, 1.0);
    s.mean = rng.uniform(0.0, 2.0);
    s.std_dev = rng.uniform(0.05, 1.0);
    s.sight = j % 2 == 1;
    // A hard preference takes 0 or 1 only (plugin.h): the default or the values profile.
    if (!activity && s.kind == "hard") {
      s.profile = j % 2 ? "values" : "default";
      s.inside = 0.0;
      s.outside = 1.0;
    }
    out.push_back(s);
  }
  return out;
}

std::string shapes_yaml(const std::vector<Shape>& shapes) {
  std::string y = "{shapes: [";
  for (std::size_t j = 0; j < shapes.size(); ++j) y += (j ? ", " : "") + shapes[j].yaml();
  return y + "]}";
}

// ------------------------------------------------ the third-party plugin --

TEST(ScorePrimitives, AThirdPartyDeclarationEqualsBruteForceThroughTheHostsBatchedPath) {
  for (const bool activity : {false, true}) {
    SCOPED_TRACE(activity ? "activities" : "preferences");
    Rng rng(activity ? 31 : 29);
    const std::vector<Shape> shapes = random_shapes(rng, 60, activity);
    const auto plugin = make(activity ? PluginKind::activity : PluginKind::preference, kShapes,
                             activity ? "shape_activities" : "shape_preferences", shapes_yaml(shapes));
    ASSERT_NE(plugin->primitives(), nullptr);
    EXPECT_FALSE(plugin->has_evaluate_callback());
    std::vector<std::array<double, 2>> centres;
    for (const Shape& s : shapes) centres.push_back({s.x, s.y});
    const std::vector<double> configs = random_configs(rng, 5000, centres);
    const std::size_t n = configs.size() / 2;

    // Block by block as the engine scores a roadmap (RoadmapScores), and in one call.
    const Roadmap points(2, configs, {}, 0);
    std::vector<const ActivityPlugin*> a;
    std::vector<const PreferencePlugin*> p;
    if (activity)
      a.push_back(static_cast<const ActivityPlugin*>(plugin.get()));
    else
      p.push_back(static_cast<const PreferencePlugin*>(plugin.get()));
    const RoadmapScores scores = RoadmapScores::compute(points, a, p);
    const std::vector<float> whole = host_values(*plugin, configs);
    std::size_t distinct_inside = 0, blocked = 0;
    for (std::size_t j = 0; j < shapes.size(); ++j) {
      for (std::size_t i = 0; i < n; ++i) {
        const double X = configs[2 * i], Y = configs[2 * i + 1];
        const float want = brute_force(shapes[j], X, Y, activity);
        const float batched = activity ? scores.omega(j, NodeId(i)) : scores.preference(j, NodeId(i));
        ASSERT_EQ(std::bit_cast<std::uint32_t>(batched), std::bit_cast<std::uint32_t>(want))
            << shapes[j].yaml() << " at (" << num(X) << ", " << num(Y) << "): host " << batched << ", brute force "
            << want;
        ASSERT_EQ(std::bit_cast<std::uint32_t>(whole[j * n + i]), std::bit_cast<std::uint32_t>(want)) << j << " " << i;
        distinct_inside += want != (activity ? 0.0f : 1.0f);
        if (shapes[j].sight) {
          Shape blind = shapes[j];
          blind.sight = false;
          blocked += brute_force(blind, X, Y, activity) != want;
        }
      }
    }
    // The comparison means something only if the shapes hold many points and the walls block some.
    EXPECT_GT(distinct_inside, shapes.size() * n / 20);
    EXPECT_GT(blocked, 200u);
  }
}

TEST(ScorePrimitives, APluginWithoutEvaluateIsScoredOnlyByTheHost) {
  const auto plugin = make(PluginKind::preference, kShapes, "shape_preferences",
                           "{shapes: [{name: a, shape: disc, x: 2, y: 2, radius: 1, profile: epsilon, epsilon: 0.5}]}");
  const std::vector<double> at = {2.0, 2.0, 5.0, 5.0};
  std::vector<float> out(2);
  plugin->evaluate(at, 2, 0, 1, out.data(), 2);
  EXPECT_EQ(out[0], 0.5f);
  EXPECT_EQ(out[1], 1.0f);
  EXPECT_EQ(error_of([&] { plugin->evaluate_callback(at, 2, 0, 1, out.data(), 2); }),
            "preference plugin 'shape_preferences' (instance 'test', " + kShapes.string() +
                "): the template has no evaluate callback");
}

// ------------------------------------------------------ malformed tables --

struct Malformed {
  const char* fault;
  const char* message;  // after "score_primitives: "
};

const Malformed kMalformed[] = {
    {"nan_radius", "function 0 ('a'), primitive 0 (disc): field 'radius' must be a finite number > 0, got nan"},
    {"empty_polygon", "function 0 ('a'), primitive 0 (polygon): an empty polygon (no vertices)"},
    {"unknown_kind", "function 0 ('a'): primitive 0: unknown kind 99"},
    {"wrong_version", "version 2 is not supported (this taws reads version 1)"},
    {"function_count", "declares 2 functions, the instance has 1"},
    {"two_profiles", "function 0 ('a'), primitive 1 (values): a second profile (the first is primitive 0)"},
};

class MalformedDeclaration : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedDeclaration, IsRefusedAtLoadWithOneLineNamingPluginInstanceAndLibrary) {
  for (const bool activity : {false, true}) {
    const std::string templ = activity ? "shape_activities" : "shape_preferences";
    const std::string msg = error_of([&] {
      make(activity ? PluginKind::activity : PluginKind::preference, kShapes, templ,
           "{fault: " + std::string(GetParam().fault) + ", shapes: [{name: a, shape: disc, x: 1, y: 1}]}", "bad");
    });
    EXPECT_EQ(msg, std::string(activity ? "activity" : "preference") + " plugin '" + templ + "' (instance 'bad', " +
                       kShapes.string() + "): score_primitives: " + GetParam().message);
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(ScorePrimitives, MalformedDeclaration, ::testing::ValuesIn(kMalformed),
                         [](const ::testing::TestParamInfo<Malformed>& test) { return std::string(test.param.fault); });

TEST(ScorePrimitives, DeclaredValuesKeepToTheRangeOfThePreferenceKind) {
  // Soft: [0, 1]; hard: 0 or 1, so no profile but values.
  const std::string context =
      "preference plugin 'shape_preferences' (instance 'bad', " + kShapes.string() + "): score_primitives: ";
  EXPECT_EQ(error_of([&] {
              make(PluginKind::preference, kShapes, "shape_preferences",
                   "{fault: value_above_one, shapes: [{name: a, kind: soft, shape: disc, x: 1, y: 1}]}", "bad");
            }),
            context +
                "function 0 ('a'), primitive 1 (values): field 'inside' must be in [0, 1] (a soft preference) "
                "(the function's value), got 1.5");
  EXPECT_EQ(error_of([&] {
              make(PluginKind::preference, kShapes, "shape_preferences",
                   "{shapes: [{name: a, kind: hard, shape: disc, x: 1, y: 1, profile: values, inside: 0.5}]}", "bad");
            }),
            context +
                "function 0 ('a'), primitive 1 (values): field 'inside' must be 0 or 1 (a hard preference) "
                "(the function's value), got 0.5");
  EXPECT_EQ(error_of([&] {
              make(PluginKind::preference, kShapes, "shape_preferences",
                   "{shapes: [{name: a, kind: hard, shape: disc, x: 1, y: 1, profile: epsilon, epsilon: 0.5}]}", "bad");
            }),
            context +
                "function 0 ('a'), primitive 1 (epsilon): a hard preference takes 0 or 1 only: its profile can "
                "be VALUES alone");
  EXPECT_EQ(error_of([&] {
              make(PluginKind::preference, kShapes, "shape_preferences",
                   "{shapes: [{name: a, kind: hard, shape: disc, x: 1, y: 1, profile: values, inside: 0, outside: 1}]}",
                   "ok");
            }),
            "");
}

TEST(ScorePrimitives, AFailingDeclarationCallIsRefusedWithThePluginsMessage) {
  EXPECT_EQ(error_of([&] {
              make(PluginKind::preference, kShapes, "shape_preferences", "{fault: declare_fails, shapes: [{name: a}]}",
                   "bad");
            }),
            "preference plugin 'shape_preferences' (instance 'bad', " + kShapes.string() +
                "): score_primitives failed: the declaration is not ready (as asked)");
}

// A bare 2-D configuration space: no map, so no line-of-sight layer.
class OpenSpace final : public CollisionChecker {
 public:
  OpenSpace() { bounds_ = {{0.0, 0.0}, {10.0, 10.0}}; }
  std::size_t dimension() const override { return 2; }
  const Bounds& bounds() const override { return bounds_; }
  void check_points(std::span<const double>, std::span<std::uint8_t> valid) const override {
    std::fill(valid.begin(), valid.end(), std::uint8_t(1));
  }
  void check_motions(std::span<const double>, std::span<const double>, std::span<std::uint8_t> valid) const override {
    std::fill(valid.begin(), valid.end(), std::uint8_t(1));
  }
  std::string describe() const override { return "open space"; }

 private:
  Bounds bounds_;
};

TEST(ScorePrimitives, LineOfSightIsRefusedInASceneWithoutASightLayer) {
  const OpenSpace space;
  const PluginHost bare(&space, ".");
  EXPECT_EQ(error_of([&] {
              make(PluginKind::activity, kShapes, "shape_activities",
                   "{shapes: [{name: a, shape: disc, x: 1, y: 1, sight: true}]}", "blind", bare);
            }),
            "activity plugin 'shape_activities' (instance 'blind', " + kShapes.string() +
                "): score_primitives: function 0 ('a'), primitive 2 (line_of_sight): line of sight needs a 2-D map "
                "scene; this scene has no line-of-sight layer");
  // Without line of sight the same declaration works there.
  const auto ok = make(PluginKind::activity, kShapes, "shape_activities",
                       "{shapes: [{name: a, shape: disc, x: 1, y: 1}]}", "blind", bare);
  EXPECT_NE(ok->primitives(), nullptr);
}

// ---------------------------------------------------- ring, sector, zone --

TEST(ScorePrimitives, RingAndSectorAreOneLibraryWithBothTemplatesAndTheirOptions) {
  PluginRegistry r(PluginSearchOptions{{}, false, true});
  const PluginTemplateRef ring = r.find(PluginKind::activity, "ring");
  const PluginTemplateRef sector = r.find(PluginKind::activity, "sector");
  EXPECT_EQ(ring.library, sector.library);
  EXPECT_EQ(ring.library->name(), "taws-builtin-ring");
  EXPECT_EQ(ring.library->path().filename(), "taws_ring.so");
  // The sector keeps its own defaults (a smaller ring, angle 0.75, arclen 1.57).
  const auto field_default = [](const PluginTemplateRef& t, const std::string& field) {
    const taws_option_decl& instances = t.options()[0];
    for (std::uint32_t f = 0; f < instances.field_count; ++f)
      if (field == instances.fields[f].name) return std::string(instances.fields[f].default_value);
    return std::string("(none)");
  };
  EXPECT_EQ(field_default(sector, "radius"), "0.5");
  EXPECT_EQ(field_default(sector, "std_dev"), "0.15");
  EXPECT_EQ(field_default(sector, "angle"), "0.75");
  EXPECT_EQ(field_default(sector, "arclen"), "1.57");
  EXPECT_EQ(field_default(ring, "radius"), "1.3");
  EXPECT_EQ(field_default(ring, "angle"), "(none)");
}

// Random records of the built-in plugins, all profiles and options.
std::string random_rings(Rng& rng, std::size_t count, bool sectors, std::vector<std::array<double, 2>>& centres) {
  std::string y = "[";
  for (std::size_t j = 0; j < count; ++j) {
    const double x = j % 3 == 0 ? 0.05 * double(20 + rng.below(160)) : rng.uniform(0.5, 9.5);
    const double yy = j % 3 == 0 ? 0.05 * double(20 + rng.below(160)) : rng.uniform(0.5, 9.5);
    centres.push_back({x, yy});
    y += std::string(j ? ", " : "") + "{name: r" + std::to_string(j) + ", x: " + num(x) + ", y: " + num(yy) +
         ", radius: " + num(j % 5 == 0 ? rng.uniform(0.0, 0.4) : rng.uniform(0.3, 2.0)) +
         ", std_dev: " + num(rng.uniform(0.05, 0.5));
    if (sectors) {
      y += ", angle: " + num(rng.uniform(-6.28, 6.28)) +
           ", arclen: " + num(j % 6 == 0 ? 2.0 * std::numbers::pi : rng.uniform(0.1, 6.28));
    }
    y += "}";
  }
  return y + "]";
}

std::string random_zone(Rng& rng, std::size_t count, std::vector<std::array<double, 2>>& centres) {
  std::string hard = "[", soft = "[", regions = "[";
  for (std::size_t j = 0; j < count; ++j) {
    const double x = j % 3 == 0 ? 0.05 * double(20 + rng.below(160)) : rng.uniform(0.5, 9.5);
    const double y = j % 3 == 0 ? 0.05 * double(20 + rng.below(160)) : rng.uniform(0.5, 9.5);
    centres.push_back({x, y});
    const std::string c = "name: z" + std::to_string(j) + ", x: " + num(x) + ", y: " + num(y);
    const std::string robis =
        "{" + c + ", radius: " + num(rng.uniform(0.0, 1.5)) + ", std_dev: " + num(rng.uniform(0.05, 0.6)) + "}";
    const std::string kind = rng.below(2) ? "hard" : "soft";
    const std::string profile = kind == "hard" ? "epsilon" : (rng.below(2) ? "epsilon" : "smooth");
    const std::string soft_fields = ", profile: " + profile + ", epsilon: " + num(rng.uniform(0.0, 1.0)) +
                                    ", std_dev: " + num(rng.uniform(0.05, 1.0));
    switch (j % 6) {
      case 0:
        hard += (hard.size() > 1 ? ", " : "") + robis;
        break;
      case 1:
        soft += (soft.size() > 1 ? ", " : "") + robis;
        break;
      case 2:
        regions += (regions.size() > 1 ? ", " : "") + std::string("{") + c + ", kind: " + kind +
                   ", shape: disc, radius: " + num(rng.uniform(0.1, 1.5)) + soft_fields + "}";
        break;
      case 3: {
        const double inner = rng.uniform(0.0, 1.0);
        regions += (regions.size() > 1 ? ", " : "") + std::string("{") + c + ", kind: " + kind +
                   ", shape: ring, inner: " + num(inner) + ", outer: " + num(inner + rng.uniform(0.1, 1.5)) +
                   soft_fields + "}";
        break;
      }
      case 4: {
        std::string pts;
        const std::size_t n = 3 + rng.below(5);
        for (std::size_t k = 0; k < n; ++k) {
          const double a = 2.0 * std::numbers::pi * (double(k) + rng.uniform(0.0, 0.6)) / double(n);
          const double r = rng.uniform(0.3, 1.8);
          pts += (k ? ", " : "") + num(x + r * std::cos(a)) + ", " + num(y + r * std::sin(a));
        }
        regions += (regions.size() > 1 ? ", " : "") + std::string("{") + c + ", kind: " + kind +
                   ", shape: polygon, points: [" + pts + "]" + soft_fields + "}";
        break;
      }
      default:
        regions += (regions.size() > 1 ? ", " : "") + std::string("{") + c + ", kind: " + kind +
                   ", shape: disc, profile: reference, radius: " + num(rng.uniform(0.0, 1.5)) +
                   ", std_dev: " + num(rng.uniform(0.05, 0.6)) + "}";
        break;
    }
  }
  return "{hard_regions: " + hard + "], soft_regions: " + soft + "], regions: " + regions + "]}";
}

TEST(ScorePrimitives, TheBuiltInDeclarationsEqualThePluginsEvaluateBitForBitOnRandomConfigurations) {
  std::size_t fractional = 0, positive = 0, total = 0;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Rng rng(seed);
    for (const char* templ : {"ring", "sector"}) {
      for (const char* options :
           {"", "profile: gaussian, ", "line_of_sight: false, ", "profile: gaussian, line_of_sight: false, "}) {
        std::vector<std::array<double, 2>> centres;
        const std::string yaml = "{" + std::string(options) +
                                 "instances: " + random_rings(rng, 12, templ == std::string("sector"), centres) + "}";
        const auto plugin = make(PluginKind::activity, builtin("ring"), templ, yaml);
        ASSERT_NE(plugin->primitives(), nullptr) << templ << " " << options;
        const std::vector<double> configs = random_configs(rng, 4000, centres);
        const std::vector<float> host = host_values(*plugin, configs), own = own_values(*plugin, configs);
        ASSERT_EQ(bits(host), bits(own)) << templ << " " << yaml;
        for (float v : own) positive += v > 0.0f, fractional += v > 0.0f && v < 1.0f, ++total;
      }
    }
    std::vector<std::array<double, 2>> centres;
    const std::string yaml = random_zone(rng, 36, centres);
    const auto zone = make(PluginKind::preference, builtin("zone"), "zone", yaml);
    ASSERT_NE(zone->primitives(), nullptr);
    const std::vector<double> configs = random_configs(rng, 4000, centres);
    const std::vector<float> host = host_values(*zone, configs), own = own_values(*zone, configs);
    ASSERT_EQ(bits(host), bits(own)) << yaml;
    for (float v : own) fractional += v > 0.0f && v < 1.0f, ++total;
  }
  EXPECT_GT(positive, total / 50);
  EXPECT_GT(fractional, total / 50);
}

TEST(ScorePrimitives, ABlockOfConfigurationsAndASubRangeOfFunctionsAgreeWithTheWhole) {
  Rng rng(8);
  std::vector<std::array<double, 2>> centres;
  const auto sector =
      make(PluginKind::activity, builtin("ring"), "sector", "{instances: " + random_rings(rng, 9, true, centres) + "}");
  const std::vector<double> configs = random_configs(rng, 700, centres);
  const std::size_t n = configs.size() / 2, stride = n + 5;
  const std::vector<float> whole = host_values(*sector, configs);
  std::vector<float> part(4 * stride, -3.0f);
  sector->evaluate(configs, 2, 3, 4, part.data(), stride);
  for (std::size_t j = 0; j < 4; ++j) {
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(part[j * stride + i], whole[(3 + j) * n + i]) << j << " " << i;
    for (std::size_t i = n; i < stride; ++i) ASSERT_EQ(part[j * stride + i], -3.0f) << "wrote past its row";
  }
  EXPECT_NE(error_of([&] { sector->evaluate(configs, 2, 8, 2, part.data(), stride); }).find("functions 8 .. 10 of 9"),
            std::string::npos);
}

// ------------------------------------------------- the version-1 header --

TEST(ScorePrimitives, PluginsBuiltAgainstTheVersion1HeaderLoadAndEvaluateUnchanged) {
  const fs::path dir = TAWS_ABI_V1_PLUGIN_DIR;
  const auto disc = make(PluginKind::activity, dir / "abi_v1_activity.so", "v1_disc",
                         "{discs: [{name: near, x: 2, y: 2, radius: 1}, {name: far, x: 7, y: 7, radius: 0.5}]}");
  EXPECT_EQ(disc->primitives(), nullptr);
  ASSERT_EQ(disc->function_count(), 2u);
  EXPECT_EQ(static_cast<const ActivityPlugin&>(*disc).activities()[1].id, "far");
  EXPECT_EQ(static_cast<const ActivityPlugin&>(*disc).activities()[1].duration, 2.0);
  const std::vector<double> at = {2.0, 2.9, 7.0, 7.4, 5.0, 5.0};
  std::vector<float> out(6);
  disc->evaluate(at, 2, 0, 2, out.data(), 3);
  EXPECT_EQ(out, (std::vector<float>{1.0f, 0.25f, 0.25f, 0.25f, 1.0f, 0.25f}));

  const auto quiet = make(PluginKind::preference, dir / "abi_v1_quiet_zone.so", "quiet_zone",
                          "{epsilon: 0.3, zones: [{name: nursery, x: 2, y: 3.5, radius: 1.2}]}");
  EXPECT_EQ(quiet->primitives(), nullptr);
  std::vector<float> f(3);
  quiet->evaluate(at, 2, 0, 1, f.data(), 3);
  EXPECT_EQ(f, (std::vector<float>{static_cast<float>(1.0 - 0.3), 1.0f, 1.0f}));

  // And through the engine's roadmap scoring, beside a plugin that declares primitives.
  const auto zone = make(PluginKind::preference, builtin("zone"), "zone",
                         "{regions: [{name: hole, kind: hard, x: 7, y: 7, radius: 1}]}");
  const Roadmap points(2, at, {}, 0);
  const ActivityPlugin* a[] = {static_cast<const ActivityPlugin*>(disc.get())};
  const PreferencePlugin* p[] = {static_cast<const PreferencePlugin*>(quiet.get()),
                                 static_cast<const PreferencePlugin*>(zone.get())};
  const RoadmapScores scores = RoadmapScores::compute(points, a, p);
  EXPECT_EQ(scores.omega(0, 0), 1.0f);
  EXPECT_EQ(scores.omega(0, 1), 0.25f);
  EXPECT_EQ(scores.omega(1, 1), 1.0f);
  EXPECT_EQ(scores.preference(0, 0), static_cast<float>(1.0 - 0.3));
  EXPECT_FALSE(scores.may_dwell(1));
  EXPECT_TRUE(scores.may_dwell(0));
}

// ------------------------------------------------------------- the loader --

TEST(PluginRegistryFind, OpensLibrariesOneAtATimeAndStopsAtTheFirstThatProvidesTheName) {
  // The example first, then a folder of libraries that mostly fail to load.
  PluginRegistry r(PluginSearchOptions{{TAWS_EXAMPLE_PLUGIN, TAWS_BAD_PLUGIN_DIR}, false, false});
  const PluginTemplateRef ref = r.find(PluginKind::preference, "quiet_zone");
  EXPECT_EQ(ref.library->path(), fs::path(TAWS_EXAMPLE_PLUGIN));
  ASSERT_EQ(r.loaded().size(), 1u) << "opened libraries after the one that provides the name";
  // Found in the folder: the failing libraries before it are tried, none after it.
  PluginRegistry folder(PluginSearchOptions{{TAWS_BAD_PLUGIN_DIR, TAWS_EXAMPLE_PLUGIN}, false, false});
  EXPECT_EQ(folder.find(PluginKind::activity, "faulty_activity").library->name(), "taws-test-faulty");
  ASSERT_EQ(folder.loaded().size(), 1u);
  EXPECT_EQ(folder.loaded()[0]->name(), "taws-test-faulty");
  // An explicit library consults only that file.
  PluginRegistry explicit_file(PluginSearchOptions{{TAWS_BAD_PLUGIN_DIR}, false, false});
  explicit_file.find(PluginKind::preference, "quiet_zone", TAWS_EXAMPLE_PLUGIN);
  EXPECT_EQ(explicit_file.loaded().size(), 1u);
}

// ----------------------------------------------------------- distances --

std::unique_ptr<PluginCollisionChecker> metric_box(const std::string& name, const std::string& options,
                                                   const std::string& instance = "box") {
  return std::make_unique<PluginCollisionChecker>(registry().find(PluginKind::collision, name, kShapes), instance,
                                                  test::yaml_value(options), scene().dir.path(), "test.yaml");
}

TEST(PluginDistances, MotionCostsCallDistancesOnceForTheValidMotionsOfABatch) {
  const auto box = metric_box("metric_box", "{report_batch: true}");
  std::vector<double> from(2000), to(2000);
  std::vector<std::uint8_t> valid(1000);
  for (std::size_t i = 0; i < 1000; ++i) valid[i] = i % 10 < 7;
  std::vector<float> cost(1000);
  EXPECT_EQ(error_of([&] { box->motion_costs(from, to, valid, cost); }),
            "collision plugin 'metric_box' (instance 'box', " + kShapes.string() +
                "): distances failed: called with 700 motions");
}

TEST(PluginDistances, BatchedCostsEqualOneCallPerMotionAndRoadmapEdgesUseThem) {
  for (const char* name : {"metric_box", "metric_box_serial"}) {
    const auto box = metric_box(name, "{}");
    Rng rng(4);
    std::vector<double> from, to;
    for (int i = 0; i < 3000; ++i) {
      from.insert(from.end(), {rng.uniform(0, 10), rng.uniform(0, 10)});
      to.insert(to.end(), {rng.uniform(0, 10), rng.uniform(0, 10)});
    }
    std::vector<std::uint8_t> valid(3000, 1);
    valid[5] = 0;
    std::vector<float> cost(3000, -1.0f);
    box->motion_costs(from, to, valid, cost);
    for (std::size_t i = 0; i < 3000; ++i) {
      const float want = valid[i] ? static_cast<float>(box->distance(&from[2 * i], &to[2 * i])) : -1.0f;
      ASSERT_EQ(cost[i], want) << name << " motion " << i;
    }
    // A batch roadmap in parallel blocks (a serial plugin under its lock): every edge costs |dx| + 2 |dy|.
    BatchParams p;
    p.nodes = 800;
    const double start[2] = {5.0, 5.0};
    const Roadmap r = build_batch_roadmap(*box, start, p);
    std::size_t edges = 0;
    for (NodeId u = 0; u < r.size(); ++u) {
      const auto near = r.neighbors(u);
      const auto weights = r.neighbor_weights(u);
      for (std::size_t k = 0; k < near.size(); ++k) {
        const auto a = r.config(u), b = r.config(near[k]);
        ASSERT_EQ(weights[k], static_cast<float>(std::abs(b[0] - a[0]) + 2.0 * std::abs(b[1] - a[1]))) << name;
        ++edges;
      }
    }
    EXPECT_GT(edges, 1000u) << name;
  }
}

TEST(PluginDistances, ABatchOfDistancesPastItsLimitIsReportedAndRefusedNamingThePlugin) {
  std::vector<std::string> messages;
  std::mutex m;
  PluginCallPolicy policy;
  policy.call_limit = 0.2;
  policy.on_overrun = [&](const std::string& message) {
    std::lock_guard lock(m);
    messages.push_back(message);
  };
  const auto box = std::make_unique<PluginCollisionChecker>(
      registry().find(PluginKind::collision, "metric_box", kShapes), "slow", test::yaml_value("{sleep_seconds: 1.5}"),
      scene().dir.path(), "test.yaml", policy);
  const std::vector<double> q = {1, 1, 2, 2};
  const std::vector<std::uint8_t> valid(2, 1);
  std::vector<float> cost(2);
  try {
    box->motion_costs(q, q, valid, cost);
    FAIL() << "the overrunning call's distances were used";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("collision plugin 'metric_box' (instance 'slow', "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("distances ran for"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(box->stop_token().stop_requested());
  std::lock_guard lock(m);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("distances has been running for"), std::string::npos) << messages[0];
  EXPECT_NE(messages[0].find("over its limit of 0.2 s"), std::string::npos) << messages[0];
}

}  // namespace
}  // namespace taws
