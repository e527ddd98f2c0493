#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/TestSupport.h"
#include "taws/core/Error.h"
#include "taws/map/OccupancyGrid.h"

namespace taws {
namespace {

TEST(OccupancyGrid, WorldAndGridCoordinatesAreInverseWithoutRotation) {
  OccupancyGrid g(10, 20, 0.5, {1.0, -2.0, 0.0});
  double gx, gy, wx, wy;
  g.world_to_grid(2.25, 3.0, gx, gy);
  EXPECT_DOUBLE_EQ(gx, 2.5);
  EXPECT_DOUBLE_EQ(gy, 10.0);
  g.grid_to_world(gx, gy, wx, wy);
  EXPECT_DOUBLE_EQ(wx, 2.25);
  EXPECT_DOUBLE_EQ(wy, 3.0);
}

TEST(OccupancyGrid, WorldToCellRejectsPointsOutsideTheMap) {
  OccupancyGrid g(4, 3, 1.0, {0.0, 0.0, 0.0});
  std::uint32_t cx = 99, cy = 99;  // not a cell of this map
  EXPECT_TRUE(g.world_to_cell(0.0, 0.0, cx, cy));
  EXPECT_EQ(cx, 0u);
  EXPECT_TRUE(g.world_to_cell(3.99, 2.99, cx, cy));
  EXPECT_EQ(cx, 3u);
  EXPECT_EQ(cy, 2u);
  EXPECT_FALSE(g.world_to_cell(4.0, 1.0, cx, cy));
  EXPECT_FALSE(g.world_to_cell(-0.01, 1.0, cx, cy));
  EXPECT_FALSE(g.world_to_cell(1.0, 3.0, cx, cy));
}

TEST(OccupancyGrid, OriginYawRotatesTheMapAboutItsOrigin) {
  OccupancyGrid g(10, 10, 1.0, {5.0, 5.0, std::numbers::pi / 2});
  double wx, wy;
  g.grid_to_world(2.0, 0.0, wx, wy);  // the map's +x axis points along world +y
  EXPECT_NEAR(wx, 5.0, 1e-12);
  EXPECT_NEAR(wy, 7.0, 1e-12);
  double gx, gy;
  g.world_to_grid(wx, wy, gx, gy);
  EXPECT_NEAR(gx, 2.0, 1e-12);
  EXPECT_NEAR(gy, 0.0, 1e-12);
}

TEST(OccupancyGrid, BlockedMaskTreatsUnknownAsObstacleUnlessAsked) {
  OccupancyGrid g(3, 1, 1.0, {});
  g.set(0, 0, CellState::free);
  g.set(1, 0, CellState::occupied);
  g.set(2, 0, CellState::unknown);
  EXPECT_EQ(g.blocked_mask(false), (std::vector<std::uint8_t>{0, 1, 1}));
  EXPECT_EQ(g.blocked_mask(true), (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_EQ(g.occupied_mask(), (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_EQ(g.value(2, 0), -1);
  EXPECT_EQ(g.value(1, 0), 100);
}

TEST(OccupancyGrid, NonPositiveResolutionIsRefused) {
  EXPECT_THROW(OccupancyGrid(2, 2, 0.0, {}), Error);
  EXPECT_THROW(OccupancyGrid(2, 2, -1.0, {}), Error);
}

}  // namespace
}  // namespace taws
