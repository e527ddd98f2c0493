#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <sstream>

#include "core/Scratch.h"
#include "taws/core/EnumNames.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/MemoryBudget.h"
#include "taws/core/Random.h"
#include "taws/core/Stopwatch.h"
#include "taws/roadmap/NearestNeighbors.h"
#include "taws/roadmap/RoadmapBuilder.h"
#include "taws/roadmap/StartCheck.h"

namespace taws {

namespace {

// Candidates drawn and tested per block; each block has its own random stream,
// so the samples do not depend on how blocks are spread over threads.
constexpr std::size_t kSampleBlock = 1024;
// Motions tested per parallel task.
constexpr std::size_t kMotionBlock = 1024;
// Below this many nodes the neighbour queries run on the calling thread.
constexpr std::size_t kSerialNodes = 512;

constexpr std::array<unsigned, 32> kPrimes = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29,  31,  37,  41,  43,  47,  53,
                                              59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};

double radical_inverse(std::uint64_t i, unsigned base) {
  const double inv = 1.0 / base;
  double f = inv, r = 0.0;
  while (i > 0) {
    r += f * double(i % base);
    i /= base;
    f *= inv;
  }
  return r;
}

}  // namespace

namespace {
constexpr EnumName<SampleSequence> kSequences[] = {{SampleSequence::uniform, "uniform"},
                                                   {SampleSequence::halton, "halton"}};
constexpr EnumName<ConnectRule> kConnectRules[] = {{ConnectRule::k_nearest, "knn"}, {ConnectRule::radius, "radius"}};
constexpr EnumName<RoadmapStrategy> kStrategies[] = {{RoadmapStrategy::expansion, "expansion"},
                                                     {RoadmapStrategy::batch, "batch"}};
}  // namespace

const char* to_string(SampleSequence s) {
  return enum_text<SampleSequence>(kSequences, s);
}
const char* to_string(ConnectRule c) {
  return enum_text<ConnectRule>(kConnectRules, c);
}
const char* to_string(RoadmapStrategy s) {
  return enum_text<RoadmapStrategy>(kStrategies, s);
}
std::optional<SampleSequence> parse_sample_sequence(std::string_view t) {
  return enum_parse<SampleSequence>(kSequences, t);
}
std::optional<ConnectRule> parse_connect_rule(std::string_view t) {
  return enum_parse<ConnectRule>(kConnectRules, t);
}
std::optional<RoadmapStrategy> parse_roadmap_strategy(std::string_view t) {
  return enum_parse<RoadmapStrategy>(kStrategies, t);
}

Roadmap build_roadmap(const CollisionChecker& checker, std::span<const double> start, const RoadmapOptions& o,
                      const StopToken& stop) {
  return o.strategy == RoadmapStrategy::expansion ? build_expansion_roadmap(checker, start, o.expansion, stop)
                                                  : build_batch_roadmap(checker, start, o.batch, stop);
}

std::string describe(const RoadmapOptions& o) {
  return o.strategy == RoadmapStrategy::expansion ? describe(o.expansion) : describe(o.batch);
}

std::string describe(const BatchParams& p) {
  std::ostringstream s;
  s << "nodes=" << p.nodes << ";sampler=" << to_string(p.sampler) << ";connect=" << to_string(p.connect);
  if (p.connect == ConnectRule::k_nearest)
    s << ";k=" << p.k;
  else
    s << ";radius=" << format_double(p.radius);
  s << ";seed=" << p.seed;
  return s.str();
}

