#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "support/TestSupport.h"
#include "taws/core/Error.h"
#include "taws/core/Random.h"
#include "taws/core/StopToken.h"
#include "taws/paths/TravelCosts.h"

namespace taws {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A random geometric-ish graph: n points in the unit square, each joined to a few random others.
Roadmap random_graph(std::uint64_t seed, std::size_t n, std::size_t extra_edges, bool connected) {
  Rng rng(seed);
  std::vector<double> coords(2 * n);
  for (double& c : coords) c = rng.uniform();
  std::vector<Edge> edges;
  const auto w = [&](NodeId a, NodeId b) {
    return static_cast<float>(std::hypot(coords[2 * a] - coords[2 * b], coords[2 * a + 1] - coords[2 * b + 1]) + 1e-3);
  };
  if (connected)
    for (NodeId i = 1; i < n; ++i) {
      const auto j = static_cast<NodeId>(rng.below(i));
      edges.push_back({j, i, w(i, j)});
    }
  for (std::size_t e = 0; e < extra_edges; ++e) {
    const auto a = static_cast<NodeId>(rng.below(n)), b = static_cast<NodeId>(rng.below(n));
    if (a != b) edges.push_back({a, b, w(a, b)});
  }
  return Roadmap(2, coords, edges, 0);
}

std::vector<float> boost_all_pairs(const Roadmap& r) {
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  Graph g(r.size());
  for (const Edge& e : r.edges()) boost::add_edge(e.a, e.b, double(e.weight), g);
  std::vector<float> out(r.size() * r.size());
  std::vector<double> d(r.size());
  for (std::size_t s = 0; s < r.size(); ++s) {
    boost::dijkstra_shortest_paths(g, boost::vertex(s, g), boost::distance_map(d.data()));
    for (std::size_t t = 0; t < r.size(); ++t) {
      out[s * r.size() + t] = d[t] == std::numeric_limits<double>::max() ? kInf : float(d[t]);
    }
  }
  return out;
}

void expect_close(float a, float b, const std::string& what) {
  if (std::isinf(a) || std::isinf(b)) {
    EXPECT_EQ(a, b) << what;
  } else {
    EXPECT_NEAR(a, b, 1e-5f * std::max(1.0f, std::abs(b))) << what;
  }
}

TEST(TravelCosts, DijkstraFloydWarshallAndBoostGraphAgreeOnRandomGraphs) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const std::size_t n = 20 + seed * 23;
    const Roadmap r = random_graph(seed, n, n * 2, seed % 3 != 0);
    TravelCostOptions dj, fw;
    dj.method = ApspMethod::dijkstra;
    fw.method = ApspMethod::floyd_warshall;
    const TravelCosts a(r, dj), b(r, fw);
    const std::vector<float> ref = boost_all_pairs(r);
    EXPECT_EQ(a.method(), ApspMethod::dijkstra);
    EXPECT_EQ(b.method(), ApspMethod::floyd_warshall);
    for (NodeId i = 0; i < n; ++i)
      for (NodeId j = 0; j < n; ++j) {
        const std::string what = "seed " + std::to_string(seed) + " " + std::to_string(i) + "->" + std::to_string(j);
        expect_close(a.cost(i, j), ref[i * n + j], what);
        expect_close(b.cost(i, j), ref[i * n + j], what);
      }
  }
}

TEST(TravelCosts, OnDemandRowsEqualTheDenseMatrixBeyondTheMemoryBudget) {
  const Roadmap r = random_graph(77, 400, 900, true);
  const TravelCosts dense(r);
  TravelCostOptions small;
  small.memory_budget_bytes = 400 * 4 * 10;  // ten rows
  const TravelCosts lazy(r, small);
  EXPECT_TRUE(dense.dense());
  EXPECT_FALSE(lazy.dense());
  for (NodeId i = 0; i < 400; i += 7)
    for (NodeId j = 0; j < 400; j += 3) expect_close(lazy.cost(i, j), dense.cost(i, j), "on demand");
  EXPECT_LE(lazy.memory_bytes(), small.memory_budget_bytes);
  TravelCostOptions fw = small;
  fw.method = ApspMethod::floyd_warshall;
  EXPECT_THROW(TravelCosts(r, fw), Error);
}

