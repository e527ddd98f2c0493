#include "taws/roadmap/NearestNeighbors.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

#include <tbb/parallel_for.h>

#include "core/Scratch.h"
#include "taws/core/Error.h"

namespace taws {

namespace {

// floor(v) clamped to [0, last], in floating point before the conversion: a
// huge radius or coordinate (1e19) must give the last cell, not an
// out-of-range conversion (undefined; in practice INT64_MIN, clamped to 0).
std::int64_t cell_floor(double v, std::int64_t last) {
  if (!(v > 0.0)) return 0;  // NaN too
  if (v >= static_cast<double>(last)) return last;
  return std::min<std::int64_t>(static_cast<std::int64_t>(std::floor(v)), last);
}

// Adaptor letting nanoflann read the configuration-major array in place.
struct CoordsAdaptor {
  const std::vector<double>* coords;
  std::size_t dim;
  std::size_t kdtree_get_point_count() const { return coords->size() / dim; }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*coords)[i * dim + d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using DynamicTree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, CoordsAdaptor>,
                                                               CoordsAdaptor, -1, NodeId>;
using StaticTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CoordsAdaptor>, CoordsAdaptor, -1, NodeId>;

// Upper bound on grid cells; a coarser cell is used beyond it.
constexpr double kMaxGridCells = 1 << 24;

inline double sq_dist(const double* a, const double* b, std::size_t dim) {
  double s = 0.0;
  for (std::size_t d = 0; d < dim; ++d) {
    const double t = a[d] - b[d];
    s += t * t;
  }
  return s;
}

}  // namespace

class IncrementalNeighbors::Impl {
 public:
  Impl(std::size_t dim, const Bounds& bounds, double cell, const std::vector<double>& coords)
      : dim_(dim), coords_(coords), adaptor_{&coords, dim} {
    if (dim <= 3) {
      double cells = 1.0;
      cell_ = cell > 0.0 ? cell : 1.0;
      for (std::size_t d = 0; d < dim; ++d) {
        const double extent = std::max(bounds.upper[d] - bounds.lower[d], 1e-12);
        cells *= std::ceil(extent / cell_) + 1.0;
      }
      if (cells > kMaxGridCells) cell_ *= std::pow(cells / kMaxGridCells, 1.0 / double(dim));
      std::size_t total = 1;
      for (std::size_t d = 0; d < dim; ++d) {
        lo_[d] = bounds.lower[d];
        const double extent = std::max(bounds.upper[d] - bounds.lower[d], 1e-12);
        n_[d] = static_cast<std::int64_t>(std::ceil(extent / cell_)) + 1;
        total *= static_cast<std::size_t>(n_[d]);
      }
      inv_cell_ = 1.0 / cell_;
      head_.assign(total, kNone);
    } else {
      tree_ = std::make_unique<DynamicTree>(dim, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    }
  }

  void add(NodeId id) {
    ++count_;
    if (tree_) {
      tree_->addPoints(id, id);
      return;
    }
    const std::size_t c = cell_of(coords_.data() + std::size_t(id) * dim_);
    if (next_.size() <= id) next_.resize(std::size_t(id) + 1, kNone);
    next_[id] = head_[c];
    head_[c] = id;
  }

  std::size_t size() const { return count_; }

  template <class Fn>
  void for_each_near(const double* q, double r, Fn&& fn) const {
    std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (std::size_t d = 0; d < dim_; ++d) {
      lo[d] = cell_floor((q[d] - r - lo_[d]) * inv_cell_, n_[d] - 1);
      hi[d] = cell_floor((q[d] + r - lo_[d]) * inv_cell_, n_[d] - 1);
    }
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
          const std::size_t c = static_cast<std::size_t>(x + n_[0] * (y + n_[1] * z));
          for (NodeId id = head_[c]; id != kNone; id = next_[id]) {
            if (!fn(id)) return;
          }
        }
  }

  bool any_within(const double* q, double r) const {
    if (count_ == 0) return false;
    const double r2 = r * r;
    if (tree_) {
      NodeId idx;
      double d2;
      nanoflann::KNNResultSet<double, NodeId> rs(1);
      rs.init(&idx, &d2);
      tree_->findNeighbors(rs, q, nanoflann::SearchParams());
      return rs.size() > 0 && d2 < r2;
    }
    bool found = false;
    for_each_near(q, r, [&](NodeId id) {
      if (sq_dist(q, coords_.data() + std::size_t(id) * dim_, dim_) < r2) {
        found = true;
        return false;
      }
      return true;
    });
    return found;
  }