namespace {

void check_batch_params(const CollisionChecker& checker, std::span<const double> start, const BatchParams& p) {
  const std::size_t dim = checker.dimension();
  if (p.nodes == 0) throw Error("nodes: expected at least 1");
  if (const std::string why = roadmap_size_problem(
          p.nodes, dim,
          p.connect == ConnectRule::k_nearest ? std::min<std::uint64_t>(p.k, p.nodes) : kRadiusDegreeEstimate);
      !why.empty()) {
    throw Error("nodes: " + why);
  }
  if (p.connect == ConnectRule::k_nearest && p.k == 0) throw Error("k: expected at least 1");
  if (p.connect == ConnectRule::radius && (!(p.radius > 0.0) || !std::isfinite(p.radius))) {
    throw Error("connect_radius: expected a positive number");
  }
  if (p.sampler == SampleSequence::halton && dim > kPrimes.size()) {
    throw Error("sampler: halton supports up to " + std::to_string(kPrimes.size()) + " dimensions");
  }
  require_valid_start(checker, start);
}

struct SampleCount {
  std::uint64_t drawn = 0;  // candidates drawn and tested
  std::size_t have = 0;     // nodes, the start included
};

// Valid samples appended to `coords` (which holds the start) until there are
// p.nodes or the draws run out.
SampleCount draw_samples(const CollisionChecker& checker, const BatchParams& p, const StopToken& stop,
                         std::vector<double>& coords) {
  const std::size_t dim = checker.dimension();
  const Bounds& bounds = checker.bounds();
  std::vector<double> shift(dim);  // Cranley–Patterson rotation of the Halton points
  {
    Rng rng(p.seed);
    for (double& s : shift) s = rng.uniform();
  }
  const std::uint64_t max_draws = std::max<std::uint64_t>(p.nodes, 1) * p.max_draws_per_node;
  std::uint64_t drawn = 0;
  std::size_t have = 1;
  std::uint64_t block_index = 0;
  ScratchVector<double> block;
  ScratchVector<std::uint8_t> ok;
  while (have < p.nodes && drawn < max_draws) {
    stop.throw_if_stopped();
    // Draw several blocks per round so that large requests use all threads.
    const std::size_t need = p.nodes - have;
    // About twice what is needed: most maps are at least half free.
    const std::size_t blocks = std::clamp<std::size_t>(2 * need / kSampleBlock + 1, 1, 256);
    const std::size_t count = blocks * kSampleBlock;
    block.resize(count * dim);
    ok.resize(count);
    const std::uint64_t first_block = block_index;
    const std::uint64_t first_draw = drawn;
    tbb::parallel_for(std::size_t(0), blocks, [&](std::size_t b) {
      double* out = block.data() + b * kSampleBlock * dim;
      if (p.sampler == SampleSequence::uniform) {
        Rng rng = Rng::stream(p.seed, first_block + b);
        for (std::size_t i = 0; i < kSampleBlock; ++i)
          for (std::size_t d = 0; d < dim; ++d) out[i * dim + d] = rng.uniform(bounds.lower[d], bounds.upper[d]);
      } else {
        for (std::size_t i = 0; i < kSampleBlock; ++i) {
          const std::uint64_t index = first_draw + b * kSampleBlock + i + 1;
          for (std::size_t d = 0; d < dim; ++d) {
            double u = radical_inverse(index, kPrimes[d]) + shift[d];
            if (u >= 1.0) u -= 1.0;
            out[i * dim + d] = bounds.lower[d] + u * (bounds.upper[d] - bounds.lower[d]);
          }
        }
      }
      checker.check_points({out, kSampleBlock * dim}, {ok.data() + b * kSampleBlock, kSampleBlock});
    });
    block_index += blocks;
    drawn += count;
    for (std::size_t i = 0; i < count && have < p.nodes; ++i) {
      if (!ok[i]) continue;
      for (std::size_t d = 0; d < dim; ++d) coords.push_back(block[i * dim + d]);
      ++have;
    }
  }
  return {drawn, have};
}

// body(begin, end) over [0, count): on the calling thread for small counts, else in parallel blocks.
template <class Body>
void for_blocks(std::size_t count, std::size_t grain, Body&& body) {
  if (count < kSerialNodes) return body(std::size_t(0), count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

// Node i's candidates: lists[i * k ..] (k nearest, nearest first) or within[i] (ascending).
struct CandidateLists {
  ScratchVector<NodeId> lists;
  ScratchVector<std::uint32_t> list_size;
  std::size_t stride = 0;
  std::vector<std::vector<NodeId>> within;

  const NodeId* list_of(std::size_t i) const { return stride ? lists.data() + i * stride : within[i].data(); }
};

CandidateLists candidate_lists(const StaticNeighbors& index, std::size_t n, const BatchParams& p,
                               const StopToken& stop) {
  CandidateLists c;
  c.list_size.resize(n);
  if (p.connect == ConnectRule::k_nearest) {
    // No point has more than n - 1 neighbours: a k above that must not size n x k lists.
    c.stride = std::max<std::size_t>(1, std::min<std::size_t>(p.k, n > 0 ? n - 1 : 0));
    c.lists.resize(n * c.stride, std::numeric_limits<NodeId>::max());
    index.all_nearest(c.stride, c.lists.data(), c.list_size.data(), stop);  // throws once stopped
  } else {
    c.within.resize(n);
    for_blocks(n, 256, [&](std::size_t b, std::size_t e) {
      if (stop.stop_requested()) return;  // thrown below
      for (std::size_t i = b; i < e; ++i) {
        index.within(NodeId(i), p.radius, c.within[i]);
        c.list_size[i] = std::uint32_t(c.within[i].size());
      }
    });
    stop.throw_if_stopped();
  }
  return c;
}

// Candidate edges {a < b} from the lists, grouped by the node that lists them.
// Node i emits {i, j} for a listed j > i, and for a listed j < i that does
// not list i back (mutual pairs come from the smaller end; radius lists are
// mutual). One pass marks what each node emits; the lists are short, so a
// branch-free scan over the whole of j's list (unused entries hold a
// sentinel) beats a search.
ScratchVector<std::pair<NodeId, NodeId>> candidate_pairs(const CandidateLists& c, std::size_t n,
                                                         const StopToken& stop) {
  const std::size_t stride = c.stride;
  ScratchVector<std::uint8_t> emits(stride ? n * stride : 0);
  ScratchVector<std::uint64_t> pair_begin(n + 1, 0);
  for_blocks(n, 512, [&](std::size_t b, std::size_t e) {
    if (stop.stop_requested()) return;  // thrown below
    // Locals, not captures: the byte stores below could otherwise alias them.
    const NodeId* const all = c.lists.data();
    const std::uint32_t* const sizes = c.list_size.data();
    const std::size_t k = stride;
    for (std::size_t i = b; i < e; ++i) {
      const NodeId* li = c.list_of(i);
      const auto self = NodeId(i);
      std::uint64_t count = 0;
      if (k) {
        std::uint8_t* mark = emits.data() + i * k;
        for (std::uint32_t t = 0; t < sizes[i]; ++t) {
          const NodeId j = li[t];
          const NodeId* rj = all + std::size_t(j) * k;
          std::uint32_t back = 0;
          for (std::size_t u = 0; u < k; ++u) back |= std::uint32_t(rj[u] == self);
          const std::uint8_t emit = std::uint8_t((j > self) | (back == 0));
          mark[t] = emit;
          count += emit;
        }
      } else {
        for (std::uint32_t t = 0; t < sizes[i]; ++t) count += li[t] > self;
      }
      pair_begin[i + 1] = count;
    }
  });
  stop.throw_if_stopped();  // between the heavy stages: a large build stops within a stage
  for (std::size_t i = 0; i < n; ++i) pair_begin[i + 1] += pair_begin[i];
  ScratchVector<std::pair<NodeId, NodeId>> pairs(pair_begin[n]);
  for_blocks(n, 512, [&](std::size_t b, std::size_t e) {
    if (stop.stop_requested()) return;  // the motion checks skip too, and the builder throws after them
    for (std::size_t i = b; i < e; ++i) {
      const NodeId* li = c.list_of(i);
      std::uint64_t at = pair_begin[i];
      for (std::uint32_t t = 0; t < c.list_size[i]; ++t) {
        const NodeId j = li[t];
        const bool emit = stride ? emits[i * stride + t] != 0 : j > i;
        if (emit) pairs[at++] = {std::min(NodeId(i), j), std::max(NodeId(i), j)};
      }
    }
  });
  return pairs;
}

// Motion checks and edge costs of the pairs in parallel blocks; the caller throws once stopped.
void check_pair_motions(const CollisionChecker& checker, const std::vector<double>& coords,
                        const ScratchVector<std::pair<NodeId, NodeId>>& pairs, const StopToken& stop,
                        ScratchVector<std::uint8_t>& valid, ScratchVector<float>& cost) {
  const std::size_t dim = checker.dimension();
  // A back end may want larger batches (the GPU): then fewer, larger blocks.
  const std::size_t motion_block = std::max(kMotionBlock, checker.preferred_motion_batch());
  const std::size_t motion_blocks = (pairs.size() + motion_block - 1) / motion_block;
  const auto check_block = [&](std::size_t b) {
    if (stop.stop_requested()) return;  // the builder throws below
    const std::size_t begin = b * motion_block, end = std::min(pairs.size(), begin + motion_block);
    thread_local std::vector<double> from, to;  // reused: no clearing, every entry is written
    from.resize((end - begin) * dim);
    to.resize((end - begin) * dim);
    const double* const xs = coords.data();
    double* const f = from.data();
    double* const t = to.data();
    if (dim == 2) {  // the common case, without a copy call per coordinate pair
      for (std::size_t e = begin; e < end; ++e) {
        const std::size_t a = std::size_t(pairs[e].first) * 2, z = std::size_t(pairs[e].second) * 2,
                          o = (e - begin) * 2;
        f[o] = xs[a];
        f[o + 1] = xs[a + 1];
        t[o] = xs[z];
        t[o + 1] = xs[z + 1];
      }
    } else {
      for (std::size_t e = begin; e < end; ++e) {
        std::copy_n(xs + std::size_t(pairs[e].first) * dim, dim, f + (e - begin) * dim);
        std::copy_n(xs + std::size_t(pairs[e].second) * dim, dim, t + (e - begin) * dim);
      }
    }
    const std::span<const double> fs{f, (end - begin) * dim}, ts{t, (end - begin) * dim};
    checker.check_motions(fs, ts, {valid.data() + begin, end - begin});
    checker.motion_costs(fs, ts, {valid.data() + begin, end - begin}, {cost.data() + begin, end - begin});
  };
  if (motion_blocks <= 1) {
    for (std::size_t b = 0; b < motion_blocks; ++b) check_block(b);
  } else {
    tbb::parallel_for(std::size_t(0), motion_blocks, check_block);
  }
}

struct Csr {
  std::vector<std::uint64_t> offsets;
  std::vector<NodeId> targets;
  std::vector<float> weights;
};

// The CSR straight from the valid pairs, each adjacency sorted by
// neighbour (the canonical layout): fill rows in pair order, then rebuild
// them by visiting the rows in ascending order and appending each row's
// node to its neighbours' rows (a transpose: ascending without a sort).
Csr csr_from_pairs(std::size_t n, const ScratchVector<std::pair<NodeId, NodeId>>& pairs,
                   const ScratchVector<std::uint8_t>& valid, const ScratchVector<float>& cost) {
  Csr g;
  std::vector<std::uint64_t>& offsets = g.offsets;
  offsets.assign(n + 1, 0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!valid[k]) continue;
    ++offsets[pairs[k].first + 1];
    ++offsets[pairs[k].second + 1];
  }
  for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
  g.targets.resize(offsets[n]);
  g.weights.resize(offsets[n]);
  ScratchVector<NodeId> unsorted(offsets[n]);
  ScratchVector<float> unsorted_weights(offsets[n]);
  ScratchVector<std::uint64_t> fill(offsets.begin(), offsets.end() - 1);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!valid[k]) continue;
    const auto [u, v] = pairs[k];
    unsorted[fill[u]] = v;
    unsorted_weights[fill[u]++] = cost[k];
    unsorted[fill[v]] = u;
    unsorted_weights[fill[v]++] = cost[k];
  }
  std::copy(offsets.begin(), offsets.end() - 1, fill.begin());
  for (std::size_t v = 0; v < n; ++v) {
    for (std::uint64_t x = offsets[v]; x < offsets[v + 1]; ++x) {
      const NodeId u = unsorted[x];
      g.targets[fill[u]] = NodeId(v);
      g.weights[fill[u]++] = unsorted_weights[x];
    }
  }
  return g;
}

}  // namespace

