#include "taws/plugins/RoadmapScores.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>

#include "taws/core/Error.h"
#include "taws/core/Log.h"
#include "taws/core/MemoryBudget.h"
#include "taws/core/Stopwatch.h"
#include "taws/plugins/ScorePrimitives.h"

namespace taws {

namespace {
// Nodes per evaluate call: large enough to amortise the call and the host's
// checks, small enough that blocks spread over threads.
constexpr std::size_t kScoreBlock = 1024;

// Instances with host-evaluated primitives, on the GPU: the whole roadmap in
// one call each, before the blocks (count x n values each). An instance whose
// call fails is left out (scored on the CPU), with a warning.
std::map<const ScoringPlugin*, std::vector<float>> score_on_device(const Roadmap& roadmap,
                                                                   std::span<const ActivityPlugin* const> activities,
                                                                   std::span<const PreferencePlugin* const> preferences,
                                                                   kernels::DeviceKind device) {
  std::map<const ScoringPlugin*, std::vector<float>> on_device;
  const std::size_t n = roadmap.size(), dim = roadmap.dimension();
  if (device != kernels::DeviceKind::cuda || dim < 2 || n == 0) return on_device;
  std::vector<const ScoringPlugin*> all(activities.begin(), activities.end());
  all.insert(all.end(), preferences.begin(), preferences.end());
  std::vector<double> x, y;
  for (const ScoringPlugin* plugin : all) {
    if (!plugin->primitives()) continue;
    if (x.empty()) {
      x.resize(n);
      y.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        x[i] = roadmap.coords()[i * dim];
        y[i] = roadmap.coords()[i * dim + 1];
      }
    }
    std::vector<float> values(plugin->function_count() * n);
    std::string error;
    if (plugin->primitives()->evaluate_cuda(x.data(), y.data(), n, values.data(), n, &error)) {
      on_device.emplace(plugin, std::move(values));
    } else {
      log_warning("scoring '" + plugin->instance_name() + "' on the " + kernels::to_string(device) + " failed (" +
                  error + "); using the CPU");
    }
  }
  return on_device;
}
}  // namespace

void RoadmapScores::gather(std::vector<std::vector<std::vector<NodeValue>>> sparse) {
  const std::size_t n = nodes_, A = activities_.size(), P = preferences_.size();
  activity_nodes_.resize(A);
  for (std::size_t a = 0; a < A; ++a)
    for (auto& block : sparse) activity_nodes_[a].insert(activity_nodes_[a].end(), block[a].begin(), block[a].end());
  product_.assign(n, 1.0f);
  penalty_rate_.assign(n, 0.0f);
  dwell_.assign(n, 1);
  for (std::size_t p = 0; p < P; ++p) {
    const bool hard = preferences_[p].info.hard;
    const float* f = preference_values_.data() + p * n;
    for (std::size_t i = 0; i < n; ++i) {
      product_[i] *= f[i];
      penalty_rate_[i] += 1.0f - f[i];
      if (hard && f[i] <= 0.0f) dwell_[i] = 0;
    }
  }
}

float RoadmapScores::omega(std::size_t a, NodeId node) const {
  const auto& list = activity_nodes_[a];
  const auto it =
      std::lower_bound(list.begin(), list.end(), node, [](const NodeValue& v, NodeId n) { return v.node < n; });
  return it != list.end() && it->node == node ? it->value : 0.0f;
}

RoadmapScores RoadmapScores::compute(const Roadmap& roadmap, std::span<const ActivityPlugin* const> activities,
                                     std::span<const PreferencePlugin* const> preferences, kernels::DeviceKind device,
                                     const StopToken& stop) {
  Stopwatch clock;
  RoadmapScores s;
  const std::size_t n = roadmap.size(), dim = roadmap.dimension();
  s.nodes_ = n;
  for (std::size_t p = 0; p < activities.size(); ++p)
    for (const auto& a : activities[p]->activities()) s.activities_.push_back({a, p, activities[p]->instance_name()});
  for (std::size_t p = 0; p < preferences.size(); ++p)
    for (const auto& f : preferences[p]->preferences()) s.preferences_.push_back({f, p});
  const std::size_t A = s.activities_.size(), P = s.preferences_.size();
  // Every preference value and, at worst, every activity value at every node:
  // refused before allocating when it cannot fit.
  const double score_bytes = double(n) * (double(P) * sizeof(float) + double(A) * sizeof(NodeValue));
  if (const std::string why =
          memory_shortfall(score_bytes, "scoring " + std::to_string(A) + " activities and " + std::to_string(P) +
                                            " preferences at " + std::to_string(n) + " nodes");
      !why.empty()) {
    throw Error("plugins: " + why);
  }
  s.preference_values_.assign(P * n, 1.0f);

  const std::map<const ScoringPlugin*, std::vector<float>> on_device =
      score_on_device(roadmap, activities, preferences, device);
  // out[j * m + i] for all functions of `plugin` at the block's m nodes from `begin`.
  const auto evaluate = [&](const ScoringPlugin& plugin, std::span<const double> configs, std::size_t begin,
                            std::size_t m, float* out) {
    const auto it = on_device.find(&plugin);
    if (it == on_device.end()) return plugin.evaluate(configs, dim, 0, plugin.function_count(), out, m);
    for (std::size_t j = 0; j < plugin.function_count(); ++j)
      std::copy_n(it->second.data() + j * n + begin, m, out + j * m);
  };

  const std::size_t blocks = (n + kScoreBlock - 1) / kScoreBlock;
  // Per block and activity, the nonzero (node, omega); merged in block order so
  // that the result does not depend on scheduling.
  std::vector<std::vector<std::vector<NodeValue>>> sparse(blocks, std::vector<std::vector<NodeValue>>(A));
  tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
    if (stop.stop_requested()) return;
    const std::size_t begin = b * kScoreBlock, end = std::min(n, begin + kScoreBlock), m = end - begin;
    const std::span<const double> configs(roadmap.coords().data() + begin * dim, m * dim);
    std::vector<float> buffer;
    std::size_t first_activity = 0;
    for (const ActivityPlugin* plugin : activities) {
      const std::size_t count = plugin->function_count();
      buffer.resize(count * m);
      evaluate(*plugin, configs, begin, m, buffer.data());
      for (std::size_t j = 0; j < count; ++j) {
        auto& out = sparse[b][first_activity + j];
        for (std::size_t i = 0; i < m; ++i) {
          const float v = buffer[j * m + i];
          if (v > 0.0f) out.push_back({static_cast<NodeId>(begin + i), v});
        }
      }
      first_activity += count;
    }
    std::size_t first_preference = 0;
    for (const PreferencePlugin* plugin : preferences) {
      const std::size_t count = plugin->function_count();
      buffer.resize(count * m);
      evaluate(*plugin, configs, begin, m, buffer.data());
      for (std::size_t j = 0; j < count; ++j) {
        std::copy_n(buffer.data() + j * m, m, s.preference_values_.data() + (first_preference + j) * n + begin);
      }
      first_preference += count;
    }
  });
  stop.throw_if_stopped();
  s.gather(std::move(sparse));
  s.seconds_ = clock.seconds();
  return s;
}

}  // namespace taws
