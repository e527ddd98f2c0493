#include "paths/TravelCosts.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

#include "core/Error.h"
#include "core/Random.h"
#include "core/Stopwatch.h"
#include "kernels/MinPlus.h"
#include "kernels/ShortestPaths.h"

namespace taws {

namespace {

// Floyd–Warshall does n^3 work regardless of edges; Dijkstra about n (m + n log n).
// On roadmap-like sparse graphs Dijkstra wins unless the graph is nearly dense.
constexpr double kDenseGraphFraction = 0.25;
// Sources per round of the row-reusing Dijkstra. Rows finished in earlier
// rounds are reused; the round size is fixed (not tied to the thread count) so
// that the costs are bit-identical whatever the number of threads.
constexpr std::size_t kSourcesPerRound = 32;

// A fixed pseudo-random permutation of 0..n-1 (deterministic).
std::vector<NodeId> scattered_order(std::size_t n) {
  std::vector<std::pair<std::uint64_t, NodeId>> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t state = i;
    keys[i] = {splitmix64(state), static_cast<NodeId>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<NodeId> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = keys[i].second;
  return order;
}

kernels::CsrView csr_view(const Roadmap& r) {
  return {r.size(), r.offsets().data(), r.targets().data(), r.weights().data()};
}

}  // namespace

const char* to_string(ApspMethod m) {
  switch (m) {
    case ApspMethod::automatic: return "auto";
    case ApspMethod::dijkstra: return "dijkstra";
    case ApspMethod::floyd_warshall: return "floyd-warshall";
  }
  return "?";
}

ApspMethod parse_apsp_method(const std::string& text) {
  if (text == "auto") return ApspMethod::automatic;
  if (text == "dijkstra") return ApspMethod::dijkstra;
  if (text == "floyd-warshall" || text == "fw") return ApspMethod::floyd_warshall;
  throw Error("apsp: expected auto, dijkstra or floyd-warshall, got '" + text + "'");
}

TravelCosts::TravelCosts(const Roadmap& roadmap, const TravelCostOptions& options)
    : roadmap_(roadmap), n_(roadmap.size()) {
  Stopwatch clock;
  const double matrix_bytes = 4.0 * double(n_) * double(n_);
  const bool fits = matrix_bytes <= double(options.memory_budget_bytes);
  method_ = options.method;
  if (method_ == ApspMethod::automatic) {
    const double density = n_ > 1 ? double(roadmap.targets().size()) / (double(n_) * double(n_ - 1)) : 1.0;
    method_ = density >= kDenseGraphFraction ? ApspMethod::floyd_warshall : ApspMethod::dijkstra;
  }
  if (!fits) {
    if (options.method == ApspMethod::floyd_warshall) {
      throw Error("apsp: floyd-warshall needs the whole " + std::to_string(std::size_t(matrix_bytes)) +
                  "-byte matrix, above the memory budget of " + std::to_string(options.memory_budget_bytes) +
                  " bytes");
    }
    method_ = ApspMethod::dijkstra;
    cache_capacity_ = std::max<std::size_t>(1, options.memory_budget_bytes / std::max<std::size_t>(1, 4 * n_));
    seconds_ = clock.seconds();
    return;
  }
  matrix_.assign(n_ * n_, std::numeric_limits<float>::infinity());
  if (method_ == ApspMethod::floyd_warshall) {
    for (NodeId i = 0; i < n_; ++i) {
      float* row = matrix_.data() + std::size_t(i) * n_;
      row[i] = 0.0f;
      const auto nb = roadmap.neighbors(i);
      const auto w = roadmap.neighbor_weights(i);
      for (std::size_t k = 0; k < nb.size(); ++k) row[nb[k]] = std::min(row[nb[k]], w[k]);
    }
    kernels::floyd_warshall(matrix_.data(), n_, n_);
  } else {
    // Why reusing rows is exact: take any shortest path from s to v and its
    // first node u whose row is complete. The nodes before u are expanded as in
    // plain Dijkstra, so u is popped with its exact cost and the row pass sets
    // dist[v] <= d(s, u) + d(u, v) = d(s, v). Without such a u the whole path is
    // expanded as in plain Dijkstra. A node lowered by a row pass but not pushed
    // lies on a shortest path through a complete node, which covers its successors.
    //
    // Sources run in a scattered order: finished rows then surround every
    // later source. (Following the node numbering would leave them on one side
    // for roadmaps numbered in growth order, and cost several times more.)
    const kernels::CsrView g = csr_view(roadmap);
    std::vector<std::uint8_t> complete(n_, 0);
    const std::vector<NodeId> order = scattered_order(n_);
    tbb::enumerable_thread_specific<kernels::DijkstraWorkspace> workspaces;
    for (std::size_t begin = 0; begin < n_; begin += kSourcesPerRound) {
      const std::size_t end = std::min(n_, begin + kSourcesPerRound);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        auto& ws = workspaces.local();
        for (std::size_t k = r.begin(); k < r.end(); ++k) {
          const NodeId s = order[k];
          kernels::dijkstra_reusing_rows(g, s, matrix_.data() + std::size_t(s) * n_, ws, complete.data(),
                                         matrix_.data(), n_);
        }
      });
      for (std::size_t k = begin; k < end; ++k) complete[order[k]] = 1;
    }
  }
  seconds_ = clock.seconds();
}

