#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "taws/core/Random.h"
#include "taws/map/BoxDecomposition.h"
#include "taws/map/Inflation.h"

namespace taws {
namespace {

std::vector<float> brute_force_dt(const std::vector<std::uint8_t>& mask, std::uint32_t w, std::uint32_t h) {
  std::vector<float> out(mask.size(), std::numeric_limits<float>::infinity());
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x)
      for (std::uint32_t oy = 0; oy < h; ++oy)
        for (std::uint32_t ox = 0; ox < w; ++ox) {
          if (!mask[oy * w + ox]) continue;
          const float dx = float(x) - float(ox), dy = float(y) - float(oy);
          out[y * w + x] = std::min(out[y * w + x], dx * dx + dy * dy);
        }
  return out;
}

TEST(DistanceTransform, EqualsBruteForceOnRandomMasks) {
  Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const auto w = static_cast<std::uint32_t>(1 + rng.below(30));
    const auto h = static_cast<std::uint32_t>(1 + rng.below(30));
    const double density = rng.uniform(0.0, 0.3);
    std::vector<std::uint8_t> mask(std::size_t(w) * h);
    for (auto& m : mask) m = rng.uniform() < density;
    EXPECT_EQ(squared_distance_transform(mask, w, h), brute_force_dt(mask, w, h)) << "trial " << trial;
  }
}

TEST(DistanceTransform, EmptyMaskIsInfiniteEverywhere) {
  const std::vector<std::uint8_t> mask(12, 0);
  for (float d : squared_distance_transform(mask, 4, 3)) EXPECT_TRUE(std::isinf(d));
}

TEST(Inflation, BlocksCellsWhoseCentreIsWithinTheRadius) {
  std::vector<std::uint8_t> mask(11 * 11, 0);
  mask[5 * 11 + 5] = 1;
  const auto out = inflate(mask, 11, 11, 2.0);
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 11; ++x) {
      const double d2 = (x - 5) * (x - 5) + (y - 5) * (y - 5);
      EXPECT_EQ(out[y * 11 + x] != 0, d2 <= 4.0) << x << "," << y;
    }
}

TEST(Inflation, ZeroRadiusKeepsTheMask) {
  std::vector<std::uint8_t> mask = {0, 1, 0, 0, 1, 1};
  EXPECT_EQ(inflate(mask, 3, 2, 0.0), mask);
}

TEST(BoxDecomposition, CoversEveryBlockedCellExactlyOnce) {
  Rng rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const auto w = static_cast<std::uint32_t>(1 + rng.below(40));
    const auto h = static_cast<std::uint32_t>(1 + rng.below(40));
    std::vector<std::uint8_t> mask(std::size_t(w) * h);
    for (auto& m : mask) m = rng.uniform() < 0.4;
    std::vector<int> cover(mask.size(), 0);
    for (const CellBox& b : merge_cells_into_boxes(mask, w, h)) {
      ASSERT_LT(b.x0, b.x1);
      ASSERT_LT(b.y0, b.y1);
      for (std::uint32_t y = b.y0; y < b.y1; ++y)
        for (std::uint32_t x = b.x0; x < b.x1; ++x) ++cover[y * w + x];
    }
    for (std::size_t i = 0; i < mask.size(); ++i) EXPECT_EQ(cover[i], mask[i] ? 1 : 0);
  }
}

TEST(BoxDecomposition, MergesARectangleIntoOneBox) {
  std::vector<std::uint8_t> mask(10 * 8, 0);
  for (int y = 2; y < 6; ++y)
    for (int x = 1; x < 9; ++x) mask[y * 10 + x] = 1;
  const auto boxes = merge_cells_into_boxes(mask, 10, 8);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].x0, 1u);
  EXPECT_EQ(boxes[0].x1, 9u);
  EXPECT_EQ(boxes[0].y0, 2u);
  EXPECT_EQ(boxes[0].y1, 6u);
}

}  // namespace
}  // namespace taws