TEST(TravelCosts, PathsAreShortestChainsOfRoadmapEdges) {
  const Roadmap r = random_graph(5, 300, 600, true);
  const TravelCosts costs(r);
  Rng rng(1);
  for (int t = 0; t < 200; ++t) {
    const auto a = static_cast<NodeId>(rng.below(300)), b = static_cast<NodeId>(rng.below(300));
    const std::vector<NodeId> p = costs.path(a, b);
    ASSERT_FALSE(p.empty());
    EXPECT_EQ(p.front(), a);
    EXPECT_EQ(p.back(), b);
    double total = 0.0;
    for (std::size_t k = 1; k < p.size(); ++k) {
      const auto nb = r.neighbors(p[k - 1]);
      const auto it = std::find(nb.begin(), nb.end(), p[k]);
      ASSERT_NE(it, nb.end()) << "consecutive path nodes must be adjacent";
      total += r.neighbor_weights(p[k - 1])[std::size_t(it - nb.begin())];
    }
    EXPECT_NEAR(total, costs.cost(a, b), 1e-4 * std::max(1.0, total));
  }
}

TEST(TravelCosts, UnreachableNodesCostInfinityAndHaveNoPath) {
  // Two components: {0, 1} and {2, 3}.
  const Roadmap r(2, {0, 0, 1, 0, 5, 5, 6, 5}, {{0, 1, 1.0f}, {2, 3, 1.0f}}, 0);
  for (ApspMethod m : {ApspMethod::dijkstra, ApspMethod::floyd_warshall}) {
    TravelCostOptions o;
    o.method = m;
    const TravelCosts c(r, o);
    EXPECT_EQ(c.cost(0, 1), 1.0f);
    EXPECT_EQ(c.cost(0, 2), kInf);
    EXPECT_EQ(c.cost(3, 2), 1.0f);
    EXPECT_TRUE(c.path(0, 3).empty());
    EXPECT_EQ(c.path(1, 1), std::vector<NodeId>{1});
  }
}

TEST(TravelCosts, BitIdenticalMatrixWithOneTwoOrEightThreads) {
  // Eight threads on a smaller machine also exercise the waits for earlier
  // sources, and may have a waiting thread compute a preempted one's source
  // (repeated: which thread computes which source changes from run to run).
  const Roadmap r = random_graph(3, 700, 2000, true);
  const auto matrix = [&](std::size_t threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
    const TravelCosts t(r);
    std::vector<float> out;
    for (NodeId i = 0; i < 700; ++i) {
      const auto row = t.row(i).values();
      out.insert(out.end(), row.begin(), row.end());
    }
    return out;
  };
  const std::vector<float> one = matrix(1);
  const std::vector<float> boost = boost_all_pairs(r);
  for (std::size_t k = 0; k < one.size(); k += 97) expect_close(one[k], boost[k], "entry " + std::to_string(k));
  for (int run = 0; run < 3; ++run) {
    EXPECT_EQ(one, matrix(2)) << "run " << run;
    EXPECT_EQ(one, matrix(8)) << "run " << run;
  }
}

TEST(TravelCosts, AnInterruptStopsTheComputation) {
  const Roadmap r = random_graph(5, 400, 1200, true);
  const StopSource stop;
  stop.request_stop();
  EXPECT_THROW(TravelCosts(r, {}, stop.token()), Interrupted);
  TravelCostOptions fw;
  fw.method = ApspMethod::floyd_warshall;
  EXPECT_THROW(TravelCosts(r, fw, stop.token()), Interrupted);
  EXPECT_NO_THROW(TravelCosts{r});
}

// Raised while the sources run on 8 threads (more than a 2-core machine has,
// so threads also wait on, and compute, sources that preempted ones hold):
// every thread leaves and the build throws instead of hanging, and the next
// build is whole.
TEST(TravelCosts, AnInterruptMidwayStopsEveryThread) {
  const Roadmap r = random_graph(9, 6000, 18000, true);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 8);
  TravelCostOptions o;
  o.method = ApspMethod::dijkstra;
  for (const double delay_ms : {20.0, 60.0, 150.0}) {
    const StopSource stop;
    std::thread raiser([delay_ms, stop] {
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(delay_ms * test::kTimeScale));
      stop.request_stop();
    });
    bool interrupted = false;
    try {
      TravelCosts c(r, o, stop.token());
    } catch (const Interrupted&) {
      interrupted = true;
    }
    raiser.join();
    EXPECT_TRUE(interrupted) << "finished before the interrupt at " << delay_ms << " ms";
  }
  const TravelCosts whole(random_graph(10, 300, 900, true), o);
  EXPECT_TRUE(std::isfinite(whole.cost(0, 299)));
}

TEST(TravelCosts, SubmatrixGathersRowsAndColumns) {
  const Roadmap r = random_graph(8, 50, 100, true);
  const TravelCosts c(r);
  const std::vector<NodeId> nodes = {4, 0, 17, 33};
  std::vector<float> m(16);
  c.submatrix(nodes, m.data());
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(m[i * 4 + j], c.cost(nodes[i], nodes[j]));
}

}  // namespace
}  // namespace taws
