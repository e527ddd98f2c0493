#include <cmath>
#include <sstream>

#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/MemoryBudget.h"
#include "taws/core/Random.h"
#include "taws/core/Stopwatch.h"
#include "taws/roadmap/NearestNeighbors.h"
#include "taws/roadmap/RoadmapBuilder.h"
#include "taws/roadmap/StartCheck.h"

namespace taws {

std::string describe(const ExpansionParams& p) {
  std::ostringstream s;
  s << "nodes=" << p.nodes << ";casting_distance=" << format_double(p.casting_distance)
    << ";min_separation=" << format_double(p.min_separation) << ";connect_radius=" << format_double(p.connect_radius)
    << ";attempts=" << p.attempts << ";seed=" << p.seed;
  return s.str();
}

Roadmap build_expansion_roadmap(const CollisionChecker& checker, std::span<const double> start,
                                const ExpansionParams& p, const StopToken& stop) {
  Stopwatch clock;
  const std::size_t dim = checker.dimension();
  if (p.nodes == 0) throw Error("nodes: expected at least 1");
  if (const std::string why = roadmap_size_problem(p.nodes, dim, kRadiusDegreeEstimate); !why.empty()) {
    throw Error("nodes: " + why);
  }
  if (!(p.casting_distance > 0.0) || !std::isfinite(p.casting_distance)) {
    throw Error("casting_distance: expected a positive number");
  }
  if (!(p.min_separation >= 0.0) || !std::isfinite(p.min_separation)) {
    throw Error("min_separation: expected a non-negative number");
  }
  if (!(p.connect_radius > 0.0) || !std::isfinite(p.connect_radius)) {
    throw Error("connect_radius: expected a positive number");
  }
  require_valid_start(checker, start);

  const Bounds& bounds = checker.bounds();
  std::vector<double> coords(start.begin(), start.end());
  coords.reserve(std::min<std::size_t>(p.nodes, 1 << 20) * dim);
  std::vector<Edge> edges;
  IncrementalNeighbors index(dim, bounds, p.min_separation > 0.0 ? p.min_separation : p.connect_radius, coords);
  index.add(0);

  Rng rng(p.seed);
  std::vector<double> target(dim), candidate(dim), from, to;
  std::vector<NodeId> near;
  std::vector<std::uint8_t> ok;
  std::uint64_t attempts = 0, point_checks = 0, motion_checks = 0;
  std::size_t n = 1;
  // Attempts between checks for an interrupt.
  constexpr std::uint64_t kInterruptStride = 4096;
  while (n < p.nodes && attempts < p.attempts) {
    if (++attempts % kInterruptStride == 0) stop.throw_if_stopped();
    const auto parent = static_cast<NodeId>(rng.below(n));
    const double* base = coords.data() + std::size_t(parent) * dim;
    // Steer from the parent towards a uniform point, at most casting_distance.
    double len2 = 0.0;
    for (std::size_t d = 0; d < dim; ++d) {
      target[d] = rng.uniform(bounds.lower[d], bounds.upper[d]);
      len2 += (target[d] - base[d]) * (target[d] - base[d]);
    }
    if (!(len2 > 0.0)) continue;
    const double len = std::sqrt(len2);
    const double scale = len > p.casting_distance ? p.casting_distance / len : 1.0;
    for (std::size_t d = 0; d < dim; ++d) candidate[d] = base[d] + (target[d] - base[d]) * scale;

    if (p.min_separation > 0.0 && index.any_within(candidate.data(), p.min_separation)) continue;
    ++point_checks;
    if (!checker.point_valid(candidate.data())) continue;

    index.within(candidate.data(), p.connect_radius, near);
    if (near.empty()) continue;
    from.resize(near.size() * dim);
    to.resize(near.size() * dim);
    ok.resize(near.size());
    for (std::size_t j = 0; j < near.size(); ++j) {
      std::copy(candidate.begin(), candidate.end(), from.begin() + std::ptrdiff_t(j * dim));
      const double* q = coords.data() + std::size_t(near[j]) * dim;
      std::copy(q, q + dim, to.begin() + std::ptrdiff_t(j * dim));
    }
    checker.check_motions(from, to, ok);
    motion_checks += near.size();
    const auto id = static_cast<NodeId>(n);
    bool connected = false;
    for (std::size_t j = 0; j < near.size(); ++j) {
      if (!ok[j]) continue;
      const double* q = coords.data() + std::size_t(near[j]) * dim;
      edges.push_back({near[j], id, static_cast<float>(checker.distance(candidate.data(), q))});
      connected = true;
    }
    if (!connected) continue;
    coords.insert(coords.end(), candidate.begin(), candidate.end());
    index.add(id);
    ++n;
  }

  Roadmap roadmap(dim, std::move(coords), edges, 0);
  roadmap.provenance.strategy = "expansion";
  roadmap.provenance.parameters = describe(p);
  roadmap.provenance.attempts = attempts;
  roadmap.provenance.point_checks = point_checks;
  roadmap.provenance.motion_checks = motion_checks;
  roadmap.provenance.stop_reason = n >= p.nodes ? "nodes" : "attempts";
  roadmap.provenance.build_seconds = clock.seconds();
  return roadmap;
}

}  // namespace taws
