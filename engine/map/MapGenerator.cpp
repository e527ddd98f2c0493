#include "taws/map/MapGenerator.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "taws/core/AtomicFile.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Random.h"

namespace taws {

namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr const char* kWho = "map generator";

// Limits on the parameters.
constexpr double kMinSideM = 5.0;
constexpr double kMaxResolution = 0.25;          // coarser and doors / machines lose their shape
constexpr std::uint64_t kMaxCells = 1ULL << 28;  // what load_ros_map accepts back
constexpr double kMaxWallThickness = 0.5;
constexpr double kMinDoorCells = 3.0;  // a door narrower than this may rasterize shut

// A SLAM-like unknown band outside the outer wall, thinner on small maps.
constexpr double kUnknownBorderM = 1.0;
constexpr double kUnknownBorderFraction = 0.1;

// Doors: wall kept either side of a door before a junction, and floor kept
// clear in front of it so no machine or furniture blocks the way through.
constexpr double kDoorEndMargin = 0.3;
constexpr double kDoorSideClearance = 0.3;
constexpr double kDoorClearance = 1.0;

// Factory halls.
constexpr double kMinHallSide = 6.0;
constexpr double kMaxHallSide = 50.0;
constexpr double kHallDoorSpacing = 20.0;  // one more gate per this much wall
constexpr double kHallDoorWidth = 2.0;

// House rooms.
constexpr double kMinRoomSide = 2.6;
constexpr double kMaxRoomSide = 8.0;
constexpr double kRoomSplitArea = 30.0;  // smaller rooms are not split further by chance
constexpr double kRoomSplitProbability = 0.5;
constexpr double kRoomDoorSpacing = 15.0;
constexpr double kRoomDoorMin = 0.9;
constexpr double kRoomDoorMax = 1.2;

// Machines (RoboCup Logistics League MPS): footprint, the floor kept clear
// around it (more in front of the input / output sides, where robots dock) and
// the docking distance in front of each side.
constexpr double kMachineLength = 0.7;
constexpr double kMachineDepth = 0.35;
constexpr double kMachineEndClearance = 0.5;
constexpr double kMachineSideClearance = 0.8;
constexpr double kMachineDockDistance = 0.4;
constexpr double kSlotSlack = 0.8;  // room to jitter a machine inside its slot
constexpr double kFloorAreaPerMachine = 20.0;

// First-aid spots, on free floor near a hall wall and clear of machines.
constexpr double kFirstAidAreaPerSpot = 400.0;
constexpr double kFirstAidWallOffset = 0.5;
constexpr double kFirstAidCornerMargin = 1.0;
constexpr double kFirstAidSpacing = 2.0;
constexpr double kFirstAidClearance = 0.8;

// Furniture: pieces stand against at most one wall and keep this gap from
// everything else, so the floor around each stays one piece.
constexpr double kFurnitureGap = 0.5;
constexpr double kFurnitureMinSide = 0.4;
constexpr double kFurnitureMaxLong = 2.0;
constexpr double kFurnitureMaxDeep = 1.0;
constexpr double kFloorAreaPerFurniture = 5.0;
constexpr std::uint64_t kMaxFurniturePerRoom = 4;

constexpr int kPlacementAttempts = 20;
constexpr int kMaxObjectRepairPasses = 4;
constexpr std::uint32_t kCarveWindowMargin = 16;  // cells around a component searched first

// Independent random streams, so that e.g. the machine count does not move walls.
enum Stream : std::uint64_t { kLayoutStream = 0, kFirstAidStream = 1, kMachineStream = 2, kFurnitureStream = 3 };

bool intersects(const RectM& a, const RectM& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

RectM inflate(const RectM& r, double d) {
  return {r.x0 - d, r.y0 - d, r.x1 + d, r.y1 + d};
}

bool contains(const RectM& r, const Point2& p) {
  return p.x >= r.x0 && p.x <= r.x1 && p.y >= r.y0 && p.y <= r.y1;
}

double distance_to_rect(const RectM& r, const Point2& p) {
  const double dx = std::max({r.x0 - p.x, 0.0, p.x - r.x1});
  const double dy = std::max({r.y0 - p.y, 0.0, p.y - r.y1});
  return std::hypot(dx, dy);
}

// Numbers in messages, without the last-digit noise of computed values.
std::string number_text(double v) {
  constexpr double kScale = 1e9;
  return format_double(std::isfinite(v) && std::abs(v) < 1e6 ? std::round(v * kScale) / kScale : v);
}

// ---------------------------------------------------------------- raster --

struct Raster {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  double resolution = 0.0;
  std::vector<CellState> cells;

  CellState* row(std::uint32_t y) { return cells.data() + std::size_t(y) * width; }
};

struct CellRange {
  std::uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

// Every cell the rectangle overlaps (obstacles rasterize conservatively); a
// rectangle thinner than a cell still covers one.
CellRange cell_range(const RectM& r, double resolution, std::uint32_t width, std::uint32_t height) {
  constexpr double kEdgeEps = 1e-9;  // an edge exactly on a cell boundary does not spill over
  const auto span = [&](double lo, double hi, std::uint32_t n, std::uint32_t& a, std::uint32_t& b) {
    double c0 = std::floor(lo / resolution + kEdgeEps);
    double c1 = std::ceil(hi / resolution - kEdgeEps);
    if (c1 <= c0) c1 = c0 + 1;
    c0 = std::clamp(c0, 0.0, double(n));
    c1 = std::clamp(c1, 0.0, double(n));
    a = static_cast<std::uint32_t>(c0);
    b = static_cast<std::uint32_t>(c1);
  };
  CellRange out;
  span(r.x0, r.x1, width, out.x0, out.x1);
  span(r.y0, r.y1, height, out.y0, out.y1);
  return out;
}

void fill(Raster& raster, const RectM& r, CellState state) {
  const CellRange c = cell_range(r, raster.resolution, raster.width, raster.height);
  if (c.empty()) return;
  for (std::uint32_t y = c.y0; y < c.y1; ++y) std::fill(raster.row(y) + c.x0, raster.row(y) + c.x1, state);
}

// ------------------------------------------------------ free components --

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];  // path halving
      a = parent_[a];
    }
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

constexpr std::uint32_t kNoLabel = 0xffffffffu;

// 4-connected components of free cells, labelled on horizontal runs: far less
// memory than a per-cell flood fill on a 10 000 x 10 000 map.
class FreeRuns {
 public:
  FreeRuns(const CellState* cells, std::uint32_t width, std::uint32_t height) : row_begin_(height + 1, 0) {
    for (std::uint32_t y = 0; y < height; ++y) {
      row_begin_[y] = x0_.size();
      const CellState* row = cells + std::size_t(y) * width;
      std::uint32_t x = 0;
      while (x < width) {
        while (x < width && row[x] != CellState::free) ++x;
        if (x == width) break;
        const std::uint32_t start = x;
        while (x < width && row[x] == CellState::free) ++x;
        x0_.push_back(start);
        x1_.push_back(x);
      }
    }
    row_begin_[height] = x0_.size();

    DisjointSets sets(x0_.size());
    for (std::uint32_t y = 1; y < height; ++y) {
      std::size_t i = row_begin_[y - 1];
      const std::size_t prev_end = row_begin_[y];
      for (std::size_t c = row_begin_[y]; c < row_begin_[y + 1]; ++c) {
        while (i < prev_end && x1_[i] <= x0_[c]) ++i;
        for (std::size_t j = i; j < prev_end && x0_[j] < x1_[c]; ++j) {
          sets.unite(static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(j));
        }
      }
    }
    // Compact labels in order of first appearance (bottom row first).
    label_.assign(x0_.size(), kNoLabel);
    std::vector<std::uint32_t> root_label(x0_.size(), kNoLabel);
    for (std::uint32_t y = 0; y < height; ++y) {
      for (std::size_t r = row_begin_[y]; r < row_begin_[y + 1]; ++r) {
        const std::uint32_t root = sets.find(static_cast<std::uint32_t>(r));
        if (root_label[root] == kNoLabel) {
          root_label[root] = static_cast<std::uint32_t>(sizes_.size());
          sizes_.push_back(0);
          boxes_.push_back({x0_[r], y, x1_[r], y + 1});
        }
        const std::uint32_t l = root_label[root];
        label_[r] = l;
        sizes_[l] += x1_[r] - x0_[r];
        CellRange& b = boxes_[l];
        b.x0 = std::min(b.x0, x0_[r]);
        b.x1 = std::max(b.x1, x1_[r]);
        b.y1 = y + 1;
      }
    }
  }