  void within(const double* q, double r, std::vector<NodeId>& out) const {
    out.clear();
    if (count_ == 0) return;
    const double r2 = r * r;
    if (tree_) {
      std::vector<std::pair<NodeId, double>> hits;
      nanoflann::RadiusResultSet<double, NodeId> rs(r2 * (1.0 + 1e-12), hits);
      tree_->findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, false));
      for (const auto& h : hits) {
        if (sq_dist(q, coords_.data() + std::size_t(h.first) * dim_, dim_) <= r2) out.push_back(h.first);
      }
    } else {
      for_each_near(q, r, [&](NodeId id) {
        if (sq_dist(q, coords_.data() + std::size_t(id) * dim_, dim_) <= r2) out.push_back(id);
        return true;
      });
    }
    std::sort(out.begin(), out.end());
  }

 private:
  static constexpr NodeId kNone = std::numeric_limits<NodeId>::max();

  std::size_t cell_of(const double* q) const {
    std::size_t c = 0, stride = 1;
    for (std::size_t d = 0; d < dim_; ++d) {
      const auto i = cell_floor((q[d] - lo_[d]) * inv_cell_, n_[d] - 1);
      c += static_cast<std::size_t>(i) * stride;
      stride *= static_cast<std::size_t>(n_[d]);
    }
    return c;
  }

  std::size_t dim_;
  const std::vector<double>& coords_;
  CoordsAdaptor adaptor_;
  std::size_t count_ = 0;
  // Grid (dim <= 3).
  double cell_ = 1.0, inv_cell_ = 1.0;
  double lo_[3] = {0, 0, 0};
  std::int64_t n_[3] = {1, 1, 1};
  std::vector<NodeId> head_;
  std::vector<NodeId> next_;
  // Tree (dim > 3).
  std::unique_ptr<DynamicTree> tree_;
};

IncrementalNeighbors::IncrementalNeighbors(std::size_t dimension, const Bounds& bounds, double cell,
                                           const std::vector<double>& coords)
    : impl_(std::make_unique<Impl>(dimension, bounds, cell, coords)) {}
IncrementalNeighbors::~IncrementalNeighbors() = default;
void IncrementalNeighbors::add(NodeId id) {
  impl_->add(id);
}
std::size_t IncrementalNeighbors::size() const {
  return impl_->size();
}
bool IncrementalNeighbors::any_within(const double* q, double r) const {
  return impl_->any_within(q, r);
}
void IncrementalNeighbors::within(const double* q, double r, std::vector<NodeId>& out) const {
  impl_->within(q, r, out);
}

class StaticNeighbors::Impl {
 public:
  static constexpr NodeId kNone = std::numeric_limits<NodeId>::max();

  Impl(std::size_t dim, const std::vector<double>& coords, std::size_t k_hint)
      : dim_(dim), coords_(coords), adaptor_{&coords, dim} {
    n_ = dim ? coords.size() / dim : 0;
    // About k/2 points per cell: the first ring of cells around the query then usually holds the k nearest.
    points_per_cell_ = std::max(kMinPointsPerCell, double(k_hint) / 2.0);
    if (dim <= 3 && n_ > 0)
      build_grid();
    else
      tree_ = std::make_unique<StaticTree>(dim, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(12));
  }

  // k nearest of q by (squared distance, id), skipping `exclude`.
  void nearest(const double* q, std::size_t k, NodeId exclude, std::vector<NodeId>& out) const {
    out.resize(k);
    out.resize(nearest(q, k, exclude, out.data()));
  }
  std::size_t nearest(const double* q, std::size_t k, NodeId exclude, NodeId* out) const {
    if (k == 0 || n_ == 0) return 0;
    thread_local std::vector<std::pair<double, NodeId>> best;
    best.clear();
    if (tree_) {
      tree_nearest(q, k, exclude, best);
    } else {
      if (dim_ == 1)
        grid_nearest<1>(q, k, exclude, best);
      else if (dim_ == 2)
        grid_nearest<2>(q, k, exclude, best);
      else
        grid_nearest<3>(q, k, exclude, best);
    }
    for (std::size_t i = 0; i < best.size(); ++i) out[i] = best[i].second;
    return best.size();
  }

