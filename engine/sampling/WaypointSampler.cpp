#include "taws/sampling/WaypointSampler.h"

#include <bit>
#include <cmath>

#include "taws/core/EnumNames.h"
#include "taws/core/Error.h"

namespace taws {

namespace {
constexpr EnumName<ScoredActivities> kScoredActivities[] = {{ScoredActivities::task, "task"},
                                                            {ScoredActivities::all, "all"}};
}  // namespace

const char* to_string(ScoredActivities s) {
  return enum_text<ScoredActivities>(kScoredActivities, s);
}
std::optional<ScoredActivities> parse_scored_activities(std::string_view text) {
  return enum_parse<ScoredActivities>(kScoredActivities, text);
}

FenwickTree::FenwickTree(const std::vector<double>& weights) : tree_(weights.size() + 1, 0.0), weights_(weights) {
  const std::size_t n = weights.size();
  for (std::size_t i = 0; i < n; ++i) {
    tree_[i + 1] += weights[i];
    const std::size_t parent = (i + 1) + ((i + 1) & (~(i + 1) + 1));
    if (parent <= n) tree_[parent] += tree_[i + 1];
  }
  top_bit_ = n ? std::bit_floor(n) : 0;
}

double FenwickTree::total() const {
  double s = 0.0;
  for (std::size_t i = weights_.size(); i > 0; i -= i & (~i + 1)) s += tree_[i];
  return s;
}

void FenwickTree::set(std::size_t i, double w) {
  const double delta = w - weights_[i];
  weights_[i] = w;
  for (std::size_t j = i + 1; j < tree_.size(); j += j & (~j + 1)) tree_[j] += delta;
}

std::size_t FenwickTree::find(double u) const {
  // Binary lifting: the largest prefix whose sum is <= u.
  std::size_t pos = 0;
  for (std::size_t step = top_bit_; step > 0; step >>= 1) {
    const std::size_t next = pos + step;
    if (next < tree_.size() && tree_[next] <= u) {
      pos = next;
      u -= tree_[next];
    }
  }
  // pos is the 0-based index; rounding can land on a zero weight, so move to
  // the nearest positive one.
  std::size_t i = std::min(pos, weights_.size() - 1);
  if (weights_[i] > 0.0) return i;
  for (std::size_t d = 1; d < weights_.size(); ++d) {
    if (i + d < weights_.size() && weights_[i + d] > 0.0) return i + d;
    if (i >= d && weights_[i - d] > 0.0) return i - d;
  }
  return i;
}

WaypointSampler::WaypointSampler(const Roadmap& roadmap, std::vector<double> scores, SamplerOptions options)
    : roadmap_(roadmap), scores_(std::move(scores)), options_(options) {
  if (scores_.size() != roadmap.size()) throw Error("sampler: one score per roadmap node expected");
  if (!(options.suppression >= 0.0 && options.suppression <= 1.0)) {
    throw Error("sampler: suppression: expected a factor in [0, 1]");
  }
  if (!(options.separation_radius >= 0.0) || !std::isfinite(options.separation_radius)) {
    throw Error("sampler: separation_radius: expected a non-negative number");
  }
  std::vector<double> w(scores_.size(), 0.0);
  for (std::size_t i = 0; i < scores_.size(); ++i) {
    if (!(scores_[i] >= 0.0) || !std::isfinite(scores_[i])) throw Error("sampler: scores must be finite and >= 0");
    if (i != roadmap.start() && scores_[i] > 0.0) {
      w[i] = scores_[i];
      ++positive_;
    }
  }
  if (positive_ == 0 && options.uniform_fallback) {
    uniform_ = true;
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = i == roadmap.start() ? 0.0 : 1.0;
    positive_ = w.size() - 1;
  }
  pristine_ = FenwickTree(w);
  if (options.separation_radius > 0.0)
    neighbours_ = std::make_unique<StaticNeighbors>(roadmap.dimension(), roadmap.coords());
}

std::vector<NodeId> WaypointSampler::draw(std::size_t k, Rng& rng) const {
  std::vector<NodeId> out{roadmap_.start()};
  if (positive_ == 0) return out;
  FenwickTree tree = pristine_;
  std::size_t remaining = positive_;
  std::vector<NodeId> near;
  while (out.size() < k + 1 && remaining > 0) {
    const double total = tree.total();
    if (!(total > 0.0)) break;
    const auto node = static_cast<NodeId>(tree.find(rng.uniform() * total));
    if (tree.weight(node) <= 0.0) break;
    out.push_back(node);
    tree.set(node, 0.0);
    --remaining;
    if (neighbours_) {
      neighbours_->within(node, options_.separation_radius, near);
      for (NodeId j : near) {
        const double w = tree.weight(j);
        if (w <= 0.0) continue;
        const double nw = w * options_.suppression;
        tree.set(j, nw);
        if (nw <= 0.0) --remaining;
      }
    }
  }
  return out;
}

}  // namespace taws