  std::size_t count() const { return sizes_.size(); }
  std::uint64_t size(std::uint32_t label) const { return sizes_[label]; }
  const CellRange& box(std::uint32_t label) const { return boxes_[label]; }

  std::uint32_t label_at(std::uint32_t x, std::uint32_t y) const {
    const auto first = x0_.begin() + static_cast<std::ptrdiff_t>(row_begin_[y]);
    const auto last = x0_.begin() + static_cast<std::ptrdiff_t>(row_begin_[y + 1]);
    auto it = std::upper_bound(first, last, x);
    if (it == first) return kNoLabel;
    const std::size_t r = static_cast<std::size_t>(it - x0_.begin()) - 1;
    return x < x1_[r] ? label_[r] : kNoLabel;
  }

  // Calls f(x0, x1, label) for the runs of row y.
  template <typename F>
  void for_each_run(std::uint32_t y, F&& f) const {
    for (std::size_t r = row_begin_[y]; r < row_begin_[y + 1]; ++r) f(x0_[r], x1_[r], label_[r]);
  }

 private:
  std::vector<std::uint32_t> x0_, x1_, label_;
  std::vector<std::size_t> row_begin_;
  std::vector<std::uint64_t> sizes_;
  std::vector<CellRange> boxes_;
};

// Breadth-first search from component `source` through occupied cells (never
// unknown ones) to the nearest free cell of another set; carves the occupied
// cells on the way. The window grows until it covers the map. Returns the
// label reached, or kNoLabel.
std::uint32_t carve_from(Raster& raster, const FreeRuns& runs, DisjointSets& sets, std::uint32_t source) {
  enum : std::uint8_t { kBlocked = 0, kWall = 1, kOwn = 2, kSource = 3, kOther = 4 };
  const std::uint32_t own = sets.find(source);
  const CellRange box = runs.box(source);
  std::uint64_t margin = kCarveWindowMargin;
  for (;;) {
    CellRange w;
    w.x0 = static_cast<std::uint32_t>(box.x0 > margin ? box.x0 - margin : 0);
    w.y0 = static_cast<std::uint32_t>(box.y0 > margin ? box.y0 - margin : 0);
    w.x1 = static_cast<std::uint32_t>(std::min<std::uint64_t>(raster.width, box.x1 + margin));
    w.y1 = static_cast<std::uint32_t>(std::min<std::uint64_t>(raster.height, box.y1 + margin));
    const bool whole = w.x0 == 0 && w.y0 == 0 && w.x1 == raster.width && w.y1 == raster.height;
    const std::uint32_t ww = w.x1 - w.x0, wh = w.y1 - w.y0;
    std::vector<std::uint8_t> cls(std::size_t(ww) * wh, kBlocked);
    std::vector<std::uint8_t> from(cls.size(), 0);  // 0 unvisited, 1..4 the step that entered, 5 source
    std::vector<std::uint32_t> queue;
    for (std::uint32_t y = w.y0; y < w.y1; ++y) {
      std::uint8_t* crow = cls.data() + std::size_t(y - w.y0) * ww;
      const CellState* row = raster.row(y);
      for (std::uint32_t x = w.x0; x < w.x1; ++x) {
        if (row[x] == CellState::occupied) crow[x - w.x0] = kWall;
      }
      runs.for_each_run(y, [&](std::uint32_t a, std::uint32_t b, std::uint32_t label) {
        a = std::max(a, w.x0);
        b = std::min(b, w.x1);
        if (a >= b) return;
        const std::uint8_t c = label == source ? kSource : sets.find(label) == own ? kOwn : kOther;
        std::fill(crow + (a - w.x0), crow + (b - w.x0), c);
        if (c == kSource) {
          for (std::uint32_t x = a; x < b; ++x) {
            const std::uint32_t i = (y - w.y0) * ww + (x - w.x0);
            from[i] = 5;
            queue.push_back(i);
          }
        }
      });
    }
    const int dx[4] = {1, -1, 0, 0};
    const int dy[4] = {0, 0, 1, -1};
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t i = queue[head];
      const std::uint32_t cx = i % ww, cy = i / ww;
      for (int d = 0; d < 4; ++d) {
        const std::int64_t nx = std::int64_t(cx) + dx[d], ny = std::int64_t(cy) + dy[d];
        if (nx < 0 || ny < 0 || nx >= ww || ny >= wh) continue;
        const std::uint32_t n = static_cast<std::uint32_t>(ny) * ww + static_cast<std::uint32_t>(nx);
        if (from[n] != 0 || cls[n] == kBlocked) continue;
        from[n] = static_cast<std::uint8_t>(d + 1);
        if (cls[n] == kOther) {
          const std::uint32_t reached =
              runs.label_at(static_cast<std::uint32_t>(nx) + w.x0, static_cast<std::uint32_t>(ny) + w.y0);
          // Walk back to the source, opening the wall cells on the way.
          std::uint32_t k = n;
          while (from[k] != 5) {
            const int step = from[k] - 1;
            const std::uint32_t kx = k % ww, ky = k / ww;
            if (cls[k] == kWall) raster.row(ky + w.y0)[kx + w.x0] = CellState::free;
            k = static_cast<std::uint32_t>(std::int64_t(ky - dy[step]) * ww + std::int64_t(kx - dx[step]));
          }
          return reached;
        }
        queue.push_back(n);
      }
    }
    if (whole) return kNoLabel;
    margin *= 4;
  }
}

