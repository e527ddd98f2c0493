#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "core/Error.h"
#include "core/Format.h"
#include "core/Interrupt.h"
#include "core/MemoryBudget.h"
#include "core/Random.h"
#include "core/Stopwatch.h"
#include "roadmap/NearestNeighbors.h"
#include "roadmap/RoadmapBuilder.h"
#include "roadmap/StartCheck.h"

namespace taws {

namespace {

// Candidates drawn and tested per block; each block has its own random stream,
// so the samples do not depend on how blocks are spread over threads.
constexpr std::size_t kSampleBlock = 1024;
// Motions tested per parallel task.
constexpr std::size_t kMotionBlock = 1024;
// Below this many nodes the neighbour queries run on the calling thread.
constexpr std::size_t kSerialNodes = 512;

constexpr std::array<unsigned, 32> kPrimes = {2,  3,  5,  7,  11, 13, 17, 19, 23,  29,  31,  37,  41,  43,  47,  53,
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

// Counting sort by the first node, then each (short) bucket by the second.
void sort_pairs(std::vector<std::pair<NodeId, NodeId>>& pairs, std::size_t n) {
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const auto& p : pairs) ++start[p.first + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::pair<NodeId, NodeId>> out(pairs.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const auto& p : pairs) out[fill[p.first]++] = p;
  for (std::size_t i = 0; i < n; ++i) {
    auto b = out.begin() + start[i], e = out.begin() + start[i + 1];
    if (!std::is_sorted(b, e)) std::sort(b, e);
  }
  pairs.swap(out);
}

}  // namespace

const char* to_string(SampleSequence s) { return s == SampleSequence::halton ? "halton" : "uniform"; }
const char* to_string(ConnectRule c) { return c == ConnectRule::radius ? "radius" : "knn"; }

std::string describe(const BatchParams& p) {
  std::ostringstream s;
  s << "nodes=" << p.nodes << ";sampler=" << to_string(p.sampler) << ";connect=" << to_string(p.connect);
  if (p.connect == ConnectRule::k_nearest) s << ";k=" << p.k;
  else s << ";radius=" << format_double(p.radius);
  s << ";seed=" << p.seed;
  return s.str();
}

Roadmap build_batch_roadmap(const CollisionChecker& checker, std::span<const double> start, const BatchParams& p) {
  Stopwatch clock;
  const std::size_t dim = checker.dimension();
  if (p.nodes == 0) throw Error("nodes: expected at least 1");
  if (const std::string why = roadmap_size_problem(p.nodes, dim, p.connect == ConnectRule::k_nearest ? p.k : kRadiusDegreeEstimate); !why.empty()) {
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
  const Bounds& bounds = checker.bounds();

  // 1. Valid samples, start first.
  std::vector<double> coords(start.begin(), start.end());
  coords.reserve(p.nodes * dim);
  std::vector<double> shift(dim);  // Cranley–Patterson rotation of the Halton points
  {
    Rng rng(p.seed);
    for (double& s : shift) s = rng.uniform();
  }
  const std::uint64_t max_draws = std::max<std::uint64_t>(p.nodes, 1) * p.max_draws_per_node;
  std::uint64_t drawn = 0;
  std::size_t have = 1;
  std::uint64_t block_index = 0;
  std::vector<double> block;
  std::vector<std::uint8_t> ok;
  while (have < p.nodes && drawn < max_draws) {
    throw_if_interrupted();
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
      coords.insert(coords.end(), block.begin() + std::ptrdiff_t(i * dim), block.begin() + std::ptrdiff_t((i + 1) * dim));
      ++have;
    }
  }
  const std::size_t n = have;

  // 2. Candidate edges: k nearest (symmetrised, each pair once) or all within a radius.
  StaticNeighbors index(dim, coords, p.connect == ConnectRule::k_nearest ? p.k : 10);
  std::vector<std::pair<NodeId, NodeId>> pairs;
  const auto for_blocks = [&](auto&& body) {
    if (n < kSerialNodes) return body(std::size_t(0), n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
  };
  if (p.connect == ConnectRule::k_nearest) {
    const std::size_t k = p.k;
    std::vector<NodeId> near(n * k);
    std::vector<std::uint32_t> count(n);
    index.all_nearest(k, near.data(), count.data());
    pairs.reserve(n * k);
    for (NodeId i = 0; i < n; ++i) {
      for (std::uint32_t t = 0; t < count[i]; ++t) {
        const NodeId j = near[std::size_t(i) * k + t];
        // Emit {i, j} once: from the smaller end when both list each other.
        const NodeId* rj = near.data() + std::size_t(j) * k;
        const bool mutual = std::binary_search(rj, rj + count[j], i);
        if (j > i || !mutual) pairs.emplace_back(std::min(i, j), std::max(i, j));
      }
    }
  } else {
    std::vector<std::vector<NodeId>> near(n);
    for_blocks([&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) index.within(NodeId(i), p.radius, near[i]);
    });
    for (NodeId i = 0; i < n; ++i)
      for (NodeId j : near[i])
        if (j > i) pairs.emplace_back(i, j);
  }
  sort_pairs(pairs, n);  // (a, b) order lets the CSR skip per-node sorting

  // 3. Motion checks in parallel blocks.
  std::vector<std::uint8_t> valid(pairs.size());
  // A back end may want larger batches (the GPU): then fewer, larger blocks.
  const std::size_t motion_block = std::max(kMotionBlock, checker.preferred_motion_batch());
  const std::size_t motion_blocks = (pairs.size() + motion_block - 1) / motion_block;
  const auto check_block = [&](std::size_t b) {
    if (interrupt_requested()) return;  // the builder throws below
    const std::size_t begin = b * motion_block, end = std::min(pairs.size(), begin + motion_block);
    std::vector<double> from((end - begin) * dim), to((end - begin) * dim);
    for (std::size_t e = begin; e < end; ++e) {
      std::copy_n(coords.data() + std::size_t(pairs[e].first) * dim, dim, from.data() + (e - begin) * dim);
      std::copy_n(coords.data() + std::size_t(pairs[e].second) * dim, dim, to.data() + (e - begin) * dim);
    }
    checker.check_motions(from, to, {valid.data() + begin, end - begin});
  };
  if (motion_blocks <= 1) {
    for (std::size_t b = 0; b < motion_blocks; ++b) check_block(b);
  } else {
    tbb::parallel_for(std::size_t(0), motion_blocks, check_block);
  }
  throw_if_interrupted();
  std::vector<Edge> edges;
  edges.reserve(pairs.size());
  for (std::size_t e = 0; e < pairs.size(); ++e) {
    if (!valid[e]) continue;
    const auto [a, b] = pairs[e];
    edges.push_back({a, b,
                     static_cast<float>(checker.distance(coords.data() + std::size_t(a) * dim,
                                                         coords.data() + std::size_t(b) * dim))});
  }

  // 4. The start's component.
  Roadmap roadmap = keep_component(dim, coords, edges, 0);
  roadmap.provenance.strategy = "batch";
  roadmap.provenance.parameters = describe(p);
  roadmap.provenance.attempts = drawn;
  roadmap.provenance.point_checks = drawn;
  roadmap.provenance.motion_checks = pairs.size();
  roadmap.provenance.stop_reason = n >= p.nodes ? "samples" : "attempts";
  roadmap.provenance.build_seconds = clock.seconds();
  return roadmap;
}

}  // namespace taws
