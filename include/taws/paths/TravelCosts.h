#pragma once
// All-pairs shortest-path travel costs over a roadmap, computed once and shared
// read-only. Within the memory budget the whole matrix is held (4 N^2 bytes);
// beyond it rows are computed on demand and kept in an LRU cache.
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "taws/core/LargeArray.h"
#include "taws/core/StopToken.h"
#include "taws/kernels/Device.h"
#include "taws/roadmap/Roadmap.h"

namespace taws {

enum class ApspMethod { automatic, dijkstra, floyd_warshall };
const char* to_string(ApspMethod m);
ApspMethod parse_apsp_method(const std::string& text);  // throws Error

struct TravelCostOptions {
  ApspMethod method = ApspMethod::automatic;
  // Largest dense matrix held in memory; above it rows are computed on demand.
  std::size_t memory_budget_bytes = std::size_t(4) << 30;
  // Where the dense matrix is computed: cuda runs Floyd–Warshall or the
  // batched rows on the GPU (CPU fallback with a warning if it fails).
  kernels::DeviceKind device = kernels::DeviceKind::cpu;
};

// A row of costs from one node; keeps an on-demand row alive while held.
class CostRow {
 public:
  CostRow() = default;
  CostRow(std::span<const float> values, std::shared_ptr<const std::vector<float>> owner)
      : values_(values), owner_(std::move(owner)) {}
  float operator[](NodeId j) const { return values_[j]; }
  std::span<const float> values() const { return values_; }
  std::size_t size() const { return values_.size(); }

 private:
  std::span<const float> values_;
  std::shared_ptr<const std::vector<float>> owner_;
};

class TravelCosts {
 public:
  // `roadmap` must outlive the result. Throws Interrupted once `stop` says so
  // (checked between sources and between Floyd–Warshall rounds).
  TravelCosts(const Roadmap& roadmap, const TravelCostOptions& options = {}, const StopToken& stop = {});

  std::size_t size() const { return n_; }
  // The roadmap these are the costs of.
  const Roadmap& roadmap() const { return roadmap_; }
  bool dense() const { return !matrix_.empty() || n_ == 0; }
  ApspMethod method() const { return method_; }
  double seconds() const { return seconds_; }
  // Where the matrix was computed (cpu also after a GPU failure, and for on-demand rows).
  kernels::DeviceKind device() const { return device_; }

  // Cost from a to b (+inf when unreachable). Thread-safe.
  float cost(NodeId a, NodeId b) const;
  CostRow row(NodeId a) const;
  // The K x K costs between `nodes`, row-major, into out (K*K floats).
  void submatrix(std::span<const NodeId> nodes, float* out) const;
  // Node sequence of a shortest path from a to b (both included); empty when unreachable.
  std::vector<NodeId> path(NodeId a, NodeId b) const;

  // Bytes held now (matrix or cache).
  std::size_t memory_bytes() const;

 private:
  std::shared_ptr<const std::vector<float>> compute_row(NodeId a) const;

  const Roadmap& roadmap_;
  std::size_t n_ = 0;
  ApspMethod method_ = ApspMethod::dijkstra;
  double seconds_ = 0.0;
  kernels::DeviceKind device_ = kernels::DeviceKind::cpu;
  LargeArray<float> matrix_;  // n x n when dense
  // On-demand rows.
  std::size_t cache_capacity_ = 0;
  mutable std::mutex cache_mutex_;
  mutable std::list<NodeId> lru_;
  mutable std::unordered_map<NodeId, std::pair<std::shared_ptr<const std::vector<float>>, std::list<NodeId>::iterator>>
      cache_;
};

}  // namespace taws