// Carves passages until the free cells form one component (or no passage can
// be made). Returns the number carved.
std::size_t carve_passages(Raster& raster) {
  std::size_t carved = 0;
  for (;;) {
    const FreeRuns runs(raster.cells.data(), raster.width, raster.height);
    if (runs.count() <= 1) return carved;
    std::vector<std::uint32_t> order(runs.count());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return runs.size(a) < runs.size(b); });
    const std::uint32_t largest = order.back();
    DisjointSets sets(runs.count());
    bool progress = false;
    for (const std::uint32_t label : order) {
      if (sets.find(label) == sets.find(largest)) continue;
      const std::uint32_t reached = carve_from(raster, runs, sets, label);
      if (reached == kNoLabel) continue;
      sets.unite(label, reached);
      ++carved;
      progress = true;
    }
    if (!progress) return carved;
  }
}

// -------------------------------------------------------------- layout --

struct PartitionRules {
  double min_side = 0.0;
  double max_side = 0.0;
  std::vector<double> split_probability;  // of an optional split, by depth (the last one for deeper)
  double split_area = 0.0;                // below this area no optional split
  double door_spacing = 0.0;
  double door_min = 0.0;
  double door_max = 0.0;
};

PartitionRules rules_for(const MapGeneratorParams& p) {
  PartitionRules r;
  if (p.style == MapStyle::factory) {
    // A few halls: at least two where the floor allows, more ever less likely.
    r = {kMinHallSide, kMaxHallSide, {1.0, 0.5, 0.2, 0.0}, 0.0, kHallDoorSpacing, kHallDoorWidth, kHallDoorWidth};
  } else {
    r = {kMinRoomSide, kMaxRoomSide, {kRoomSplitProbability}, kRoomSplitArea, kRoomDoorSpacing,
         kRoomDoorMin, kRoomDoorMax};
  }
  if (p.door_width) r.door_min = r.door_max = *p.door_width;
  return r;
}

// A region of the recursive partition, bounded by wall centre lines.
struct Region {
  RectM lines;
  std::vector<std::size_t> doors;  // doors in its boundary walls
  std::size_t depth = 0;
};

struct Leaf {
  RectM floor;  // inside the wall faces
  std::vector<std::size_t> doors;
};

class Layout {
 public:
  Layout(GeneratedMap& map, const PartitionRules& rules, double wall, Rng& rng)
      : map_(map), rules_(rules), wall_(wall), rng_(rng) {}

  std::vector<Leaf> partition(const RectM& building) {
    const double t = wall_;
    const RectM& b = building;
    map_.walls.push_back({b.x0, b.y0, b.x1, b.y0 + t});
    map_.walls.push_back({b.x0, b.y1 - t, b.x1, b.y1});
    map_.walls.push_back({b.x0, b.y0, b.x0 + t, b.y1});
    map_.walls.push_back({b.x1 - t, b.y0, b.x1, b.y1});
    std::vector<Leaf> leaves;
    std::vector<Region> stack{Region{{b.x0 + 0.5 * t, b.y0 + 0.5 * t, b.x1 - 0.5 * t, b.y1 - 0.5 * t}, {}, 0}};
    while (!stack.empty()) {
      Region r = std::move(stack.back());
      stack.pop_back();
      Region a, c;
      if (split(r, a, c)) {
        stack.push_back(std::move(c));
        stack.push_back(std::move(a));
      } else {
        const double h = 0.5 * t;
        leaves.push_back({{r.lines.x0 + h, r.lines.y0 + h, r.lines.x1 - h, r.lines.y1 - h}, std::move(r.doors)});
      }
    }
    return leaves;
  }