std::shared_ptr<const std::vector<float>> TravelCosts::compute_row(NodeId a) const {
  {
    std::lock_guard lock(cache_mutex_);
    if (auto it = cache_.find(a); it != cache_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second.second);
      return it->second.first;
    }
  }
  auto row = std::make_shared<std::vector<float>>(n_);
  kernels::DijkstraWorkspace ws;
  kernels::dijkstra(csr_view(roadmap_), a, row->data(), ws);
  std::lock_guard lock(cache_mutex_);
  if (auto it = cache_.find(a); it != cache_.end()) return it->second.first;  // another thread won
  lru_.push_front(a);
  cache_.emplace(a, std::make_pair(row, lru_.begin()));
  while (cache_.size() > cache_capacity_) {
    cache_.erase(lru_.back());
    lru_.pop_back();
  }
  return row;
}

CostRow TravelCosts::row(NodeId a) const {
  if (a >= n_) throw Error("travel costs: node " + std::to_string(a) + " out of range");
  if (dense()) return CostRow({matrix_.data() + std::size_t(a) * n_, n_}, nullptr);
  auto owner = compute_row(a);
  return CostRow({owner->data(), owner->size()}, owner);
}

float TravelCosts::cost(NodeId a, NodeId b) const {
  if (a >= n_ || b >= n_) throw Error("travel costs: node out of range");
  if (dense()) return matrix_[std::size_t(a) * n_ + b];
  return (*compute_row(a))[b];
}

void TravelCosts::submatrix(std::span<const NodeId> nodes, float* out) const {
  const std::size_t k = nodes.size();
  for (std::size_t i = 0; i < k; ++i) {
    const CostRow r = row(nodes[i]);
    for (std::size_t j = 0; j < k; ++j) out[i * k + j] = r[nodes[j]];
  }
}

std::vector<NodeId> TravelCosts::path(NodeId a, NodeId b) const {
  if (a >= n_ || b >= n_) throw Error("travel costs: node out of range");
  if (a == b) return {a};
  constexpr float inf = std::numeric_limits<float>::infinity();
  const CostRow from_a = row(a);
  if (from_a[b] == inf) return {};
  // Walk back from b along neighbours whose cost from a strictly decreases.
  std::vector<NodeId> reversed{b};
  NodeId x = b;
  bool ok = true;
  for (std::size_t guard = 0; x != a && guard <= n_; ++guard) {
    const auto nb = roadmap_.neighbors(x);
    const auto w = roadmap_.neighbor_weights(x);
    NodeId best = x;
    float best_cost = inf;
    for (std::size_t k = 0; k < nb.size(); ++k) {
      const float c = from_a[nb[k]] + w[k];
      if (from_a[nb[k]] < from_a[x] && c < best_cost) {
        best_cost = c;
        best = nb[k];
      }
    }
    if (best == x) {
      ok = false;
      break;
    }
    x = best;
    reversed.push_back(x);
  }
  if (ok && x == a) return {reversed.rbegin(), reversed.rend()};
  // Fallback: an exact Dijkstra with predecessors (zero-length edges, rounding).
  std::vector<float> dist(n_);
  std::vector<std::uint32_t> pred(n_);
  kernels::DijkstraWorkspace ws;
  kernels::dijkstra(csr_view(roadmap_), a, dist.data(), ws, pred.data());
  std::vector<NodeId> out;
  for (NodeId v = b; v != std::numeric_limits<std::uint32_t>::max(); v = pred[v]) out.push_back(v);
  return {out.rbegin(), out.rend()};
}

std::size_t TravelCosts::memory_bytes() const {
  if (dense()) return matrix_.size() * sizeof(float);
  std::lock_guard lock(cache_mutex_);
  return cache_.size() * n_ * sizeof(float);
}

}  // namespace taws
