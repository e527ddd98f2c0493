#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/collision/GridTraversal.h"
#include "taws/core/Error.h"
#include "taws/core/Random.h"
#include "taws/map/MapIO.h"
#include "taws/roadmap/RoadmapBuilder.h"

namespace taws {
namespace {

// Two rooms joined by a doorway, 0.05 m cells, 10 m x 6 m.
OccupancyGrid two_rooms() {
  return test::make_grid(200, 120, 0.05,
                         {{0, 0, 200, 2},
                          {0, 118, 200, 120},
                          {0, 0, 2, 120},
                          {198, 0, 200, 120},
                          {99, 0, 101, 50},
                          {99, 70, 101, 120},
                          {40, 30, 60, 40}});
}

// Every edge re-checked by the exact grid traversal, independent of Embree.
void expect_edges_valid(const GridCollisionChecker& cc, const Roadmap& r) {
  const OccupancyGrid& g = cc.grid();
  const GridView view{cc.inflated_mask().data(), g.width(), g.height()};
  for (const Edge& e : r.edges()) {
    double x0, y0, x1, y1;
    g.world_to_grid(r.coord(e.a, 0), r.coord(e.a, 1), x0, y0);
    g.world_to_grid(r.coord(e.b, 0), r.coord(e.b, 1), x1, y1);
    EXPECT_TRUE(segment_clear(view, x0, y0, x1, y1)) << "edge " << e.a << "-" << e.b;
    EXPECT_NEAR(e.weight, std::hypot(r.coord(e.a, 0) - r.coord(e.b, 0), r.coord(e.a, 1) - r.coord(e.b, 1)), 1e-5);
  }
  for (NodeId i = 0; i < r.size(); ++i) EXPECT_TRUE(cc.point_free(r.coord(i, 0), r.coord(i, 1)));
}

bool same_roadmap(const Roadmap& a, const Roadmap& b) {
  return a.coords() == b.coords() && a.offsets() == b.offsets() && a.targets() == b.targets() &&
         a.weights() == b.weights() && a.start() == b.start();
}

TEST(ExpansionRoadmap, SatisfiesTheRoadmapInvariants) {
  GridCollisionChecker cc(two_rooms(), {0.1, false});
  const double start[2] = {2.0, 3.0};
  ExpansionParams p;
  p.nodes = 300;
  p.min_separation = 0.4;
  p.casting_distance = 0.8;
  p.connect_radius = 1.0;
  p.attempts = 50000;
  const Roadmap r = build_expansion_roadmap(cc, start, p);
  ASSERT_GT(r.size(), 100u);
  EXPECT_EQ(r.start(), 0u);
  EXPECT_DOUBLE_EQ(r.coord(0, 0), 2.0);
  EXPECT_DOUBLE_EQ(r.coord(0, 1), 3.0);
  EXPECT_TRUE(r.connected());
  expect_edges_valid(cc, r);
  for (NodeId i = 0; i < r.size(); ++i)
    for (NodeId j = i + 1; j < r.size(); ++j) {
      EXPECT_GE(std::hypot(r.coord(i, 0) - r.coord(j, 0), r.coord(i, 1) - r.coord(j, 1)), p.min_separation);
    }
  for (const Edge& e : r.edges()) EXPECT_LE(e.weight, p.connect_radius + 1e-6);
  // Both rooms are reached through the doorway.
  bool left = false, right = false;
  for (NodeId i = 0; i < r.size(); ++i) (r.coord(i, 0) < 5.0 ? left : right) = true;
  EXPECT_TRUE(left && right);
}

TEST(ExpansionRoadmap, StopsOnAttemptsWhenTheSpaceIsSaturated) {
  GridCollisionChecker cc(two_rooms(), {});
  const double start[2] = {2.0, 3.0};
  ExpansionParams p;  // reference defaults: 1000 nodes cannot fit at 0.8 m separation
  const Roadmap r = build_expansion_roadmap(cc, start, p);
  EXPECT_EQ(r.provenance.stop_reason, "attempts");
  EXPECT_EQ(r.provenance.attempts, p.attempts);
  EXPECT_LT(r.size(), p.nodes);
  ExpansionParams small = p;
  small.nodes = 20;
  const Roadmap s = build_expansion_roadmap(cc, start, small);
  EXPECT_EQ(s.size(), 20u);
  EXPECT_EQ(s.provenance.stop_reason, "nodes");
}

TEST(ExpansionRoadmap, SameSeedGivesTheSameRoadmapWithOneOrTwoThreads) {
  GridCollisionChecker cc(two_rooms(), {0.05, false});
  const double start[2] = {2.0, 3.0};
  ExpansionParams p;
  p.attempts = 20000;
  Roadmap one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = build_expansion_roadmap(cc, start, p);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = build_expansion_roadmap(cc, start, p);
  }
  EXPECT_TRUE(same_roadmap(one, two));
  p.seed = 2;
  EXPECT_FALSE(same_roadmap(one, build_expansion_roadmap(cc, start, p)));
}

TEST(BatchRoadmap, SatisfiesTheRoadmapInvariantsForEverySamplerAndRule) {
  GridCollisionChecker cc(two_rooms(), {0.1, false});
  const double start[2] = {2.0, 3.0};
  for (SampleSequence seq : {SampleSequence::uniform, SampleSequence::halton}) {
    for (ConnectRule rule : {ConnectRule::k_nearest, ConnectRule::radius}) {
      BatchParams p;
      p.nodes = 1500;
      p.sampler = seq;
      p.connect = rule;
      p.k = 8;
      p.radius = 0.6;
      const Roadmap r = build_batch_roadmap(cc, start, p);
      SCOPED_TRACE(describe(p));
      EXPECT_GT(r.size(), 1400u);  // nearly all samples join the start's component
      EXPECT_LE(r.size(), 1500u);
      EXPECT_DOUBLE_EQ(r.coord(r.start(), 0), 2.0);
      EXPECT_TRUE(r.connected());
      expect_edges_valid(cc, r);
      if (rule == ConnectRule::radius) {
        for (const Edge& e : r.edges()) EXPECT_LE(e.weight, 0.6 + 1e-6);
      }
    }
  }
}

TEST(BatchRoadmap, SameSeedGivesTheSameRoadmapWithOneOrTwoThreads) {
  GridCollisionChecker cc(two_rooms(), {0.05, false});
  const double start[2] = {2.0, 3.0};
  BatchParams p;
  p.nodes = 20000;  // several sample blocks and motion blocks
  Roadmap one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = build_batch_roadmap(cc, start, p);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = build_batch_roadmap(cc, start, p);
  }
  EXPECT_TRUE(same_roadmap(one, two));
  p.seed = 9;
  EXPECT_FALSE(same_roadmap(one, build_batch_roadmap(cc, start, p)));
}