  // Floor kept clear in front of and beside a door.
  RectM door_zone(const Door& d) const {
    const double along = 0.5 * d.width + kDoorSideClearance;
    const double across = 0.5 * wall_ + kDoorClearance;
    return d.along_x() ? RectM{d.centre.x - along, d.centre.y - across, d.centre.x + along, d.centre.y + across}
                       : RectM{d.centre.x - across, d.centre.y - along, d.centre.x + across, d.centre.y + along};
  }

 private:
  // Door widths for a wall of `length`, as many as its length calls for and
  // fits; empty when not even one fits.
  std::vector<double> door_widths(double length) {
    const double end_margin = 0.5 * wall_ + kDoorEndMargin;
    std::size_t n = 1 + static_cast<std::size_t>(length / rules_.door_spacing);
    while (n > 0 && length / double(n) < rules_.door_max + 2.0 * end_margin) --n;
    std::vector<double> widths(n);
    for (double& w : widths)
      w = rules_.door_min == rules_.door_max ? rules_.door_min : rng_.uniform(rules_.door_min, rules_.door_max);
    return widths;
  }

  // Picks where a wall across `r` may stand: `split_x` walls run along y.
  // Junctions keep clear of the doors already in the region's boundary.
  bool split_position(const Region& r, bool split_x, double& s) {
    const double lo = (split_x ? r.lines.x0 : r.lines.y0) + rules_.min_side;
    const double hi = (split_x ? r.lines.x1 : r.lines.y1) - rules_.min_side;
    if (hi <= lo) return false;
    std::vector<std::pair<double, double>> blocked;
    for (const std::size_t i : r.doors) {
      const Door& d = map_.doors[i];
      if (d.along_x() != split_x) continue;  // parallel to the new wall: no junction
      const double c = split_x ? d.centre.x : d.centre.y;
      const double half = 0.5 * d.width + 0.5 * wall_ + kDoorEndMargin;
      blocked.emplace_back(c - half, c + half);
    }
    std::sort(blocked.begin(), blocked.end());
    std::vector<std::pair<double, double>> open;
    double cursor = lo;
    for (const auto& [b0, b1] : blocked) {
      if (b0 > cursor) open.emplace_back(cursor, std::min(b0, hi));
      cursor = std::max(cursor, b1);
      if (cursor >= hi) break;
    }
    if (cursor < hi) open.emplace_back(cursor, hi);
    double total = 0.0;
    for (const auto& [o0, o1] : open) total += std::max(0.0, o1 - o0);
    if (!(total > 0.0)) return false;
    double u = rng_.uniform(0.0, total);
    for (const auto& [o0, o1] : open) {
      const double len = std::max(0.0, o1 - o0);
      if (u <= len) {
        s = o0 + u;
        return true;
      }
      u -= len;
    }
    s = open.back().second;
    return true;
  }

  bool split(Region& r, Region& a, Region& b) {
    const double w = r.lines.width(), h = r.lines.height();
    const bool must = std::max(w, h) > rules_.max_side;
    const auto& chance = rules_.split_probability;
    const double p = chance[std::min(r.depth, chance.size() - 1)];
    if (!must && (w * h < rules_.split_area || !(rng_.uniform() < p))) return false;
    // Split across the longer side, either way when the region is nearly square.
    constexpr double kSquareish = 0.2;
    bool first_x = w >= h;
    if (std::abs(w - h) < kSquareish * std::max(w, h)) first_x = rng_.below(2) == 0;
    for (const bool split_x : {first_x, !first_x}) {
      const double wall_length = split_x ? h : w;
      double s = 0.0;
      const std::vector<double> widths = door_widths(wall_length);
      if (widths.empty() || !split_position(r, split_x, s)) continue;
      add_wall(r, split_x, s, widths, a, b);
      return true;
    }
    return false;
  }

  void add_wall(const Region& r, bool split_x, double s, const std::vector<double>& widths, Region& a, Region& b) {
    const double t = wall_, half_t = 0.5 * t;
    const double lo = split_x ? r.lines.y0 : r.lines.x0;
    const double hi = split_x ? r.lines.y1 : r.lines.x1;
    const double end_margin = half_t + kDoorEndMargin;
    const double segment = (hi - lo) / double(widths.size());
    std::vector<std::size_t> new_doors;
    double wall_from = lo - half_t;  // reaches into the walls it meets
    for (std::size_t k = 0; k < widths.size(); ++k) {
      const double dw = widths[k];
      const double seg_lo = lo + double(k) * segment;
      const double c = rng_.uniform(seg_lo + end_margin + 0.5 * dw, seg_lo + segment - end_margin - 0.5 * dw);
      Door d;
      d.width = dw;
      d.centre = split_x ? Point2{s, c} : Point2{c, s};
      d.yaw = split_x ? kHalfPi : 0.0;
      add_wall_piece(split_x, s, wall_from, c - 0.5 * dw);
      wall_from = c + 0.5 * dw;
      new_doors.push_back(map_.doors.size());
      map_.doors.push_back(d);
    }
    add_wall_piece(split_x, s, wall_from, hi + half_t);

    a = Region{r.lines, {}, r.depth + 1};
    b = Region{r.lines, {}, r.depth + 1};
    (split_x ? a.lines.x1 : a.lines.y1) = s;
    (split_x ? b.lines.x0 : b.lines.y0) = s;
    for (const std::size_t i : r.doors) {
      const Door& d = map_.doors[i];
      const double c = split_x ? d.centre.x : d.centre.y;
      (c < s ? a : b).doors.push_back(i);
    }
    a.doors.insert(a.doors.end(), new_doors.begin(), new_doors.end());
    b.doors.insert(b.doors.end(), new_doors.begin(), new_doors.end());
  }

  void add_wall_piece(bool split_x, double s, double from, double to) {
    const double half_t = 0.5 * wall_;
    if (!(to > from)) return;
    map_.walls.push_back(split_x ? RectM{s - half_t, from, s + half_t, to} : RectM{from, s - half_t, to, s + half_t});
  }

  GeneratedMap& map_;
  const PartitionRules& rules_;
  double wall_;
  Rng& rng_;
};