Roadmap build_batch_roadmap(const CollisionChecker& checker, std::span<const double> start, const BatchParams& p,
                            const StopToken& stop) {
  Stopwatch clock;
  const std::size_t dim = checker.dimension();
  check_batch_params(checker, start, p);

  // 1. Valid samples, start first.
  std::vector<double> coords(start.begin(), start.end());
  coords.reserve(p.nodes * dim);
  const auto [drawn, n] = draw_samples(checker, p, stop, coords);

  // 2. Candidate edges {a < b}: k nearest (symmetrised, each pair once) or all
  // within a radius, grouped by the node that lists them. The heavy stages are
  // parallel over nodes or pairs; each leaves the same result for any thread count.
  StaticNeighbors index(dim, coords,
                        p.connect == ConnectRule::k_nearest ? std::min<std::size_t>(p.k, coords.size() / dim) : 10);
  ScratchVector<std::pair<NodeId, NodeId>> pairs;
  {
    const CandidateLists lists = candidate_lists(index, n, p, stop);
    pairs = candidate_pairs(lists, n, stop);
  }

  // 3. Motion checks and edge costs in parallel blocks.
  ScratchVector<std::uint8_t> valid(pairs.size());
  ScratchVector<float> cost(pairs.size());
  check_pair_motions(checker, coords, pairs, stop, valid, cost);
  stop.throw_if_stopped();

  // 4. The CSR, each adjacency sorted by neighbour.
  Csr csr = csr_from_pairs(n, pairs, valid, cost);
  const std::size_t motion_checks = pairs.size();
  pairs = {};

  // 5. The start's component (usually all of it).
  Roadmap whole = Roadmap::from_csr(dim, std::move(coords), std::move(csr.offsets), std::move(csr.targets),
                                    std::move(csr.weights), 0);
  Roadmap roadmap = whole.connected() ? std::move(whole) : keep_component(dim, whole.coords(), whole.edges(), 0);
  roadmap.provenance.strategy = "batch";
  roadmap.provenance.parameters = describe(p);
  roadmap.provenance.attempts = drawn;
  roadmap.provenance.point_checks = drawn;
  roadmap.provenance.motion_checks = motion_checks;
  roadmap.provenance.stop_reason = n >= p.nodes ? "samples" : "attempts";
  roadmap.provenance.build_seconds = clock.seconds();
  return roadmap;
}

}  // namespace taws
