#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "taws/core/Random.h"
#include "taws/core/StopToken.h"
#include "taws/roadmap/NearestNeighbors.h"

namespace taws {
namespace {

std::vector<NodeId> brute_nearest(const std::vector<double>& c, std::size_t dim, NodeId i, std::size_t k) {
  std::vector<std::pair<double, NodeId>> all;
  const std::size_t n = c.size() / dim;
  for (NodeId j = 0; j < n; ++j) {
    if (j == i) continue;
    double s = 0;
    for (std::size_t d = 0; d < dim; ++d) s += (c[i * dim + d] - c[j * dim + d]) * (c[i * dim + d] - c[j * dim + d]);
    all.emplace_back(s, j);
  }
  std::sort(all.begin(), all.end());
  std::vector<NodeId> out;
  for (std::size_t j = 0; j < std::min(k, all.size()); ++j) out.push_back(all[j].second);
  return out;
}

// Distances of the returned neighbours must equal the brute-force k smallest
// (the ids may differ only between exactly equidistant points).
void expect_same_distances(const std::vector<double>& c, std::size_t dim, NodeId i, const std::vector<NodeId>& got,
                           const std::vector<NodeId>& want) {
  ASSERT_EQ(got.size(), want.size());
  const auto d = [&](NodeId j) {
    double s = 0;
    for (std::size_t a = 0; a < dim; ++a) s += (c[i * dim + a] - c[j * dim + a]) * (c[i * dim + a] - c[j * dim + a]);
    return s;
  };
  for (std::size_t j = 0; j < got.size(); ++j) EXPECT_NEAR(d(got[j]), d(want[j]), 1e-6 * std::max(1.0, d(want[j])));
}

TEST(StaticNeighbors, KNearestEqualBruteForceInOneToFiveDimensions) {
  Rng rng(42);
  for (std::size_t dim = 1; dim <= 5; ++dim) {
    for (std::size_t n : {1, 2, 15, 400, 3000}) {
      std::vector<double> c(n * dim);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t d = 0; d < dim; ++d) {
          // Clustered points stress the grid's ring search.
          c[i * dim + d] = (i % 3 == 0) ? rng.uniform(0, 0.1) : rng.uniform(-5, 20);
        }
      for (std::size_t k : {1, 4, 10, 25}) {
        StaticNeighbors nn(dim, c, k);
        std::vector<NodeId> got;
        for (NodeId i = 0; i < n; i += std::max<std::size_t>(1, n / 97)) {
          nn.nearest(i, k, got);
          expect_same_distances(c, dim, i, got, brute_nearest(c, dim, i, k));
        }
      }
    }
  }
}

TEST(StaticNeighbors, AllNearestFindsTheKNearestOfEveryPoint) {
  Rng rng(17);
  for (std::size_t dim = 1; dim <= 4; ++dim) {
    for (std::size_t n : {1, 3, 50, 2500, 6000}) {
      std::vector<double> c(n * dim);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t d = 0; d < dim; ++d) c[i * dim + d] = (i % 5 == 0) ? rng.uniform(2, 2.3) : rng.uniform(0, 9);
      for (std::size_t k : {1, 10, 16}) {
        StaticNeighbors nn(dim, c, k);
        std::vector<NodeId> all(n * k);
        std::vector<std::uint32_t> count(n);
        nn.all_nearest(k, all.data(), count.data());
        // Every point of the small sets, a spread of points of the large ones (brute force is quadratic).
        const NodeId stride = n > 100 ? 29 : 1;
        for (NodeId i = 0; i < n; i += stride) {
          // The same neighbour distances as the brute force (ids may differ only among equidistant points).
          std::vector<NodeId> got(all.begin() + std::ptrdiff_t(i * k), all.begin() + std::ptrdiff_t(i * k + count[i]));
          const auto dist = [&](NodeId j) {
            double s = 0;
            for (std::size_t d = 0; d < dim; ++d)
              s += (c[i * dim + d] - c[j * dim + d]) * (c[i * dim + d] - c[j * dim + d]);
            return s;
          };
          std::sort(got.begin(), got.end(), [&](NodeId a, NodeId b) { return dist(a) < dist(b); });
          SCOPED_TRACE("dim " + std::to_string(dim) + " n " + std::to_string(n) + " k " + std::to_string(k) +
                       " point " + std::to_string(i));
          expect_same_distances(c, dim, i, got, brute_nearest(c, dim, i, k));
          // Nearest first.
          for (std::size_t t = 1; t < count[i]; ++t)
            ASSERT_LE(dist(all[i * k + t - 1]), dist(all[i * k + t]) + 1e-6 * (1 + dist(all[i * k + t])));
        }
      }
    }
  }
}