// ------------------------------------------------------------- factory --

// RCLL names for the first two teams' machines, then the type and a number.
void name_machine(Machine& m, std::size_t i) {
  static const char* const kTypes[] = {"BS", "CS", "CS", "RS", "RS", "DS", "SS"};
  static const char* const kNames[] = {"BS", "CS1", "CS2", "RS1", "RS2", "DS", "SS"};
  constexpr std::size_t kPerTeam = 7;
  m.type = kTypes[i % kPerTeam];
  if (i < 2 * kPerTeam) {
    m.name = std::string(i < kPerTeam ? "C-" : "M-") + kNames[i % kPerTeam];
  } else {
    m.name = m.type + "-" + std::to_string(i + 1);
  }
}

Machine make_machine(const RectM& slot, std::uint64_t choice_yaw, std::uint64_t choice_side, Rng& rng) {
  Machine m;
  m.size = {kMachineLength, kMachineDepth};
  m.yaw = choice_yaw ? kHalfPi : 0.0;
  const double keep_long = kMachineLength + 2.0 * kMachineEndClearance;
  const double keep_deep = kMachineDepth + 2.0 * kMachineSideClearance;
  const double kx = m.yaw == 0.0 ? keep_long : keep_deep;
  const double ky = m.yaw == 0.0 ? keep_deep : keep_long;
  const Point2 c = slot.centre();
  const double jx = 0.5 * std::max(0.0, slot.width() - kx);
  const double jy = 0.5 * std::max(0.0, slot.height() - ky);
  m.centre = {c.x + rng.uniform(-jx, jx), c.y + rng.uniform(-jy, jy)};
  const double sign = choice_side ? 1.0 : -1.0;
  // The long sides face +-y when yaw is 0, +-x when it is 90 degrees.
  m.input_normal = m.yaw == 0.0 ? Point2{0.0, sign} : Point2{sign, 0.0};
  m.output_normal = {-m.input_normal.x, -m.input_normal.y};
  const double reach = 0.5 * kMachineDepth + kMachineDockDistance;
  m.input_point = {m.centre.x + reach * m.input_normal.x, m.centre.y + reach * m.input_normal.y};
  m.output_point = {m.centre.x + reach * m.output_normal.x, m.centre.y + reach * m.output_normal.y};
  return m;
}

void furnish_factory(GeneratedMap& map, const Layout& layout, const std::vector<Leaf>& halls,
                     const MapGeneratorParams& p) {
  // Machines go into square slots tiling each hall, each slot big enough for
  // a machine and its clearance in either orientation: no two machines or a
  // machine and a wall come closer than the clearances, by construction.
  const double slot_side =
      std::max(kMachineLength + 2.0 * kMachineEndClearance, kMachineDepth + 2.0 * kMachineSideClearance) + kSlotSlack;
  struct Slot {
    RectM rect;
    std::size_t hall;
  };
  std::vector<Slot> slots;
  double floor_area = 0.0;
  for (std::size_t h = 0; h < halls.size(); ++h) {
    const RectM& f = halls[h].floor;
    floor_area += f.width() * f.height();
    const auto nx = static_cast<std::size_t>(f.width() / slot_side);
    const auto ny = static_cast<std::size_t>(f.height() / slot_side);
    const double ox = f.x0 + 0.5 * (f.width() - double(nx) * slot_side);
    const double oy = f.y0 + 0.5 * (f.height() - double(ny) * slot_side);
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const RectM s{ox + double(i) * slot_side, oy + double(j) * slot_side, ox + double(i + 1) * slot_side,
                      oy + double(j + 1) * slot_side};
        bool ok = true;
        for (const std::size_t d : halls[h].doors) ok = ok && !intersects(layout.door_zone(map.doors[d]), s);
        if (ok) slots.push_back({s, h});
      }
    }
  }
  std::size_t count = 0;
  if (p.machines) {
    count = *p.machines;
    if (count > slots.size()) {
      fail(kWho, "machines",
           std::to_string(count) + " machines do not fit in this " + number_text(p.width_m) + " x " +
               number_text(p.height_m) + " m factory with their clearances (at most " + std::to_string(slots.size()) +
               ")");
    }
  } else {
    const auto by_area = static_cast<std::size_t>(std::llround(floor_area / kFloorAreaPerMachine));
    count = std::min(std::max<std::size_t>(1, by_area), slots.size());
  }
  map.params.machines = count;

  Rng rng = Rng::stream(p.seed, kMachineStream);
  for (std::size_t i = 0; i < count; ++i) {  // partial Fisher-Yates: the first `count` slots
    std::swap(slots[i], slots[i + rng.below(slots.size() - i)]);
  }
  std::vector<std::vector<RectM>> hall_machines(halls.size());
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t yaw_choice = rng.below(2);
    const std::uint64_t side_choice = rng.below(2);
    Machine m = make_machine(slots[i].rect, yaw_choice, side_choice, rng);
    name_machine(m, i);
    hall_machines[slots[i].hall].push_back(m.footprint());
    map.machines.push_back(std::move(m));
  }

  // First-aid spots: free floor near a wall, clear of doors and machines.
  Rng aid_rng = Rng::stream(p.seed, kFirstAidStream);
  for (std::size_t h = 0; h < halls.size(); ++h) {
    const RectM& f = halls[h].floor;
    const std::size_t want = 1 + static_cast<std::size_t>(f.width() * f.height() / kFirstAidAreaPerSpot);
    std::vector<Point2> placed;
    for (std::size_t k = 0; k < want; ++k) {
      for (int attempt = 0; attempt < kPlacementAttempts; ++attempt) {
        const std::uint64_t side = aid_rng.below(4);
        const bool horizontal = side < 2;  // against the bottom / top wall
        const double lo = (horizontal ? f.x0 : f.y0) + kFirstAidCornerMargin;
        const double hi = (horizontal ? f.x1 : f.y1) - kFirstAidCornerMargin;
        if (!(hi > lo)) continue;
        const double along = aid_rng.uniform(lo, hi);
        Point2 q;
        if (side == 0)
          q = {along, f.y0 + kFirstAidWallOffset};
        else if (side == 1)
          q = {along, f.y1 - kFirstAidWallOffset};
        else if (side == 2)
          q = {f.x0 + kFirstAidWallOffset, along};
        else
          q = {f.x1 - kFirstAidWallOffset, along};
        bool ok = true;
        for (const std::size_t d : halls[h].doors) ok = ok && !contains(layout.door_zone(map.doors[d]), q);
        for (const RectM& m : hall_machines[h]) ok = ok && distance_to_rect(m, q) >= kFirstAidClearance;
        for (const Point2& o : placed) ok = ok && std::hypot(o.x - q.x, o.y - q.y) >= kFirstAidSpacing;
        if (!ok) continue;
        placed.push_back(q);
        break;
      }
    }
    map.first_aid.insert(map.first_aid.end(), placed.begin(), placed.end());
  }
  for (std::size_t h = 0; h < halls.size(); ++h) map.rooms.push_back({"hall " + std::to_string(h + 1), halls[h].floor});
}

