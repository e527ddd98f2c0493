#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "support/TestSupport.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/collision/GridTraversal.h"
#include "taws/core/Random.h"
#include "taws/map/Inflation.h"
#include "taws/map/MapIO.h"

namespace taws {
namespace {

// A segment passing within `tol` cells of a lattice corner is ambiguous for
// any exact method (it touches two cells only at a point); such cases are
// excluded from the agreement tests.
bool near_corner(double x0, double y0, double x1, double y1, double tol) {
  const double dx = x1 - x0, dy = y1 - y0;
  const auto check = [&](double a0, double da, double b0, double db) {
    if (std::abs(da) < 1e-12) return false;
    const double lo = std::min(a0, a0 + da), hi = std::max(a0, a0 + da);
    for (double a = std::ceil(lo); a <= hi; a += 1.0) {
      const double t = (a - a0) / da;
      const double b = b0 + t * db;
      if (std::abs(b - std::round(b)) < tol) return true;
    }
    return false;
  };
  return check(x0, dx, y0, dy) || check(y0, dy, x0, dx);
}

OccupancyGrid random_map(Rng& rng, std::uint32_t w, std::uint32_t h, int blocks) {
  std::vector<test::CellRect> rects;
  for (int b = 0; b < blocks; ++b) {
    const auto x0 = static_cast<std::uint32_t>(rng.below(w - 1));
    const auto y0 = static_cast<std::uint32_t>(rng.below(h - 1));
    rects.push_back({x0, y0, std::min<std::uint32_t>(w, x0 + 1 + std::uint32_t(rng.below(8))),
                     std::min<std::uint32_t>(h, y0 + 1 + std::uint32_t(rng.below(8)))});
  }
  OccupancyGrid g = test::make_grid(w, h, 0.05, rects, {-3.0, 1.5, 0.0});
  for (int u = 0; u < 20; ++u) g.set(std::uint32_t(rng.below(w)), std::uint32_t(rng.below(h)), CellState::unknown);
  return g;
}

// Compares the Embree answers with the exact grid traversal on random segments.
void expect_agreement(const GridCollisionChecker& cc, Rng& rng, int segments, double max_len_m) {
  const OccupancyGrid& g = cc.grid();
  const GridView view{cc.inflated_mask().data(), g.width(), g.height()};
  double lo[2], hi[2];
  g.world_bounds(lo, hi);
  int compared = 0, blocked = 0;
  for (int s = 0; s < segments; ++s) {
    const double x0 = rng.uniform(lo[0], hi[0]), y0 = rng.uniform(lo[1], hi[1]);
    const double ang = rng.uniform(0, 2 * std::numbers::pi), len = rng.uniform(0, max_len_m);
    const double x1 = x0 + len * std::cos(ang), y1 = y0 + len * std::sin(ang);
    if (!cc.point_free(x0, y0) || !cc.point_free(x1, y1)) continue;
    double gx0, gy0, gx1, gy1;
    g.world_to_grid(x0, y0, gx0, gy0);
    g.world_to_grid(x1, y1, gx1, gy1);
    if (near_corner(gx0, gy0, gx1, gy1, 1e-3)) continue;
    const bool expected = segment_clear(view, gx0, gy0, gx1, gy1);
    ASSERT_EQ(cc.segment_free(x0, y0, x1, y1), expected)
        << "segment (" << x0 << ", " << y0 << ") -> (" << x1 << ", " << y1 << ")";
    ++compared;
    blocked += !expected;
  }
  // The test is only meaningful when both answers occur often.
  EXPECT_GT(compared, segments / 5);
  EXPECT_GT(blocked, compared / 20);
  EXPECT_LT(blocked, compared - compared / 20);
}

TEST(GridCollision, SegmentAnswersEqualExactGridTraversalOnRandomMaps) {
  Rng rng(2024);
  for (int trial = 0; trial < 6; ++trial) {
    const OccupancyGrid g = random_map(rng, 120, 90, 60);
    for (double radius : {0.0, 0.07, 0.16}) {
      GridCollisionChecker cc(g, {radius, false});
      expect_agreement(cc, rng, 1500, 2.5);
    }
  }
}

TEST(GridCollision, SegmentAnswersEqualExactGridTraversalOnTheReferenceHouse) {
  TAWS_REQUIRE_DATASET();
  const RosMap map = load_ros_map(test::robis_dir() / "maps" / "simple_house.yaml");
  Rng rng(99);
  for (double radius : {0.0, 0.2}) {
    GridCollisionChecker cc(map.grid, {radius, false});
    expect_agreement(cc, rng, 5000, 4.0);
  }
}

TEST(GridCollision, PointValidityIsTheInflatedCellLookup) {
  const OccupancyGrid g = test::make_grid(20, 10, 0.1, {{5, 5, 6, 6}});
  GridCollisionChecker cc(g, {0.25, false});
  EXPECT_FALSE(cc.point_free(0.55, 0.55));  // the obstacle itself
  EXPECT_FALSE(cc.point_free(0.75, 0.55));  // two cells away, inflated (0.2 <= 0.25)
  EXPECT_TRUE(cc.point_free(0.85, 0.55));   // three cells away
  EXPECT_FALSE(cc.point_free(-0.01, 0.5));  // outside the map
  EXPECT_FALSE(cc.point_free(2.0, 0.5));    // on the far edge, outside
}

TEST(GridCollision, UnknownCellsBlockUnlessTheOptionFreesThem) {
  OccupancyGrid g = test::make_grid(10, 1, 1.0, {});
  g.set(5, 0, CellState::unknown);
  GridCollisionChecker strict(g, {0.0, false});
  GridCollisionChecker lenient(g, {0.0, true});
  EXPECT_FALSE(strict.point_free(5.5, 0.5));
  EXPECT_FALSE(strict.segment_free(1.5, 0.5, 8.5, 0.5));
  EXPECT_TRUE(lenient.point_free(5.5, 0.5));
  EXPECT_TRUE(lenient.segment_free(1.5, 0.5, 8.5, 0.5));
}

TEST(GridCollision, BatchAnswersEqualSingleAnswersWithOneOrTwoThreads) {
  Rng rng(5);
  const OccupancyGrid g = random_map(rng, 200, 200, 150);
  GridCollisionChecker cc(g, {0.05, false});
  double lo[2], hi[2];
  g.world_bounds(lo, hi);
  const std::size_t n = 20000;
  std::vector<double> from(2 * n), to(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    from[2 * i] = rng.uniform(lo[0], hi[0]);
    from[2 * i + 1] = rng.uniform(lo[1], hi[1]);
    to[2 * i] = from[2 * i] + rng.uniform(-1, 1);
    to[2 * i + 1] = from[2 * i + 1] + rng.uniform(-1, 1);
  }
  std::vector<std::uint8_t> single(n), batch1(n), batch2(n), points(n);
  for (std::size_t i = 0; i < n; ++i)
    single[i] = cc.segment_free(from[2 * i], from[2 * i + 1], to[2 * i], to[2 * i + 1]);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    cc.check_motions(from, to, batch1);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    cc.check_motions(from, to, batch2);
  }
  EXPECT_EQ(batch1, single);
  EXPECT_EQ(batch2, single);
  cc.check_points(from, points);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(points[i] != 0, cc.point_free(from[2 * i], from[2 * i + 1]));
}

TEST(GridCollision, WallPrimitivesAreTheObstacleBoundaryOnly) {
  // One 4 x 3 block in the middle: its outline is 4 straight runs.
  const OccupancyGrid g = test::make_grid(10, 10, 1.0, {{3, 3, 7, 6}});
  GridCollisionChecker cc(g, {});
  EXPECT_EQ(cc.wall_count(), 4u);
  EXPECT_FALSE(cc.segment_free(1.5, 4.5, 8.5, 4.5));
  EXPECT_TRUE(cc.segment_free(1.5, 1.5, 8.5, 1.5));
  EXPECT_TRUE(cc.segment_free(4.5, 8.0, 4.5, 8.0));  // zero length, free
}

TEST(GridTraversal, VisitsEveryCellTheSegmentPassesThrough) {
  Rng rng(3);
  std::vector<std::uint32_t> cells;
  for (int t = 0; t < 500; ++t) {
    const double x0 = rng.uniform(0, 30), y0 = rng.uniform(0, 30), x1 = rng.uniform(0, 30), y1 = rng.uniform(0, 30);
    segment_cells(30, 30, x0, y0, x1, y1, cells);
    // Dense sampling finds no cell the traversal missed.
    for (int k = 0; k <= 4000; ++k) {
      const double s = k / 4000.0;
      const auto cx = std::uint32_t(x0 + s * (x1 - x0)), cy = std::uint32_t(y0 + s * (y1 - y0));
      ASSERT_NE(std::find(cells.begin(), cells.end(), cy * 30 + cx), cells.end());
    }
    // And it visits exactly the Manhattan cell distance plus one.
    const auto manhattan =
        std::abs(std::int64_t(x1) - std::int64_t(x0)) + std::abs(std::int64_t(y1) - std::int64_t(y0));
    EXPECT_EQ(std::int64_t(cells.size()), manhattan + 1);
  }
}

TEST(GridTraversal, ExemptEndCellIgnoresTheTargetCellOnly) {
  std::vector<std::uint8_t> blocked(10 * 10, 0);
  blocked[5 * 10 + 8] = 1;  // target cell
  const GridView v{blocked.data(), 10, 10};
  EXPECT_FALSE(segment_clear(v, 1.5, 5.5, 8.5, 5.5, false));
  EXPECT_TRUE(segment_clear(v, 1.5, 5.5, 8.5, 5.5, true));
  blocked[5 * 10 + 7] = 1;  // a wall in front of it
  EXPECT_FALSE(segment_clear(v, 1.5, 5.5, 8.5, 5.5, true));
}

}  // namespace
}  // namespace taws
