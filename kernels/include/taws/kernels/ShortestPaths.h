#pragma once
// Single-source shortest paths over a CSR graph with non-negative float
// weights. Plain data in, plain data out; no allocation once the workspace
// has grown to the graph's size.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace taws::kernels {

struct CsrView {
  std::size_t nodes = 0;
  const std::uint64_t* offsets = nullptr;  // nodes + 1 entries
  const std::uint32_t* targets = nullptr;
  const float* weights = nullptr;
};

// Reusable scratch space for one thread.
struct DijkstraWorkspace {
  std::vector<std::uint64_t> heap;
};

// dist[v] = shortest-path cost from `source` to v (+inf when unreachable).
// With `pred`, pred[v] receives v's predecessor (source and unreachable nodes: UINT32_MAX).
// Returns the number of nodes settled.
std::size_t dijkstra(const CsrView& graph, std::uint32_t source, float* dist, DijkstraWorkspace& workspace,
                     std::uint32_t* pred = nullptr);

// The same distances, faster when rows of other sources are already known:
// every node u with rank[u] < limit is complete, that is row u of `matrix`
// (leading dimension ld) holds exact costs from u. Popping such a u applies
// dist[v] = min(dist[v], dist[u] + matrix[u][v]) to all v in one vector pass
// instead of expanding u's edges; every shortest path whose first complete
// node is u is thereby resolved at once (see TravelCosts.cpp for why this is
// exact). Rows of nodes ranked at or above `limit` are never read, so they may
// be written meanwhile by other threads.
std::size_t dijkstra_reusing_rows(const CsrView& graph, std::uint32_t source, float* dist, DijkstraWorkspace& workspace,
                                  const std::uint32_t* rank, std::uint32_t limit, const float* matrix, std::size_t ld);

}  // namespace taws::kernels