// --------------------------------------------------------------- house --

void furnish_house(GeneratedMap& map, const Layout& layout, const std::vector<Leaf>& rooms,
                   const MapGeneratorParams& p) {
  Rng rng = Rng::stream(p.seed, kFurnitureStream);
  for (const Leaf& room : rooms) {
    const RectM& f = room.floor;
    const auto by_area = static_cast<std::uint64_t>(f.width() * f.height() / kFloorAreaPerFurniture);
    const std::uint64_t want = rng.below(1 + std::min(kMaxFurniturePerRoom, by_area));
    std::vector<RectM> placed;
    for (std::uint64_t k = 0; k < want; ++k) {
      for (int attempt = 0; attempt < kPlacementAttempts; ++attempt) {
        const double along = rng.uniform(kFurnitureMinSide, kFurnitureMaxLong);
        const double deep = rng.uniform(kFurnitureMinSide, kFurnitureMaxDeep);
        const std::uint64_t side = rng.below(5);  // against bottom, top, left, right wall, or free-standing
        // Where the piece may stand: the floor less the gap, except along the wall it stands against.
        RectM allowed = inflate(f, -kFurnitureGap);
        double w = along, h = deep;
        if (side == 0) {
          allowed.y0 = f.y0;
        } else if (side == 1) {
          allowed.y1 = f.y1;
        } else if (side == 2) {
          allowed.x0 = f.x0;
          std::swap(w, h);
        } else if (side == 3) {
          allowed.x1 = f.x1;
          std::swap(w, h);
        } else if (rng.below(2)) {
          std::swap(w, h);
        }
        if (w > allowed.width() || h > allowed.height()) continue;
        double x0 = rng.uniform(allowed.x0, allowed.x1 - w);
        double y0 = rng.uniform(allowed.y0, allowed.y1 - h);
        if (side == 0)
          y0 = f.y0;
        else if (side == 1)
          y0 = f.y1 - h;
        else if (side == 2)
          x0 = f.x0;
        else if (side == 3)
          x0 = f.x1 - w;
        const RectM piece{x0, y0, x0 + w, y0 + h};
        bool ok = true;
        for (const RectM& o : placed) ok = ok && !intersects(inflate(piece, kFurnitureGap), o);
        for (const std::size_t d : room.doors) ok = ok && !intersects(layout.door_zone(map.doors[d]), piece);
        if (!ok) continue;
        placed.push_back(piece);
        break;
      }
    }
    map.furniture.insert(map.furniture.end(), placed.begin(), placed.end());
  }

  // Names by size: the largest room is the living room, the smallest the bathroom.
  std::vector<std::size_t> order(rooms.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  const auto area = [&](std::size_t i) { return rooms[i].floor.width() * rooms[i].floor.height(); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return area(a) > area(b); });
  std::vector<std::string> names(rooms.size());
  constexpr std::size_t kMaxBedrooms = 4;
  std::size_t bedrooms = 0, others = 0;
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    std::string& n = names[order[rank]];
    if (rank == 0)
      n = "living room";
    else if (rank == 1)
      n = "kitchen";
    else if (rank + 1 == order.size() && order.size() >= 4)
      n = "bathroom";
    else if (bedrooms < kMaxBedrooms)
      n = "bedroom " + std::to_string(++bedrooms);
    else
      n = "room " + std::to_string(++others);
  }
  for (std::size_t i = 0; i < rooms.size(); ++i) map.rooms.push_back({names[i], rooms[i].floor});
}

// ----------------------------------------------------------- assembly --

void rasterize(const GeneratedMap& map, Raster& raster) {
  const bool border = map.params.unknown_border;
  std::fill(raster.cells.begin(), raster.cells.end(), border ? CellState::unknown : CellState::free);
  if (border) fill(raster, map.building, CellState::free);
  for (const RectM& w : map.walls) fill(raster, w, CellState::occupied);
  for (const Machine& m : map.machines) fill(raster, m.footprint(), CellState::occupied);
  for (const RectM& f : map.furniture) fill(raster, f, CellState::occupied);
}

// True when the free cells around `r` belong to two or more components: the
// obstacle separates them.
bool separates(const Raster& raster, const FreeRuns& runs, const RectM& r) {
  const CellRange c = cell_range(r, raster.resolution, raster.width, raster.height);
  std::uint32_t first = kNoLabel;
  bool two = false;
  const auto look = [&](std::int64_t x, std::int64_t y) {
    if (two || x < 0 || y < 0 || x >= raster.width || y >= raster.height) return;
    const std::uint32_t l = runs.label_at(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y));
    if (l == kNoLabel) return;
    if (first == kNoLabel)
      first = l;
    else if (l != first)
      two = true;
  };
  for (std::int64_t x = std::int64_t(c.x0) - 1; x <= std::int64_t(c.x1); ++x) {
    look(x, std::int64_t(c.y0) - 1);
    look(x, c.y1);
  }
  for (std::int64_t y = c.y0; y < std::int64_t(c.y1); ++y) {
    look(std::int64_t(c.x0) - 1, y);
    look(c.x1, y);
  }
  return two;
}

