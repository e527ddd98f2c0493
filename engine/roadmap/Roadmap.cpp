#include "taws/roadmap/Roadmap.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "taws/core/Error.h"

namespace taws {

Roadmap::Roadmap(std::size_t dimension, std::vector<double> coords, const std::vector<Edge>& edges, NodeId start)
    : dim_(dimension), coords_(std::move(coords)), start_(start) {
  if (dim_ == 0 || coords_.size() % dim_ != 0) throw Error("roadmap: coordinates do not match the dimension");
  const std::size_t n = size();
  if (n == 0) throw Error("roadmap: no nodes");
  if (start >= n) throw Error("roadmap: start node out of range");
  offsets_.assign(n + 1, 0);
  for (const Edge& e : edges) {
    if (e.a >= n || e.b >= n || e.a == e.b) throw Error("roadmap: invalid edge");
    ++offsets_[e.a + 1];
    ++offsets_[e.b + 1];
  }
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  targets_.resize(offsets_[n]);
  weights_.resize(offsets_[n]);
  std::vector<std::uint64_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const Edge& e : edges) {
    targets_[fill[e.a]] = e.b;
    weights_[fill[e.a]++] = e.weight;
    targets_[fill[e.b]] = e.a;
    weights_[fill[e.b]++] = e.weight;
  }
  // Sort each adjacency list by neighbour so that the layout is canonical
  // (edges given in (a, b) order arrive sorted already).
  std::vector<std::pair<NodeId, float>> tmp;
  for (std::size_t i = 0; i < n; ++i) {
    const auto b = offsets_[i], e = offsets_[i + 1];
    if (std::is_sorted(targets_.begin() + std::ptrdiff_t(b), targets_.begin() + std::ptrdiff_t(e))) continue;
    tmp.clear();
    for (auto k = b; k < e; ++k) tmp.emplace_back(targets_[k], weights_[k]);
    std::sort(tmp.begin(), tmp.end());
    for (auto k = b; k < e; ++k) {
      targets_[k] = tmp[k - b].first;
      weights_[k] = tmp[k - b].second;
    }
  }
}

Roadmap Roadmap::from_csr(std::size_t dimension, std::vector<double> coords, std::vector<std::uint64_t> offsets,
                          std::vector<NodeId> targets, std::vector<float> weights, NodeId start) {
  Roadmap r;
  r.dim_ = dimension;
  r.coords_ = std::move(coords);
  r.offsets_ = std::move(offsets);
  r.targets_ = std::move(targets);
  r.weights_ = std::move(weights);
  r.start_ = start;
  return r;
}

std::vector<Edge> Roadmap::edges() const {
  std::vector<Edge> out;
  out.reserve(edge_count());
  for (NodeId i = 0; i < size(); ++i) {
    for (auto k = offsets_[i]; k < offsets_[i + 1]; ++k) {
      if (targets_[k] > i) out.push_back({i, targets_[k], weights_[k]});
    }
  }
  return out;
}

bool Roadmap::connected() const {
  const std::size_t n = size();
  if (n == 0) return false;
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<NodeId> stack{start_};
  seen[start_] = 1;
  std::size_t count = 1;
  while (!stack.empty()) {
    const NodeId u = stack.back();
    stack.pop_back();
    for (NodeId v : neighbors(u)) {
      if (!seen[v]) {
        seen[v] = 1;
        ++count;
        stack.push_back(v);
      }
    }
  }
  return count == n;
}

std::size_t Roadmap::memory_bytes() const {
  return coords_.size() * sizeof(double) + offsets_.size() * sizeof(std::uint64_t) + targets_.size() * sizeof(NodeId) +
         weights_.size() * sizeof(float);
}

Roadmap keep_component(std::size_t dimension, const std::vector<double>& coords, const std::vector<Edge>& edges,
                       NodeId start, std::vector<NodeId>* old_to_new) {
  const std::size_t n = coords.size() / dimension;
  // Usually everything is reachable: build once and check by a search.
  Roadmap whole(dimension, coords, edges, start);
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<NodeId> stack{start};
  seen[start] = 1;
  while (!stack.empty()) {
    const NodeId u = stack.back();
    stack.pop_back();
    for (NodeId v : whole.neighbors(u)) {
      if (!seen[v]) {
        seen[v] = 1;
        stack.push_back(v);
      }
    }
  }
  std::vector<NodeId> remap(n, std::numeric_limits<NodeId>::max());
  NodeId next = 0;
  for (NodeId i = 0; i < n; ++i)
    if (seen[i]) remap[i] = next++;
  if (next == n) {
    if (old_to_new) *old_to_new = std::move(remap);
    return whole;
  }
  std::vector<double> kept;
  kept.reserve(std::size_t(next) * dimension);
  for (NodeId i = 0; i < n; ++i) {
    if (seen[i]) {
      kept.insert(kept.end(), coords.begin() + std::ptrdiff_t(i * dimension),
                  coords.begin() + std::ptrdiff_t((i + 1) * dimension));
    }
  }
  std::vector<Edge> kept_edges;
  kept_edges.reserve(edges.size());
  for (const Edge& e : edges) {
    if (seen[e.a]) kept_edges.push_back({remap[e.a], remap[e.b], e.weight});
  }
  Roadmap r(dimension, std::move(kept), kept_edges, remap[start]);
  if (old_to_new) *old_to_new = std::move(remap);
  return r;
}

}  // namespace taws