TEST(BatchRoadmap, KeepsOnlyTheStartsComponent) {
  // A sealed room on the right: its samples cannot connect to the start.
  const OccupancyGrid g = test::make_grid(200, 100, 0.05, {{100, 0, 104, 100}});
  GridCollisionChecker cc(g, {});
  const double start[2] = {1.0, 2.5};
  BatchParams p;
  p.nodes = 800;
  const Roadmap r = build_batch_roadmap(cc, start, p);
  EXPECT_TRUE(r.connected());
  for (NodeId i = 0; i < r.size(); ++i) EXPECT_LT(r.coord(i, 0), 5.0);
  EXPECT_LT(r.size(), 600u);
}

// A 4-D unit box with a ball obstacle at its centre, checked analytically.
class BallChecker final : public CollisionChecker {
 public:
  BallChecker() : bounds_{{0, 0, 0, 0}, {1, 1, 1, 1}} {}
  std::size_t dimension() const override { return 4; }
  const Bounds& bounds() const override { return bounds_; }
  static bool free(const double* q) {
    double s = 0;
    for (int d = 0; d < 4; ++d) s += (q[d] - 0.5) * (q[d] - 0.5);
    return s > 0.3 * 0.3;
  }
  static bool segment_free(const double* a, const double* b) {
    // Closest point of the segment to the centre.
    double ab2 = 0, t = 0;
    for (int d = 0; d < 4; ++d) {
      ab2 += (b[d] - a[d]) * (b[d] - a[d]);
      t += (0.5 - a[d]) * (b[d] - a[d]);
    }
    t = ab2 > 0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
    double c[4];
    for (int d = 0; d < 4; ++d) c[d] = a[d] + t * (b[d] - a[d]);
    return free(c) && free(a) && free(b);
  }
  void check_points(std::span<const double> q, std::span<std::uint8_t> ok) const override {
    for (std::size_t i = 0; i < ok.size(); ++i) ok[i] = free(&q[4 * i]);
  }
  void check_motions(std::span<const double> a, std::span<const double> b, std::span<std::uint8_t> ok) const override {
    for (std::size_t i = 0; i < ok.size(); ++i) ok[i] = segment_free(&a[4 * i], &b[4 * i]);
  }
  std::string describe() const override { return "4-D ball"; }