// The construction keeps the free space connected; what rasterization at a
// coarse resolution may still cut off is joined here: first by removing
// machines or furniture that separate components, then by carving passages.
std::size_t ensure_connected(GeneratedMap& map, Raster& raster) {
  std::size_t repairs = 0;
  for (int pass = 0; pass < kMaxObjectRepairPasses; ++pass) {
    const FreeRuns runs(raster.cells.data(), raster.width, raster.height);
    if (runs.count() <= 1) return repairs;
    const std::size_t before = map.machines.size() + map.furniture.size();
    std::erase_if(map.machines, [&](const Machine& m) { return separates(raster, runs, m.footprint()); });
    std::erase_if(map.furniture, [&](const RectM& f) { return separates(raster, runs, f); });
    const std::size_t removed = before - map.machines.size() - map.furniture.size();
    if (removed == 0) break;
    repairs += removed;
    rasterize(map, raster);
  }
  return repairs + carve_passages(raster);
}

void validate(const MapGeneratorParams& p, const PartitionRules& rules) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  for (const auto& [value, name] : {std::pair{p.width_m, "width_m"}, {p.height_m, "height_m"}}) {
    if (!std::isfinite(value) || value < kMinSideM) {
      fail(kWho, name, "expected at least " + number_text(kMinSideM) + " m, got " + number_text(value));
    }
  }
  if (!positive(p.resolution) || p.resolution > kMaxResolution) {
    fail(kWho, "resolution",
         "expected a positive number of metres per cell, at most " + number_text(kMaxResolution) + ", got " +
             number_text(p.resolution));
  }
  const double cells = std::round(p.width_m / p.resolution) * std::round(p.height_m / p.resolution);
  if (cells > double(kMaxCells)) {
    fail(kWho, "width_m, height_m",
         number_text(p.width_m) + " x " + number_text(p.height_m) + " m at " + number_text(p.resolution) +
             " m per cell is " + number_text(cells) + " cells, more than the " + std::to_string(kMaxCells) +
             " a map may have");
  }
  if (!positive(p.wall_thickness) || p.wall_thickness > kMaxWallThickness) {
    fail(kWho, "wall_thickness",
         "expected a positive number of metres up to " + number_text(kMaxWallThickness) + ", got " +
             number_text(p.wall_thickness));
  }
  if (p.door_width) {
    const double w = *p.door_width;
    const double widest = rules.min_side - p.wall_thickness - 2.0 * kDoorEndMargin;
    if (!positive(w) || w < kMinDoorCells * p.resolution) {
      fail(kWho, "door_width",
           "expected at least " + number_text(kMinDoorCells) + " cells (" + number_text(kMinDoorCells * p.resolution) +
               " m), got " + number_text(w));
    }
    if (w > widest) {
      fail(kWho, "door_width",
           number_text(w) + " m does not fit the " + to_string(p.style) + " style's narrowest wall (at most " +
               number_text(std::floor(widest * 1000.0) / 1000.0) + " m with " + number_text(p.wall_thickness) +
               " m walls)");
    }
  }
  if (p.machines && *p.machines > 0 && p.style != MapStyle::factory) {
    fail(kWho, "machines", "only the factory style places machines");
  }
}

// Coordinates to a micrometre, and never "-0".
double tidy(double v) {
  constexpr double kScale = 1e6;
  const double r = std::round(v * kScale) / kScale;
  return r == 0.0 ? 0.0 : r;
}

void emit_point(YAML::Emitter& out, const Point2& q) {
  out << YAML::Flow << YAML::BeginSeq << tidy(q.x) << tidy(q.y) << YAML::EndSeq;
}

void emit_rect(YAML::Emitter& out, const RectM& r) {
  out << YAML::Flow << YAML::BeginSeq << tidy(r.x0) << tidy(r.y0) << tidy(r.x1) << tidy(r.y1) << YAML::EndSeq;
}

}  // namespace

const char* to_string(MapStyle style) {
  return style == MapStyle::factory ? "factory" : "house";
}

MapStyle parse_map_style(std::string_view text, std::string_view field) {
  if (text == "factory") return MapStyle::factory;
  if (text == "house") return MapStyle::house;
  fail("", field, "expected factory or house, got '" + std::string(text) + "'");
}

RectM Machine::footprint() const {
  const double hx = 0.5 * (yaw == 0.0 ? size.x : size.y);
  const double hy = 0.5 * (yaw == 0.0 ? size.y : size.x);
  return {centre.x - hx, centre.y - hy, centre.x + hx, centre.y + hy};
}

double GeneratedMap::free_fraction() const {
  if (grid.cell_count() == 0) return 0.0;
  const auto free = std::count(grid.states().begin(), grid.states().end(), CellState::free);
  return double(free) / double(grid.cell_count());
}

