#pragma once
// A roadmap in compressed sparse row form: node configurations (n-D,
// configuration-major), undirected edges stored in both directions, sorted by
// neighbour, with float motion costs.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace taws {

using NodeId = std::uint32_t;

struct Edge {
  NodeId a;
  NodeId b;
  float weight;
};

// How a roadmap was made; saved with it and printed by `taws roadmap`.
struct RoadmapProvenance {
  std::string strategy;             // "expansion" | "batch" | "loaded" | ...
  std::string parameters;           // canonical "key=value;..." text of the builder's parameters
  std::uint64_t attempts = 0;       // candidates drawn
  std::uint64_t motion_checks = 0;  // straight motions tested
  std::uint64_t point_checks = 0;   // configurations tested
  std::string stop_reason;          // "nodes" | "attempts" | "samples"
  std::string source;               // what it was built on (map file checksum, robot radius, ...)
  double build_seconds = 0.0;
};

class Roadmap {
 public:
  Roadmap() = default;
  // Builds the CSR from an undirected edge list (each edge once, a != b).
  Roadmap(std::size_t dimension, std::vector<double> coords, const std::vector<Edge>& edges, NodeId start);
  // Adopts a CSR as is (used by the file loader, which validates it first).
  static Roadmap from_csr(std::size_t dimension, std::vector<double> coords, std::vector<std::uint64_t> offsets,
                          std::vector<NodeId> targets, std::vector<float> weights, NodeId start);

  std::size_t dimension() const { return dim_; }
  std::size_t size() const { return dim_ ? coords_.size() / dim_ : 0; }
  std::size_t edge_count() const { return targets_.size() / 2; }
  NodeId start() const { return start_; }

  std::span<const double> config(NodeId i) const { return {coords_.data() + std::size_t(i) * dim_, dim_}; }
  double coord(NodeId i, std::size_t d) const { return coords_[std::size_t(i) * dim_ + d]; }
  std::span<const NodeId> neighbors(NodeId i) const {
    return {targets_.data() + offsets_[i], targets_.data() + offsets_[i + 1]};
  }
  std::span<const float> neighbor_weights(NodeId i) const {
    return {weights_.data() + offsets_[i], weights_.data() + offsets_[i + 1]};
  }
  std::size_t degree(NodeId i) const { return offsets_[i + 1] - offsets_[i]; }

  const std::vector<double>& coords() const { return coords_; }
  const std::vector<std::uint64_t>& offsets() const { return offsets_; }
  const std::vector<NodeId>& targets() const { return targets_; }
  const std::vector<float>& weights() const { return weights_; }

  // Each undirected edge once, a < b, in CSR order.
  std::vector<Edge> edges() const;
  // True when every node is reachable from the start.
  bool connected() const;
  // Bytes held by the arrays.
  std::size_t memory_bytes() const;

  RoadmapProvenance provenance;

 private:
  std::size_t dim_ = 0;
  std::vector<double> coords_;
  std::vector<std::uint64_t> offsets_{0};
  std::vector<NodeId> targets_;
  std::vector<float> weights_;
  NodeId start_ = 0;
};

// The sub-roadmap of nodes reachable from `start`, in their original order.
// `old_to_new` (optional) receives the renumbering (UINT32_MAX for dropped nodes).
Roadmap keep_component(std::size_t dimension, const std::vector<double>& coords, const std::vector<Edge>& edges,
                       NodeId start, std::vector<NodeId>* old_to_new = nullptr);

}  // namespace taws
