#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "taws/core/Random.h"
#include "taws/sampling/WaypointSampler.h"

namespace taws {
namespace {

// n nodes on a line 1 m apart, chained; node 0 is the start.
Roadmap line_roadmap(std::size_t n) {
  std::vector<double> coords;
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < n; ++i) {
    coords.insert(coords.end(), {double(i), 0.0});
    if (i) edges.push_back({NodeId(i - 1), NodeId(i), 1.0f});
  }
  return Roadmap(2, coords, edges, 0);
}

TEST(FenwickTree, FindAgreesWithALinearScanOfPrefixSums) {
  Rng rng(5);
  for (int t = 0; t < 50; ++t) {
    const std::size_t n = 1 + rng.below(200);
    std::vector<double> w(n);
    for (double& x : w) x = rng.uniform() < 0.3 ? 0.0 : rng.uniform(0, 5);
    FenwickTree f(w);
    double total = 0;
    for (double x : w) total += x;
    if (total == 0) continue;
    EXPECT_NEAR(f.total(), total, 1e-9 * total);
    for (int q = 0; q < 100; ++q) {
      const double u = rng.uniform() * total;
      double acc = 0;
      std::size_t expect = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (u < acc + w[i]) {
          expect = i;
          break;
        }
        acc += w[i];
      }
      EXPECT_EQ(f.find(u), expect);
    }
    // Updates keep it consistent.
    const std::size_t i = rng.below(n);
    f.set(i, 0.0);
    total -= w[i];
    EXPECT_NEAR(f.total(), total, 1e-9 * std::max(1.0, total));
  }
}

TEST(WaypointSampler, DrawFrequenciesMatchTheCombinedScore) {
  const std::size_t n = 20;
  const Roadmap r = line_roadmap(n);
  std::vector<double> score(n);
  Rng init(3);
  for (std::size_t i = 1; i < n; ++i) score[i] = init.uniform(0.1, 3.0);
  WaypointSampler sampler(r, score, {0.0, 0.0, false});
  Rng rng(11);
  const int draws = 40000;
  std::vector<int> count(n, 0);
  for (int d = 0; d < draws; ++d) {
    const auto s = sampler.draw(1, rng);
    ASSERT_EQ(s.size(), 2u);
    ASSERT_EQ(s[0], r.start());
    ++count[s[1]];
  }
  double total = 0;
  for (std::size_t i = 1; i < n; ++i) total += score[i];
  double chi2 = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double expected = draws * score[i] / total;
    chi2 += (count[i] - expected) * (count[i] - expected) / expected;
  }
  // 18 degrees of freedom: P(chi2 > 42.3) = 0.001.
  EXPECT_LT(chi2, 42.3);
  EXPECT_EQ(count[0], 0);  // the start is never drawn, it is always included
}

TEST(WaypointSampler, SuppressionReshapesTheSecondDraw) {
  // Nodes 1, 2, 3 at x = 1, 2, 3 with equal scores; radius 1.5 around a drawn
  // node halves its neighbours. P(second = 3 | first = 1) = 1 / (0.5 + 1).
  const Roadmap r = line_roadmap(4);
  WaypointSampler sampler(r, {0.0, 1.0, 1.0, 1.0}, {1.5, 0.5, false});
  Rng rng(2);
  int first_one = 0, then_three = 0;
  for (int d = 0; d < 30000; ++d) {
    const auto s = sampler.draw(2, rng);
    if (s[1] != 1) continue;
    ++first_one;
    then_three += s[2] == 3;
  }
  const double p = double(then_three) / first_one;
  EXPECT_NEAR(p, 1.0 / 1.5, 0.02);
}

TEST(WaypointSampler, SeparationHoldsAndZeroScoresAreNeverDrawn) {
  const std::size_t n = 200;
  const Roadmap r = line_roadmap(n);
  std::vector<double> score(n, 1.0);
  for (std::size_t i = 0; i < n; i += 7) score[i] = 0.0;
  WaypointSampler sampler(r, score, {3.5, 0.0, false});
  Rng rng(8);
  for (int round = 0; round < 300; ++round) {
    const auto s = sampler.draw(40, rng);
    for (std::size_t a = 1; a < s.size(); ++a) {
      EXPECT_NE(s[a] % 7, 0u);
      for (std::size_t b = a + 1; b < s.size(); ++b) EXPECT_GT(std::abs(double(s[a]) - double(s[b])), 3.5);
    }
  }
}

TEST(WaypointSampler, StopsWhenNoPositiveScoreRemains) {
  const Roadmap r = line_roadmap(6);
  WaypointSampler sampler(r, {5.0, 1.0, 0.0, 2.0, 0.0, 1.0}, {0.0, 0.0, false});
  Rng rng(1);
  const auto s = sampler.draw(100, rng);
  EXPECT_EQ(s.size(), 4u);  // the start and the three positive nodes
  EXPECT_EQ(sampler.positive_count(), 3u);
}

TEST(WaypointSampler, SameSeedSameSamples) {
  const Roadmap r = line_roadmap(100);
  std::vector<double> score(100);
  for (std::size_t i = 0; i < 100; ++i) score[i] = double(i % 13);
  WaypointSampler sampler(r, score, {1.2, 0.0, false});
  Rng a(77), b(77), c(78);
  bool differs = false;
  for (int round = 0; round < 20; ++round) {
    const auto sa = sampler.draw(10, a), sb = sampler.draw(10, b), sc = sampler.draw(10, c);
    EXPECT_EQ(sa, sb);
    differs = differs || sa != sc;
  }
  EXPECT_TRUE(differs);
}

TEST(WaypointSampler, NoPositiveScoreDrawsNothingUnlessUniformIsAsked) {
  const Roadmap r = line_roadmap(10);
  const std::vector<double> zero(10, 0.0);
  Rng rng(1);
  WaypointSampler strict(r, zero, {0.0, 0.0, false});
  EXPECT_EQ(strict.positive_count(), 0u);
  EXPECT_EQ(strict.draw(5, rng).size(), 1u);
  WaypointSampler lenient(r, zero, {0.0, 0.0, true});
  EXPECT_TRUE(lenient.using_uniform_fallback());
  EXPECT_EQ(lenient.draw(5, rng).size(), 6u);
}

}  // namespace
}  // namespace taws