GeneratedMap generate_map(const MapGeneratorParams& params) {
  const PartitionRules rules = rules_for(params);
  validate(params, rules);

  GeneratedMap map;
  map.params = params;
  Raster raster;
  raster.resolution = params.resolution;
  raster.width = static_cast<std::uint32_t>(std::llround(params.width_m / params.resolution));
  raster.height = static_cast<std::uint32_t>(std::llround(params.height_m / params.resolution));
  const double map_w = raster.width * params.resolution, map_h = raster.height * params.resolution;
  double border = 0.0;
  if (params.unknown_border) {
    // Whole cells, so the outer wall sits on the cell grid.
    border = std::min(kUnknownBorderM, kUnknownBorderFraction * std::min(map_w, map_h));
    border = std::max(1.0, std::round(border / params.resolution)) * params.resolution;
  }
  map.building = {border, border, map_w - border, map_h - border};

  Rng layout_rng = Rng::stream(params.seed, kLayoutStream);
  Layout layout(map, rules, params.wall_thickness, layout_rng);
  const std::vector<Leaf> leaves = layout.partition(map.building);
  if (params.style == MapStyle::factory) {
    furnish_factory(map, layout, leaves, params);
  } else {
    map.params.machines = 0;
    furnish_house(map, layout, leaves, params);
  }

  raster.cells.resize(std::size_t(raster.width) * raster.height);
  rasterize(map, raster);
  map.repairs = ensure_connected(map, raster);
  if (params.style == MapStyle::factory) map.params.machines = map.machines.size();

  map.grid = OccupancyGrid(raster.width, raster.height, params.resolution, Pose2{});
  for (std::uint32_t y = 0; y < raster.height; ++y) {
    const CellState* row = raster.row(y);
    for (std::uint32_t x = 0; x < raster.width; ++x) map.grid.set(x, y, row[x]);
  }
  return map;
}

std::string map_features_yaml(const GeneratedMap& map) {
  constexpr int kDigits = 12;  // micrometres on maps up to a few kilometres
  const MapGeneratorParams& p = map.params;
  YAML::Emitter out;
  out.SetDoublePrecision(kDigits);
  out << YAML::BeginMap;
  out << YAML::Key << "style" << YAML::Value << to_string(p.style);
  out << YAML::Key << "seed" << YAML::Value << p.seed;
  out << YAML::Key << "resolution" << YAML::Value << p.resolution;
  out << YAML::Key << "size_cells" << YAML::Value << YAML::Flow << YAML::BeginSeq << map.grid.width()
      << map.grid.height() << YAML::EndSeq;
  out << YAML::Key << "size_m" << YAML::Value;
  emit_point(out, {map.grid.width() * p.resolution, map.grid.height() * p.resolution});
  out << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginSeq << 0.0 << 0.0 << 0.0 << YAML::EndSeq;
  out << YAML::Key << "unknown_border" << YAML::Value << p.unknown_border;
  out << YAML::Key << "wall_thickness" << YAML::Value << p.wall_thickness;
  out << YAML::Key << "repairs" << YAML::Value << map.repairs;
  out << YAML::Key << "building" << YAML::Value;
  emit_rect(out, map.building);

  out << YAML::Key << "rooms" << YAML::Value << YAML::BeginSeq;
  for (const Room& r : map.rooms) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << r.name;
    out << YAML::Key << "rect" << YAML::Value;
    emit_rect(out, r.rect);
    out << YAML::Key << "centre" << YAML::Value;
    emit_point(out, r.rect.centre());
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  // Doors, machines and first-aid spots are flat records, readable as plugin
  // options ({file: FEATURES.yaml, key: machines} for rcll_machine).
  out << YAML::Key << "doors" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < map.doors.size(); ++i) {
    const Door& d = map.doors[i];
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << ("door_" + std::to_string(i + 1))
        << YAML::Key << "x" << YAML::Value << tidy(d.centre.x) << YAML::Key << "y" << YAML::Value << tidy(d.centre.y)
        << YAML::Key << "width" << YAML::Value << tidy(d.width) << YAML::Key << "yaw" << YAML::Value << d.yaw
        << YAML::EndMap;
  }
  out << YAML::EndSeq;

  // Machines in the rcll_machine plugin's form: centre, yaw, long side
  // (width), short side (depth), and which side of the machine frame (+y or
  // -y) is the input; the output is the opposite side.
  out << YAML::Key << "machines" << YAML::Value << YAML::BeginSeq;
  for (const Machine& m : map.machines) {
    const double ny = -std::sin(m.yaw) * m.input_normal.x + std::cos(m.yaw) * m.input_normal.y;
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << m.name << YAML::Key << "type"
        << YAML::Value << m.type << YAML::Key << "x" << YAML::Value << tidy(m.centre.x) << YAML::Key << "y"
        << YAML::Value << tidy(m.centre.y) << YAML::Key << "yaw" << YAML::Value << m.yaw << YAML::Key << "width"
        << YAML::Value << m.size.x << YAML::Key << "depth" << YAML::Value << m.size.y << YAML::Key << "input"
        << YAML::Value << (ny > 0.0 ? "+y" : "-y") << YAML::EndMap;
  }
  out << YAML::EndSeq;

  out << YAML::Key << "first_aid" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < map.first_aid.size(); ++i) {
    const Point2& q = map.first_aid[i];
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << ("first_aid_" + std::to_string(i + 1))
        << YAML::Key << "x" << YAML::Value << tidy(q.x) << YAML::Key << "y" << YAML::Value << tidy(q.y) << YAML::EndMap;
  }
  out << YAML::EndSeq;

  out << YAML::Key << "walls" << YAML::Value << YAML::BeginSeq;
  for (const RectM& w : map.walls) emit_rect(out, w);
  out << YAML::EndSeq;

  out << YAML::Key << "furniture" << YAML::Value << YAML::BeginSeq;
  for (const RectM& f : map.furniture) emit_rect(out, f);
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void save_map_features(const GeneratedMap& map, const std::filesystem::path& yaml) {
  write_file_atomic(yaml, map_features_yaml(map));
}

std::size_t count_free_components(const OccupancyGrid& grid) {
  return FreeRuns(grid.states().data(), grid.width(), grid.height()).count();
}

std::size_t connect_free_space(OccupancyGrid& grid) {
  Raster raster{grid.width(), grid.height(), grid.resolution(), grid.states()};
  const std::size_t carved = carve_passages(raster);
  if (carved == 0) return 0;
  for (std::uint32_t y = 0; y < grid.height(); ++y) {
    for (std::uint32_t x = 0; x < grid.width(); ++x) {
      if (raster.row(y)[x] == CellState::free && grid.state(x, y) != CellState::free) {
        grid.set(x, y, CellState::free);
      }
    }
  }
  return carved;
}

}  // namespace taws