TEST(StaticNeighbors, RadiusQueriesEqualBruteForce) {
  Rng rng(4);
  for (std::size_t dim = 2; dim <= 4; ++dim) {
    const std::size_t n = 2000;
    std::vector<double> c(n * dim);
    for (double& v : c) v = rng.uniform(0, 10);
    StaticNeighbors nn(dim, c);
    std::vector<NodeId> got;
    for (NodeId i = 0; i < n; i += 37) {
      nn.within(i, 1.3, got);
      std::vector<NodeId> want;
      for (NodeId j = 0; j < n; ++j) {
        double s = 0;
        for (std::size_t d = 0; d < dim; ++d)
          s += (c[i * dim + d] - c[j * dim + d]) * (c[i * dim + d] - c[j * dim + d]);
        if (j != i && s <= 1.3 * 1.3) want.push_back(j);
      }
      EXPECT_EQ(got, want);
    }
  }
}

TEST(IncrementalNeighbors, AnswersEqualBruteForceWhilePointsAreAdded) {
  Rng rng(8);
  for (std::size_t dim : {2, 3, 6}) {
    Bounds b{std::vector<double>(dim, 0.0), std::vector<double>(dim, 10.0)};
    std::vector<double> coords;
    IncrementalNeighbors nn(dim, b, 0.7, coords);
    std::vector<NodeId> got;
    for (NodeId id = 0; id < 800; ++id) {
      std::vector<double> q(dim);
      for (double& v : q) v = rng.uniform(0, 10);
      std::vector<NodeId> want;
      bool any = false;
      for (NodeId j = 0; j < id; ++j) {
        double s = 0;
        for (std::size_t d = 0; d < dim; ++d) s += (q[d] - coords[j * dim + d]) * (q[d] - coords[j * dim + d]);
        if (s <= 1.5 * 1.5) want.push_back(j);
        any = any || s < 0.7 * 0.7;
      }
      nn.within(q.data(), 1.5, got);
      ASSERT_EQ(got, want);
      ASSERT_EQ(nn.any_within(q.data(), 0.7), any);
      coords.insert(coords.end(), q.begin(), q.end());
      nn.add(id);
    }
  }
}

TEST(StaticNeighbors, AllNearestStopsOnAnInterruptAndWorksAfterwards) {
  // Large sets run in parallel chunks, each of which skips its work once an
  // interrupt is requested; the call then throws. Grid (2-D) and tree (5-D) paths.
  Rng rng(5);
  for (const std::size_t dim : {std::size_t(2), std::size_t(5)}) {
    const std::size_t n = 20000, k = 8;
    std::vector<double> c(n * dim);
    for (double& x : c) x = rng.uniform(0, 50);
    const StaticNeighbors nn(dim, c, k);
    std::vector<NodeId> all(n * k);
    std::vector<std::uint32_t> count(n);
    const StopSource stop;
    stop.request_stop();
    EXPECT_THROW(nn.all_nearest(k, all.data(), count.data(), stop.token()), Interrupted) << dim << "-D";
    nn.all_nearest(k, all.data(), count.data());
    for (NodeId i = 0; i < n; i += 997) {
      std::vector<NodeId> got(all.begin() + std::ptrdiff_t(i * k), all.begin() + std::ptrdiff_t(i * k + count[i]));
      expect_same_distances(c, dim, i, got, brute_nearest(c, dim, i, k));
    }
  }
}

TEST(StaticNeighbors, AHugeRadiusReachesEveryPointNotNone) {
  // 1e19 (and infinity's neighbours) once became an out-of-range integer cell index: no neighbour at all.
  Rng rng(5);
  for (std::size_t dim : {std::size_t(1), std::size_t(2), std::size_t(3)}) {
    std::vector<double> c(300 * dim);
    for (double& v : c) v = rng.uniform(0, 10);
    const StaticNeighbors index(dim, c);
    for (double r : {1e19, 1e300, 1e6}) {
      std::vector<NodeId> out;
      index.within(NodeId(7), r, out);
      EXPECT_EQ(out.size(), 299u) << "dim " << dim << " r " << r;
    }
  }
}

}  // namespace
}  // namespace taws