  void within(NodeId i, double r, std::vector<NodeId>& out) const {
    out.clear();
    const double* q = coords_.data() + std::size_t(i) * dim_;
    const double r2 = r * r;
    if (tree_) {
      std::vector<std::pair<NodeId, double>> hits;
      nanoflann::RadiusResultSet<double, NodeId> rs(r2 * (1.0 + 1e-12), hits);
      tree_->findNeighbors(rs, q, nanoflann::SearchParams(32, 0.0f, false));
      for (const auto& h : hits) {
        if (h.first != i && sq_dist(q, coords_.data() + std::size_t(h.first) * dim_, dim_) <= r2)
          out.push_back(h.first);
      }
    } else {
      std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
      for (std::size_t d = 0; d < dim_; ++d) {
        lo[d] = cell_index(q[d] - r, d);
        hi[d] = cell_index(q[d] + r, d);
      }
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
            const std::size_t c = cell_of(x, y, z);
            for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
              const NodeId id = sorted_ids_[k];
              if (id != i && sq_dist(q, sorted_coords_.data() + std::size_t(k) * dim_, dim_) <= r2) out.push_back(id);
            }
          }
    }
    std::sort(out.begin(), out.end());
  }

  std::size_t dim_;
  const std::vector<double>& coords_;

 public:  // internal class; everything is reachable from StaticNeighbors only
  static constexpr double kMinPointsPerCell = 2.0;
  // Up to this many candidates within the search radius are ordered by rank counting.
  static constexpr std::size_t kRankedKeys = 32;
  // Below this many points all_nearest runs on the calling thread.
  static constexpr std::size_t kSerialPoints = 512;
  double points_per_cell_ = kMinPointsPerCell;

  void build_grid() {
    double volume = 1.0;
    for (std::size_t d = 0; d < dim_; ++d) {
      lo_[d] = 1e300;
      double hi = -1e300;
      for (std::size_t i = 0; i < n_; ++i) {
        lo_[d] = std::min(lo_[d], coords_[i * dim_ + d]);
        hi = std::max(hi, coords_[i * dim_ + d]);
      }
      extent_[d] = std::max(hi - lo_[d], 1e-9);
      volume *= extent_[d];
    }
    cell_ = std::pow(volume * points_per_cell_ / double(n_), 1.0 / double(dim_));
    std::size_t total = 1;
    for (std::size_t d = 0; d < dim_; ++d) {
      cells_[d] = std::clamp<std::int64_t>(static_cast<std::int64_t>(extent_[d] / cell_) + 1, 1, 1 << 20);
      total *= static_cast<std::size_t>(cells_[d]);
    }
    inv_cell_ = 1.0 / cell_;
    cell_start_.assign(total + 1, 0);
    ScratchVector<std::uint32_t> cell_of_point(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      const double* p = coords_.data() + i * dim_;
      const std::size_t c =
          cell_of(cell_index(p[0], 0), dim_ > 1 ? cell_index(p[1], 1) : 0, dim_ > 2 ? cell_index(p[2], 2) : 0);
      cell_of_point[i] = static_cast<std::uint32_t>(c);
      ++cell_start_[c + 1];
    }
    for (std::size_t c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
    sorted_ids_.resize(n_);
    sorted_coords_.resize(n_ * dim_);
    ScratchVector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n_; ++i) {
      const std::uint32_t slot = fill[cell_of_point[i]]++;
      sorted_ids_[slot] = static_cast<NodeId>(i);
      std::copy_n(coords_.data() + i * dim_, dim_, sorted_coords_.data() + std::size_t(slot) * dim_);
    }
  }

  std::int64_t cell_index(double v, std::size_t d) const { return cell_floor((v - lo_[d]) * inv_cell_, cells_[d] - 1); }
  std::size_t cell_of(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::size_t>(x + cells_[0] * (y + cells_[1] * z));
  }

  // A candidate as one integer: the float bits of its squared distance (which
  // order like the values, being non-negative) above its id. One compare
  // orders by distance, ties by id.
  static std::uint64_t key(double d2, NodeId id) {
    return (std::uint64_t(std::bit_cast<std::uint32_t>(static_cast<float>(d2))) << 32) | id;
  }

  template <int D>
  void grid_nearest(const double* q, std::size_t k, NodeId exclude, std::vector<std::pair<double, NodeId>>& out) const {
    thread_local std::vector<std::uint64_t> storage;
    storage.resize(k);
    std::uint64_t* best = storage.data();
    std::size_t size = 0;
    const auto offer = [&](std::uint64_t item) {
      std::size_t pos = size;
      if (pos == k) {
        if (item >= best[pos - 1]) return;
        --pos;
      } else {
        ++size;
      }
      while (pos > 0 && item < best[pos - 1]) {
        best[pos] = best[pos - 1];
        --pos;
      }
      best[pos] = item;
    };
    std::int64_t c[3] = {0, 0, 0};
    for (int d = 0; d < D; ++d) c[d] = cell_index(q[d], std::size_t(d));
    const std::int64_t max_ring = std::max({cells_[0], cells_[1], cells_[2]});
    const auto scan = [&](std::int64_t x0, std::int64_t x1, std::int64_t y, std::int64_t z) {
      // The cells of one row are contiguous in the sorted arrays.
      const std::uint32_t b = cell_start_[cell_of(x0, y, z)], e = cell_start_[cell_of(x1, y, z) + 1];
      const double* p = sorted_coords_.data() + std::size_t(b) * D;
      for (std::uint32_t s = b; s < e; ++s, p += D) {
        double d2 = 0.0;
        for (int d = 0; d < D; ++d) d2 += (q[d] - p[d]) * (q[d] - p[d]);
        const NodeId id = sorted_ids_[s];
        if (id != exclude) offer(key(d2, id));
      }
    };
    for (std::int64_t ring = 0; ring <= max_ring; ++ring) {
      // The cells at Chebyshev distance `ring` from q's cell.
      const std::int64_t zr = D > 2 ? ring : 0, yr = D > 1 ? ring : 0;
      const std::int64_t xlo = std::max<std::int64_t>(0, c[0] - ring), xhi = std::min(cells_[0] - 1, c[0] + ring);
      for (std::int64_t dz = -zr; dz <= zr; ++dz) {
        const std::int64_t z = c[2] + dz;
        if (z < 0 || z >= cells_[2]) continue;
        for (std::int64_t dy = -yr; dy <= yr; ++dy) {
          const std::int64_t y = c[1] + dy;
          if (y < 0 || y >= cells_[1]) continue;
          if (D > 1 && (ring == 0 || std::abs(dz) == ring || std::abs(dy) == ring)) {
            scan(xlo, xhi, y, z);
          } else {
            if (c[0] - ring >= 0) scan(c[0] - ring, c[0] - ring, y, z);
            if (ring > 0 && c[0] + ring < cells_[0]) scan(c[0] + ring, c[0] + ring, y, z);
          }
        }
      }
      if (size == k) {
        double margin = 1e300;  // every unvisited point lies outside the block of rings 0..ring
        for (int d = 0; d < D; ++d) {
          if (c[d] - ring > 0) margin = std::min(margin, q[d] - (lo_[d] + double(c[d] - ring) * cell_));
          if (c[d] + ring + 1 < cells_[d]) margin = std::min(margin, lo_[d] + double(c[d] + ring + 1) * cell_ - q[d]);
        }
        // Compared in float like the keys, with a little slack for the rounding of d2.
        const double worst = std::bit_cast<float>(static_cast<std::uint32_t>(best[k - 1] >> 32));
        if (margin >= 1e300 || worst * (1.0 + 1e-6) <= margin * margin) break;
      }
    }
    for (std::size_t i = 0; i < size; ++i) {
      out.emplace_back(std::bit_cast<float>(static_cast<std::uint32_t>(best[i] >> 32)), static_cast<NodeId>(best[i]));
    }
  }

  // Working arrays of grid_all_nearest, reused from cell to cell. Candidates
  // are in struct-of-arrays floats relative to the block's corner: short
  // distances keep their precision, and the loops stay simple.
  template <int D>
  struct BlockBuffers {
    ScratchVector<float> cand[D];
    ScratchVector<NodeId> cand_ids;
    ScratchVector<std::uint64_t> inside, keys;
    ScratchVector<float> dist2, sel_d2;
    ScratchVector<NodeId> sel_ids;
  };

  // The points of the 3^D block around the cell at grid coordinates c, relative
  // to the block's corner `base`, into b.cand and b.cand_ids; returns how many.
  template <int D>
  std::size_t gather_block(const std::int64_t (&c)[3], const double (&base)[3], BlockBuffers<D>& b) const {
    for (int d = 0; d < D; ++d) b.cand[d].clear();
    b.cand_ids.clear();
    const std::int64_t zlo = D > 2 ? std::max<std::int64_t>(0, c[2] - 1) : 0,
                       zhi = D > 2 ? std::min(cells_[2] - 1, c[2] + 1) : 0;
    const std::int64_t ylo = D > 1 ? std::max<std::int64_t>(0, c[1] - 1) : 0,
                       yhi = D > 1 ? std::min(cells_[1] - 1, c[1] + 1) : 0;
    const std::int64_t xlo = std::max<std::int64_t>(0, c[0] - 1), xhi = std::min(cells_[0] - 1, c[0] + 1);
    std::size_t m = 0;
    for (std::int64_t z = zlo; z <= zhi; ++z)
      for (std::int64_t y = ylo; y <= yhi; ++y) {
        const std::uint32_t first = cell_start_[cell_of(xlo, y, z)], last = cell_start_[cell_of(xhi, y, z) + 1];
        const std::size_t at = m;
        m += last - first;
        for (int d = 0; d < D; ++d) b.cand[d].resize(m);
        b.cand_ids.resize(m);
        for (std::uint32_t t = first; t < last; ++t) {
          for (int d = 0; d < D; ++d)
            b.cand[d][at + t - first] = static_cast<float>(sorted_coords_[std::size_t(t) * D + d] - base[d]);
          b.cand_ids[at + t - first] = sorted_ids_[t];
        }
      }
    return m;
  }

  // The k nearest of point `self` (ql: relative to the block's corner, `margin`
  // from the block's boundary) among the block's m candidates, into row. Keeps
  // the candidates within the estimated radius, sorts those, and accepts when k
  // are inside and the k-th is closer than the block's boundary; otherwise
  // retries with the boundary itself. False when neither is accepted.
  template <int D>
  bool block_nearest(const float (&ql)[D], NodeId self, double margin, double estimate, std::size_t k, std::size_t m,
                     BlockBuffers<D>& b, NodeId* row) const {
    ScratchVector<float>(&cand)[D] = b.cand;
    const ScratchVector<NodeId>& cand_ids = b.cand_ids;
    ScratchVector<std::uint64_t>& inside = b.inside;
    ScratchVector<std::uint64_t>& keys = b.keys;
    ScratchVector<float>& dist2 = b.dist2;
    ScratchVector<float>& sel_d2 = b.sel_d2;
    ScratchVector<NodeId>& sel_ids = b.sel_ids;
    double r2 = std::min(estimate, margin * margin);
    for (int attempt = 0; attempt < 2; ++attempt, r2 = margin * margin) {
      const auto limit = static_cast<float>(std::min(r2, 3.0e38));
      if (attempt == 0) {  // distances once, in a loop the compiler vectorises
        for (std::size_t j = 0; j < m; ++j) {
          float d2 = 0.0f;
          for (int d = 0; d < D; ++d) d2 += (ql[d] - cand[d][j]) * (ql[d] - cand[d][j]);
          dist2[j] = d2;
        }
      }
      // The keys within the radius, compacted without branches (which
      // of the candidates pass is unpredictable).
      std::size_t in = 0;
      for (std::size_t j = 0; j < m; ++j) {
        sel_d2[in] = dist2[j];
        sel_ids[in] = cand_ids[j];
        in += std::size_t(dist2[j] <= limit) & std::size_t(cand_ids[j] != self);
      }
      if (in < k) continue;
      // The k smallest in order: few are placed by counting their rank
      // (float compares the compiler vectorises; equal distances, rare,
      // are ranked by id), many by a partial sort of the keys.
      if (in <= kRankedKeys) {
        for (std::size_t a = 0; a < in; ++a) {
          const float da = sel_d2[a];
          std::uint32_t rank = 0, equal = 0;
          for (std::size_t c = 0; c < in; ++c) {
            rank += std::uint32_t(sel_d2[c] < da);
            equal += std::uint32_t(sel_d2[c] == da);
          }
          if (equal > 1) {
            for (std::size_t c = 0; c < in; ++c) rank += std::uint32_t(sel_d2[c] == da && sel_ids[c] < sel_ids[a]);
          }
          inside[rank] = (std::uint64_t(std::bit_cast<std::uint32_t>(da)) << 32) | sel_ids[a];
        }
      } else {
        for (std::size_t a = 0; a < in; ++a) {
          keys[a] = (std::uint64_t(std::bit_cast<std::uint32_t>(sel_d2[a])) << 32) | sel_ids[a];
        }
        std::partial_sort(keys.begin(), keys.begin() + std::ptrdiff_t(k), keys.begin() + std::ptrdiff_t(in));
        std::copy_n(keys.begin(), k, inside.begin());
      }
      const double worst = std::bit_cast<float>(static_cast<std::uint32_t>(inside[k - 1] >> 32));
      // Float distances: accept with a margin well above their rounding.
      if (margin >= 1e300 || worst * (1.0 + 1e-5) <= margin * margin) {
        for (std::size_t t = 0; t < k; ++t) row[t] = static_cast<NodeId>(inside[t]);
        return true;
      }
    }
    return false;
  }

  // All-points k nearest. For each grid cell the candidates of its 3^D block
  // are gathered once; each point of the cell takes its k nearest among them
  // when the k-th lies closer than the block's boundary, and otherwise falls
  // back to the ring search.
  template <int D>
  void grid_all_nearest(std::size_t k, NodeId* out, std::uint32_t* count, std::size_t cell_begin,
                        std::size_t cell_end) const {
    BlockBuffers<D> b;
    std::vector<std::pair<double, NodeId>> fallback;
    const double unit_ball = D == 1 ? 2.0 : D == 2 ? 3.141592653589793 : 4.1887902047863905;
    double block_volume = 1.0;
    for (int d = 0; d < D; ++d) block_volume *= 3.0 * cell_;
    for (std::size_t cell = cell_begin; cell < cell_end; ++cell) {
      const std::uint32_t first = cell_start_[cell], last = cell_start_[cell + 1];
      if (first == last) continue;
      std::int64_t c[3] = {0, 0, 0};
      std::size_t rest = cell;
      for (int d = 0; d < D; ++d) {
        c[d] = static_cast<std::int64_t>(rest % static_cast<std::size_t>(cells_[d]));
        rest /= static_cast<std::size_t>(cells_[d]);
      }
      double base[3] = {0, 0, 0};
      for (int d = 0; d < D; ++d) base[d] = lo_[d] + double(c[d] - 1) * cell_;
      const std::size_t m = gather_block<D>(c, base, b);
      b.inside.resize(std::max(k, std::min(m, kRankedKeys)));
      b.keys.resize(m);
      b.sel_d2.resize(m);
      b.sel_ids.resize(m);
      b.dist2.resize(m);
      // Radius of a D-ball expected to hold 1.2 k of the block's m - 1 other points.
      constexpr double kExpectedInside = 1.2;
      const double estimate =
          m > k ? std::pow(kExpectedInside * double(k) * block_volume / (unit_ball * double(m - 1)), 2.0 / D) : 0.0;
      for (std::uint32_t s = first; s < last; ++s) {
        const double* q = sorted_coords_.data() + std::size_t(s) * D;
        const NodeId self = sorted_ids_[s];
        NodeId* row = out + std::size_t(self) * k;
        float ql[D];
        for (int d = 0; d < D; ++d) ql[d] = static_cast<float>(q[d] - base[d]);
        double margin = 1e300;  // distance from q to the block's boundary
        for (int d = 0; d < D; ++d) {
          if (c[d] - 1 > 0) margin = std::min(margin, q[d] - (lo_[d] + double(c[d] - 1) * cell_));
          if (c[d] + 2 < cells_[d]) margin = std::min(margin, lo_[d] + double(c[d] + 2) * cell_ - q[d]);
        }
        if (m > k && block_nearest<D>(ql, self, margin, estimate, k, m, b, row)) {
          count[self] = static_cast<std::uint32_t>(k);
        } else {
          // The ring search.
          fallback.clear();
          grid_nearest<D>(q, k, self, fallback);
          for (std::size_t t = 0; t < fallback.size(); ++t) row[t] = fallback[t].second;
          count[self] = static_cast<std::uint32_t>(fallback.size());
        }
      }
    }
  }

  void all_nearest(std::size_t k, NodeId* out, std::uint32_t* count, const StopToken& stop) const {
    if (tree_ || dim_ > 3) {
      const auto run = [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
          count[i] = static_cast<std::uint32_t>(nearest(coords_.data() + i * dim_, k, NodeId(i), out + i * k));
        }
      };
      if (n_ < kSerialPoints) return run(0, n_);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_, 256), [&](const tbb::blocked_range<std::size_t>& r) {
        if (!stop.stop_requested()) run(r.begin(), r.end());
      });
      return stop.throw_if_stopped();
    }
    const std::size_t cells = cell_start_.size() - 1;
    const auto run = [&](std::size_t b, std::size_t e) {
      if (dim_ == 1)
        grid_all_nearest<1>(k, out, count, b, e);
      else if (dim_ == 2)
        grid_all_nearest<2>(k, out, count, b, e);
      else
        grid_all_nearest<3>(k, out, count, b, e);
    };
    if (n_ < kSerialPoints) return run(0, cells);
    // Chunks of about n / 64 points: an interrupt stops the rest.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells, std::max<std::size_t>(1, cells / 64)),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        if (!stop.stop_requested()) run(r.begin(), r.end());
                      });
    stop.throw_if_stopped();
  }

  void tree_nearest(const double* q, std::size_t k, NodeId exclude,
                    std::vector<std::pair<double, NodeId>>& best) const {
    const std::size_t want = std::min(n_, k + (exclude != kNone ? 1 : 0));
    thread_local std::vector<NodeId> idx;
    thread_local std::vector<double> d2;
    idx.resize(want);
    d2.resize(want);
    nanoflann::KNNResultSet<double, NodeId> rs(want);
    rs.init(idx.data(), d2.data());
    tree_->findNeighbors(rs, q, nanoflann::SearchParams());
    for (std::size_t j = 0; j < rs.size(); ++j) {
      if (idx[j] != exclude) best.emplace_back(d2[j], idx[j]);
    }
    std::sort(best.begin(), best.end());
    if (best.size() > k) best.resize(k);
  }

  std::size_t n_ = 0;
  CoordsAdaptor adaptor_;
  std::unique_ptr<StaticTree> tree_;
  // Grid (dim <= 3): points counting-sorted by cell, with their coordinates alongside.
  double lo_[3] = {0, 0, 0}, extent_[3] = {1, 1, 1};
  double cell_ = 1.0, inv_cell_ = 1.0;
  std::int64_t cells_[3] = {1, 1, 1};
  ScratchVector<std::uint32_t> cell_start_;
  ScratchVector<NodeId> sorted_ids_;
  ScratchVector<double> sorted_coords_;
};

StaticNeighbors::StaticNeighbors(std::size_t dimension, const std::vector<double>& coords, std::size_t k_hint)
    : impl_(std::make_unique<Impl>(dimension, coords, k_hint)) {}
StaticNeighbors::~StaticNeighbors() = default;
void StaticNeighbors::nearest(NodeId i, std::size_t k, std::vector<NodeId>& out) const {
  impl_->nearest(impl_->coords_.data() + std::size_t(i) * impl_->dim_, k, i, out);
}
void StaticNeighbors::all_nearest(std::size_t k, NodeId* out, std::uint32_t* count, const StopToken& stop) const {
  impl_->all_nearest(k, out, count, stop);
}
std::size_t StaticNeighbors::nearest(NodeId i, std::size_t k, NodeId* out) const {
  return impl_->nearest(impl_->coords_.data() + std::size_t(i) * impl_->dim_, k, i, out);
}
void StaticNeighbors::nearest(const double* q, std::size_t k, std::vector<NodeId>& out) const {
  impl_->nearest(q, k, Impl::kNone, out);
}
void StaticNeighbors::within(NodeId i, double r, std::vector<NodeId>& out) const {
  impl_->within(i, r, out);
}

}  // namespace taws
