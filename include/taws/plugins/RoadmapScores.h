#pragma once
// Every roadmap node scored by every activity and preference plugin instance,
// computed once per run in parallel node blocks. Activities are stored
// sparsely (only nodes with omega > 0), preferences densely.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "taws/core/StopToken.h"
#include "taws/kernels/Device.h"
#include "taws/plugins/PluginHost.h"
#include "taws/roadmap/Roadmap.h"

namespace taws {

struct ScoredActivity {
  ActivityInstance info;
  std::size_t plugin = 0;  // index into the activity plugins given to compute()
  std::string instance;    // the plugin instance's name
  std::string qualified_id() const { return instance + ":" + info.id; }
};

struct ScoredPreference {
  PreferenceInstance info;
  std::size_t plugin = 0;
};

struct NodeValue {
  NodeId node;
  float value;
};

class RoadmapScores {
 public:
  // Throws Error (naming the plugin) when a plugin fails or returns garbage.
  // Instances that declared host-evaluated primitives (plugin.h) are scored
  // by the host: on the GPU with `device` cuda, the whole roadmap at once
  // (a GPU failure falls back to the CPU with a warning), else on the CPU in
  // node blocks; every other instance through its evaluate. Throws
  // Interrupted once `stop` says so (checked between node blocks).
  static RoadmapScores compute(const Roadmap& roadmap, std::span<const ActivityPlugin* const> activities,
                               std::span<const PreferencePlugin* const> preferences,
                               kernels::DeviceKind device = kernels::DeviceKind::cpu, const StopToken& stop = {});

  std::size_t node_count() const { return nodes_; }
  const std::vector<ScoredActivity>& activities() const { return activities_; }
  const std::vector<ScoredPreference>& preferences() const { return preferences_; }

  // Nodes where activity `a` has omega > 0, ascending by node.
  std::span<const NodeValue> activity_nodes(std::size_t a) const { return activity_nodes_[a]; }
  float omega(std::size_t a, NodeId node) const;
  // f(node) of preference p.
  float preference(std::size_t p, NodeId node) const { return preference_values_[p * nodes_ + node]; }
  // Product over preferences of f(node) (1 with none).
  float preference_product(NodeId node) const { return product_[node]; }
  // Sum over preferences of (1 - f(node)): the penalty per second of dwelling (SPEC Eq. 2).
  float penalty_rate(NodeId node) const { return penalty_rate_[node]; }
  // False when a hard preference is 0 at the node.
  bool may_dwell(NodeId node) const { return dwell_[node] != 0; }

  double seconds() const { return seconds_; }

 private:
  // The per-block sparse activity values (merged in block order, so that the
  // result does not depend on scheduling) and the preference aggregates.
  void gather(std::vector<std::vector<std::vector<NodeValue>>> sparse);

  std::size_t nodes_ = 0;
  std::vector<ScoredActivity> activities_;
  std::vector<ScoredPreference> preferences_;
  std::vector<std::vector<NodeValue>> activity_nodes_;
  std::vector<float> preference_values_;  // preferences x nodes
  std::vector<float> product_;
  std::vector<float> penalty_rate_;
  std::vector<std::uint8_t> dwell_;
  double seconds_ = 0.0;
};

}  // namespace taws
