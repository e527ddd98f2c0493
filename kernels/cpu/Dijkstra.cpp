#include <bit>
#include <limits>

#include "taws/kernels/MinPlus.h"
#include "taws/kernels/ShortestPaths.h"

namespace taws::kernels {

namespace {

// Non-negative IEEE floats order like their bit patterns, so (cost, node)
// packs into one integer key and the heap compares integers only.
inline std::uint64_t pack(float cost, std::uint32_t node) {
  return (std::uint64_t(std::bit_cast<std::uint32_t>(cost)) << 32) | node;
}
inline float key_cost(std::uint64_t key) {
  return std::bit_cast<float>(static_cast<std::uint32_t>(key >> 32));
}
inline std::uint32_t key_node(std::uint64_t key) {
  return static_cast<std::uint32_t>(key);
}

// A 4-ary min-heap with lazy deletion (stale entries are skipped when popped).
class QuadHeap {
 public:
  explicit QuadHeap(std::vector<std::uint64_t>& storage) : h_(storage) { h_.clear(); }
  bool empty() const { return h_.empty(); }
  void push(std::uint64_t key) {
    std::size_t i = h_.size();
    h_.push_back(key);
    while (i > 0) {
      const std::size_t parent = (i - 1) >> 2;
      if (h_[parent] <= key) break;
      h_[i] = h_[parent];
      i = parent;
    }
    h_[i] = key;
  }
  std::uint64_t pop() {
    const std::uint64_t top = h_[0];
    const std::uint64_t last = h_.back();
    h_.pop_back();
    const std::size_t n = h_.size();
    if (n == 0) return top;
    std::size_t i = 0;
    while (true) {
      const std::size_t c = 4 * i + 1;
      if (c >= n) break;
      std::size_t best = c;
      const std::size_t end = c + 4 < n ? c + 4 : n;
      for (std::size_t j = c + 1; j < end; ++j)
        if (h_[j] < h_[best]) best = j;
      if (h_[best] >= last) break;
      h_[i] = h_[best];
      i = best;
    }
    h_[i] = last;
    return top;
  }

 private:
  std::vector<std::uint64_t>& h_;
};

}  // namespace

std::size_t dijkstra(const CsrView& g, std::uint32_t source, float* dist, DijkstraWorkspace& ws, std::uint32_t* pred) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = 0; i < g.nodes; ++i) dist[i] = inf;
  if (pred)
    for (std::size_t i = 0; i < g.nodes; ++i) pred[i] = none;
  QuadHeap heap(ws.heap);
  dist[source] = 0.0f;
  heap.push(pack(0.0f, source));
  std::size_t settled = 0;
  while (!heap.empty()) {
    const std::uint64_t key = heap.pop();
    const std::uint32_t u = key_node(key);
    const float du = key_cost(key);
    if (du > dist[u]) continue;  // stale entry
    ++settled;
    const std::uint64_t end = g.offsets[u + 1];
    for (std::uint64_t k = g.offsets[u]; k < end; ++k) {
      const std::uint32_t v = g.targets[k];
      const float nd = du + g.weights[k];
      if (nd < dist[v]) {
        dist[v] = nd;
        if (pred) pred[v] = u;
        heap.push(pack(nd, v));
      }
    }
  }
  return settled;
}

std::size_t dijkstra_reusing_rows(const CsrView& g, std::uint32_t source, float* dist, DijkstraWorkspace& ws,
                                  const std::uint32_t* rank, std::uint32_t limit, const float* matrix, std::size_t ld) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  const Isa isa = best_isa();
  for (std::size_t i = 0; i < g.nodes; ++i) dist[i] = inf;
  QuadHeap heap(ws.heap);
  dist[source] = 0.0f;
  heap.push(pack(0.0f, source));
  std::size_t settled = 0;
  while (!heap.empty()) {
    const std::uint64_t key = heap.pop();
    const std::uint32_t u = key_node(key);
    const float du = key_cost(key);
    if (du > dist[u]) continue;  // stale entry
    ++settled;
    if (rank[u] < limit) {
      minplus_vector(dist, &du, matrix + std::size_t(u) * ld, ld, 1, g.nodes, isa);
      continue;
    }
    const std::uint64_t end = g.offsets[u + 1];
    for (std::uint64_t k = g.offsets[u]; k < end; ++k) {
      const std::uint32_t v = g.targets[k];
      const float nd = du + g.weights[k];
      if (nd < dist[v]) {
        dist[v] = nd;
        heap.push(pack(nd, v));
      }
    }
  }
  return settled;
}

}  // namespace taws::kernels