 private:
  Bounds bounds_;
};

TEST(BatchRoadmap, BuildsInFourDimensionsAroundAnObstacle) {
  BallChecker cc;
  const double start[4] = {0.05, 0.05, 0.05, 0.05};
  BatchParams p;
  p.nodes = 3000;
  p.k = 12;
  p.sampler = SampleSequence::halton;
  const Roadmap r = build_batch_roadmap(cc, start, p);
  EXPECT_EQ(r.dimension(), 4u);
  EXPECT_GT(r.size(), 2900u);
  EXPECT_TRUE(r.connected());
  for (const Edge& e : r.edges()) {
    EXPECT_TRUE(BallChecker::segment_free(r.config(e.a).data(), r.config(e.b).data()));
  }
}

TEST(ExpansionRoadmap, BuildsInFourDimensionsWithTheTreeIndex) {
  BallChecker cc;
  const double start[4] = {0.05, 0.05, 0.05, 0.05};
  ExpansionParams p;
  p.nodes = 400;
  p.min_separation = 0.08;
  p.casting_distance = 0.2;
  p.connect_radius = 0.25;
  p.attempts = 100000;
  const Roadmap r = build_expansion_roadmap(cc, start, p);
  EXPECT_EQ(r.size(), 400u);
  EXPECT_TRUE(r.connected());
  for (NodeId i = 0; i < r.size(); ++i)
    for (NodeId j = i + 1; j < r.size(); ++j) {
      double s = 0;
      for (int d = 0; d < 4; ++d) s += (r.coord(i, d) - r.coord(j, d)) * (r.coord(i, d) - r.coord(j, d));
      EXPECT_GE(std::sqrt(s), p.min_separation);
    }
}

void expect_error(const std::function<void()>& fn, const std::string& needle) {
  try {
    fn();
    FAIL() << "expected an error mentioning '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(RoadmapBuilders, RefuseBadStartsAndParameters) {
  GridCollisionChecker cc(two_rooms(), {});
  const double wall[2] = {5.0, 0.5}, outside[2] = {-1.0, 3.0}, ok[2] = {2.0, 3.0};
  const double three[3] = {1, 2, 3};
  expect_error([&] { build_expansion_roadmap(cc, wall, {}); }, "start: (5, 0.5) is in an obstacle");
  expect_error([&] { build_batch_roadmap(cc, outside, {}); }, "start: (-1, 3) is outside the map");
  expect_error([&] { build_batch_roadmap(cc, std::span<const double>(three, 3), {}); },
               "start: expected 2 coordinates");
  ExpansionParams e;
  e.nodes = 0;
  expect_error([&] { build_expansion_roadmap(cc, ok, e); }, "nodes");
  e = {};
  e.connect_radius = -1;
  expect_error([&] { build_expansion_roadmap(cc, ok, e); }, "connect_radius");
  e = {};
  e.casting_distance = 0;
  expect_error([&] { build_expansion_roadmap(cc, ok, e); }, "casting_distance");
  BatchParams b;
  b.nodes = 0;
  expect_error([&] { build_batch_roadmap(cc, ok, b); }, "nodes");
  b = {};
  b.k = 0;
  expect_error([&] { build_batch_roadmap(cc, ok, b); }, "k:");
}

TEST(ExpansionRoadmap, ReferenceDefaultsOnTheReferenceHouse) {
  TAWS_REQUIRE_DATASET();
  const RosMap map = load_ros_map(test::robis_dir() / "maps" / "simple_house.yaml");
  GridCollisionChecker cc(map.grid, {});
  const double start[2] = {6.61, 5.41};
  const Roadmap r = build_expansion_roadmap(cc, start, {});
  // The ROB-IS defaults saturate the house long before 1000 nodes.
  EXPECT_EQ(r.provenance.stop_reason, "attempts");
  EXPECT_GT(r.size(), 120u);
  EXPECT_LT(r.size(), 220u);
  EXPECT_TRUE(r.connected());
  expect_edges_valid(cc, r);
}

}  // namespace
}  // namespace taws
