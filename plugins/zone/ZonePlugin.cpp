// The `zone` preference template: regions of the floor plan, each one
// preference function (id = region name), hard or soft.
//
//  hard_regions / soft_regions  ROB-IS preference records {name, x, y, radius,
//      std_dev}: hard -> f = 0 where radius - 2σ < d < radius + 2σ, else 1;
//      soft -> f = 1 - N(d; radius, σ) clipped to [0, 1] in that ring, else 1.
//  regions  general shapes (disc, ring, polygon): hard -> 0 inside, 1 outside;
//      soft 'epsilon' -> 1 - ε inside, 1 outside; soft 'smooth' ->
//      1 - ε exp(-s² / (2σ²)) with s the distance to the shape (0 inside);
//      'reference' (discs only) -> the ROB-IS rule above.
//
// Only the first two coordinates of a configuration are used. Every region
// is also declared as host-evaluated primitives (plugin.h), so that the host
// scores them in batches, on the GPU too; evaluate computes the same values.
#include <taws/plugin.h>
#include <taws/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "common/RingGeometry.h"

namespace taws_builtin {
namespace {

namespace sdk = taws::sdk;

constexpr const char* kTemplate = "zone";
constexpr const char* kHardRegions = "hard_regions";
constexpr const char* kSoftRegions = "soft_regions";
constexpr const char* kRegions = "regions";
// Host API entries used: options, records, map_info (and log when there).
constexpr std::size_t kApiNeeded = TAWS_SDK_SIZE_THROUGH(taws_host_api, map_info);
// Configurations per block of the polygon loops (scratch space on the stack).
constexpr std::uint64_t kBlock = 256;

// ------------------------------------------------------ declarations -- //

// hard_regions and soft_regions: the fields of ROB-IS preference records.
const taws_field_decl kRobisFields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, nullptr, 0, 0, "the region; the preference's id"},
    {sizeof(taws_field_decl), "x", TAWS_OPTION_REAL, nullptr, -kMaxCoordinate, kMaxCoordinate,
     "centre x, metres (world frame)"},
    {sizeof(taws_field_decl), "y", TAWS_OPTION_REAL, nullptr, -kMaxCoordinate, kMaxCoordinate,
     "centre y, metres (world frame)"},
    {sizeof(taws_field_decl), "radius", TAWS_OPTION_REAL, nullptr, 0, kMaxLength, "ring radius, metres"},
    {sizeof(taws_field_decl), "std_dev", TAWS_OPTION_REAL, nullptr, 0, kMaxLength,
     "spread, metres (> 0): the region is radius - 2 std_dev < d < radius + 2 std_dev"},
    {sizeof(taws_field_decl), "type", TAWS_OPTION_STRING, "''", 0, 0, "ignored (ROB-IS labels records)"},
};

const taws_field_decl kRegionFields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, nullptr, 0, 0, "the region; the preference's id"},
    {sizeof(taws_field_decl), "kind", TAWS_OPTION_STRING, nullptr, 0, 0,
     "hard (never stop there) or soft (stopping there costs)"},
    {sizeof(taws_field_decl), "shape", TAWS_OPTION_STRING, "disc", 0, 0, "disc, ring or polygon"},
    {sizeof(taws_field_decl), "x", TAWS_OPTION_REAL, "0", -kMaxCoordinate, kMaxCoordinate,
     "centre x of a disc or ring, metres"},
    {sizeof(taws_field_decl), "y", TAWS_OPTION_REAL, "0", -kMaxCoordinate, kMaxCoordinate,
     "centre y of a disc or ring, metres"},
    {sizeof(taws_field_decl), "radius", TAWS_OPTION_REAL, "0", 0, kMaxLength, "disc radius, metres (> 0)"},
    {sizeof(taws_field_decl), "inner", TAWS_OPTION_REAL, "0", 0, kMaxLength, "ring inner radius, metres"},
    {sizeof(taws_field_decl), "outer", TAWS_OPTION_REAL, "0", 0, kMaxLength, "ring outer radius, metres (> inner)"},
    {sizeof(taws_field_decl), "points", TAWS_OPTION_REAL_LIST, "[]", 0, kMaxListLength,
     "polygon vertices x0, y0, x1, y1, ... (at least 3, either orientation, not "
     "self-intersecting)"},
    {sizeof(taws_field_decl), "profile", TAWS_OPTION_STRING, "epsilon", 0, 0,
     "soft regions: epsilon (1 - epsilon inside), smooth (1 - epsilon exp(-s^2 / (2 std_dev^2)), s "
     "the "
     "distance to the shape) or reference (discs: the ROB-IS rule with radius, std_dev)"},
    {sizeof(taws_field_decl), "epsilon", TAWS_OPTION_REAL, "0.1", 0, 1,
     "depth of a soft region's dip: f stays in [1 - epsilon, 1]"},
    {sizeof(taws_field_decl), "std_dev", TAWS_OPTION_REAL, "0", 0, kMaxLength,
     "metres (> 0): width of the smooth profile, spread of the reference profile"},
};

const taws_option_decl kOptions[] = {
    {sizeof(taws_option_decl), kHardRegions, TAWS_OPTION_RECORDS, "[]", 0, kMaxListLength, nullptr,
     "ROB-IS hard preferences: f = 0 where radius - 2 std_dev < d < radius + 2 std_dev, else 1", kRobisFields,
     sdk::count_of(kRobisFields), "hard_prefs"},
    {sizeof(taws_option_decl), kSoftRegions, TAWS_OPTION_RECORDS, "[]", 0, kMaxListLength, nullptr,
     "ROB-IS soft preferences: f = 1 - N(d; radius, std_dev) clipped to [0, 1] in that ring, else "
     "1",
     kRobisFields, sdk::count_of(kRobisFields), "soft_prefs"},
    {sizeof(taws_option_decl), kRegions, TAWS_OPTION_RECORDS, "[]", 0, kMaxListLength, nullptr,
     "general regions: discs, rings and polygons, hard or soft", kRegionFields, sdk::count_of(kRegionFields),
     "regions"},
};

// ------------------------------------------------------------ regions -- //

enum class Kind { hard, soft };
enum class Shape { disc, ring, polygon };
enum class Profile { reference, epsilon, smooth };

// One polygon edge from (x0, y0) to (x1, y1), prepared for the crossing test
// and the point-to-segment distance.
struct Edge {
  double x0, y0, y1;
  double ex, ey;      // x1 - x0, y1 - y0
  double inv_len_sq;  // 1 / |e|² (0 for a degenerate edge)
  double x_per_y;     // ex / ey (0 when horizontal: such edges never cross)
};

struct Region {
  std::string id;
  Kind kind = Kind::hard;
  Shape shape = Shape::disc;
  Profile profile = Profile::epsilon;
  double cx = 0.0, cy = 0.0;
  double radius = 0.0, inner = 0.0, outer = 0.0;
  double epsilon = 0.0;
  double std_dev = 0.0;
  Ring reference;                  // Profile::reference
  std::vector<Edge> edges;         // Shape::polygon
  std::span<const double> points;  // Shape::polygon: the option's numbers (they live as long as the instance)
};

struct ZoneSet {
  const taws_host_api* api = nullptr;
  std::vector<Region> regions;
  sdk::ScoreDeclaration primitives;  // the same functions for the host (declare_primitives)
};

// ------------------------------------------------------- evaluation -- //

// f of a region given for each configuration its distance s to the shape
// (0 inside): the hard, epsilon and smooth profiles.
void apply_profile(const Region& r, const double* s, std::uint64_t n, float* out) {
  if (r.kind == Kind::hard) {
    for (std::uint64_t i = 0; i < n; ++i) out[i] = s[i] > 0.0 ? 1.0f : 0.0f;
  } else if (r.profile == Profile::epsilon) {
    const float inside = static_cast<float>(1.0 - r.epsilon);
    for (std::uint64_t i = 0; i < n; ++i) out[i] = s[i] > 0.0 ? 1.0f : inside;
  } else {
    const double k = -0.5 / (r.std_dev * r.std_dev), eps = r.epsilon;
    for (std::uint64_t i = 0; i < n; ++i) out[i] = static_cast<float>(1.0 - eps * std::exp(k * s[i] * s[i]));
  }
}

// The ROB-IS rule: hard -> 0 in the ring, soft -> clip(1 - N(d)) in the ring; 1 outside.
void evaluate_reference(const Region& r, const double* x, const double* y, std::uint64_t n, float* out) {
  const Ring& ring = r.reference;
  const double cx = ring.cx, cy = ring.cy, lo = ring.inner_sq, hi = ring.outer_sq;
  if (r.kind == Kind::hard) {
    for (std::uint64_t i = 0; i < n; ++i) {
      const double dx = x[i] - cx, dy = y[i] - cy;
      const double d_sq = dx * dx + dy * dy;
      out[i] = ((d_sq > lo) & (d_sq < hi)) ? 0.0f : 1.0f;
    }
    return;
  }
  const double mu = ring.radius, k = -0.5 / (ring.std_dev * ring.std_dev);
  const double peak = 1.0 / (ring.std_dev * std::sqrt(2.0 * std::numbers::pi));
  for (std::uint64_t i = 0; i < n; ++i) {
    const double dx = x[i] - cx, dy = y[i] - cy;
    const double d_sq = dx * dx + dy * dy;
    const double u = std::sqrt(d_sq) - mu;
    const double f = std::clamp(1.0 - peak * std::exp(k * u * u), 0.0, 1.0);
    out[i] = ((d_sq > lo) & (d_sq < hi)) ? static_cast<float>(f) : 1.0f;
  }
}

// Distance to a disc or ring (0 inside), for one block.
void circle_distance(const Region& r, const double* x, const double* y, std::uint64_t n, double* s) {
  const double cx = r.cx, cy = r.cy;
  const double lo = r.shape == Shape::disc ? 0.0 : r.inner;
  const double hi = r.shape == Shape::disc ? r.radius : r.outer;
  for (std::uint64_t i = 0; i < n; ++i) {
    const double dx = x[i] - cx, dy = y[i] - cy;
    const double d = std::sqrt(dx * dx + dy * dy);
    s[i] = std::max(std::max(lo - d, d - hi), 0.0);
  }
}

// Distance to a polygon (0 inside, crossing-number rule), for one block.
// Without kDistance, outside points get s = 1 (only inside / outside matters).
template <bool kDistance>
void polygon_distance(const Region& r, const double* x, const double* y, std::uint64_t n, double* s) {
  // The crossing parity as +1 / -1 and the squared distance, both in double
  // lanes, so that the edge loop vectorises.
  double parity[kBlock];
  double best[kBlock];
  std::fill(parity, parity + n, 1.0);
  if constexpr (kDistance) std::fill(best, best + n, std::numeric_limits<double>::infinity());
  for (const Edge& e : r.edges) {
    for (std::uint64_t i = 0; i < n; ++i) {
      const double px = x[i], py = y[i];
      const bool crosses = ((e.y0 > py) != (e.y1 > py)) & (px < e.x0 + (py - e.y0) * e.x_per_y);
      parity[i] = crosses ? -parity[i] : parity[i];
      if constexpr (kDistance) {
        const double wx = px - e.x0, wy = py - e.y0;
        const double t = std::clamp((wx * e.ex + wy * e.ey) * e.inv_len_sq, 0.0, 1.0);
        const double qx = wx - t * e.ex, qy = wy - t * e.ey;
        best[i] = std::min(best[i], qx * qx + qy * qy);
      }
    }
  }
  for (std::uint64_t i = 0; i < n; ++i) {
    const bool inside = parity[i] < 0.0;
    if constexpr (kDistance) {
      s[i] = inside ? 0.0 : std::sqrt(best[i]);
    } else {
      s[i] = inside ? 0.0 : 1.0;
    }
  }
}

void evaluate_region(const Region& r, const double* x, const double* y, std::uint64_t n, float* out) {
  if (r.profile == Profile::reference) {
    evaluate_reference(r, x, y, n, out);
    return;
  }
  const bool smooth = r.kind == Kind::soft && r.profile == Profile::smooth;
  double s[kBlock];
  for (std::uint64_t base = 0; base < n; base += kBlock) {
    const std::uint64_t m = std::min(kBlock, n - base);
    if (r.shape != Shape::polygon) {
      circle_distance(r, x + base, y + base, m, s);
    } else if (smooth) {
      polygon_distance<true>(r, x + base, y + base, m, s);
    } else {
      polygon_distance<false>(r, x + base, y + base, m, s);
    }
    apply_profile(r, s, m, out + base);
  }
}

// ---------------------------------------------------------- creation -- //

Kind parse_kind(const std::string& v, const sdk::Record& record) {
  if (v == "hard") return Kind::hard;
  if (v == "soft") return Kind::soft;
  record.fail("kind", "expected hard or soft, got '" + v + "'");
}
Shape parse_shape(const std::string& v, const sdk::Record& record) {
  if (v == "disc") return Shape::disc;
  if (v == "ring") return Shape::ring;
  if (v == "polygon") return Shape::polygon;
  record.fail("shape", "expected disc, ring or polygon, got '" + v + "'");
}
Profile parse_profile(const std::string& v, const sdk::Record& record) {
  if (v == "reference") return Profile::reference;
  if (v == "epsilon") return Profile::epsilon;
  if (v == "smooth") return Profile::smooth;
  record.fail("profile", "expected reference, epsilon or smooth, got '" + v + "'");
}

// A non-empty name, unique across the three options; `seen` maps names to
// "<option> record <index>".
void check_name(const std::string& name, const sdk::Record& record, std::map<std::string, std::string>& seen) {
  if (name.empty()) record.fail("name", "must not be empty");
  const auto [it, fresh] =
      seen.emplace(name, std::string(record.option()) + " record " + std::to_string(record.index()));
  if (!fresh) {
    record.fail("name", "'" + name + "' is already used by " + it->second + " (preference ids must be unique)");
  }
}

// hard_regions / soft_regions: ROB-IS records, the reference profile on a disc.
void read_robis(const sdk::OptionReader& options, const char* option, Kind kind,
                std::map<std::string, std::string>& seen, std::vector<Region>& out) {
  const std::uint64_t count = options.record_count(option);
  for (std::uint64_t i = 0; i < count; ++i) {
    sdk::Record record = options.record(option, i);
    Region r;
    r.id = record.string("name");
    record.set_label(r.id);
    check_name(r.id, record, seen);
    r.kind = kind;
    r.shape = Shape::disc;
    r.profile = Profile::reference;
    r.cx = record.real("x");
    r.cy = record.real("y");
    r.radius = record.real("radius");
    r.std_dev = record.real("std_dev");
    if (!(r.std_dev > 0.0)) record.fail("std_dev", "must be > 0, got " + sdk::format_number(r.std_dev));
    if (!(r.radius >= 0.0)) record.fail("radius", "must be >= 0, got " + sdk::format_number(r.radius));
    r.reference = Ring::make(r.cx, r.cy, r.radius, r.std_dev);
    out.push_back(std::move(r));
  }
}

void build_polygon(Region& r, std::span<const double> points, const sdk::Record& record) {
  if (points.size() % 2 != 0) {
    record.fail("points", "expected pairs x0, y0, x1, y1, ..., got " + std::to_string(points.size()) + " numbers");
  }
  const std::size_t n = points.size() / 2;
  if (n < 3) {
    record.fail("points", "a polygon needs at least 3 vertices, got " + std::to_string(n));
  }
  double twice_area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const double x0 = points[2 * i], y0 = points[2 * i + 1];
    const double x1 = points[2 * j], y1 = points[2 * j + 1];
    if (!std::isfinite(x0) || !std::isfinite(y0)) record.fail("points", "numbers must be finite");
    twice_area += x0 * y1 - x1 * y0;
    Edge e{};
    e.x0 = x0;
    e.y0 = y0;
    e.y1 = y1;
    e.ex = x1 - x0;
    e.ey = y1 - y0;
    const double len_sq = e.ex * e.ex + e.ey * e.ey;
    e.inv_len_sq = len_sq > 0.0 ? 1.0 / len_sq : 0.0;
    e.x_per_y = e.ey != 0.0 ? e.ex / e.ey : 0.0;
    r.edges.push_back(e);
  }
  if (twice_area == 0.0) record.fail("points", "the polygon has zero area");
}

// regions: general shapes.
void read_general(const sdk::OptionReader& options, std::map<std::string, std::string>& seen,
                  std::vector<Region>& out) {
  const std::uint64_t count = options.record_count(kRegions);
  for (std::uint64_t i = 0; i < count; ++i) {
    sdk::Record record = options.record(kRegions, i);
    Region r;
    r.id = record.string("name");
    record.set_label(r.id);
    check_name(r.id, record, seen);
    r.kind = parse_kind(record.string("kind"), record);
    r.shape = parse_shape(record.string("shape"), record);
    r.profile = parse_profile(record.string("profile"), record);
    r.cx = record.real("x");
    r.cy = record.real("y");
    r.radius = record.real("radius");
    r.inner = record.real("inner");
    r.outer = record.real("outer");
    r.epsilon = record.real("epsilon");
    r.std_dev = record.real("std_dev");
    const std::span<const double> points = record.real_list("points");

    if (!(r.epsilon >= 0.0 && r.epsilon <= 1.0)) {
      record.fail("epsilon", "must be in [0, 1], got " + sdk::format_number(r.epsilon));
    }
    if (r.profile == Profile::smooth && r.kind == Kind::hard) {
      record.fail("profile", "'smooth' is for soft regions (a hard region is 0 inside its shape)");
    }
    if (r.profile == Profile::reference && r.shape != Shape::disc) {
      record.fail("profile", "'reference' applies to discs only");
    }
    if ((r.profile == Profile::smooth || r.profile == Profile::reference) && !(r.std_dev > 0.0)) {
      record.fail("std_dev", std::string("must be > 0 for profile '") +
                                 (r.profile == Profile::smooth ? "smooth" : "reference") + "', got " +
                                 sdk::format_number(r.std_dev));
    }
    if (r.shape != Shape::polygon && !points.empty()) {
      record.fail("points", std::string("only polygons take points (this region is a ") +
                                (r.shape == Shape::disc ? "disc" : "ring") + ")");
    }
    switch (r.shape) {
      case Shape::disc:
        if (r.profile == Profile::reference) {
          if (!(r.radius >= 0.0)) record.fail("radius", "must be >= 0, got " + sdk::format_number(r.radius));
          r.reference = Ring::make(r.cx, r.cy, r.radius, r.std_dev);
        } else if (!(r.radius > 0.0)) {
          record.fail("radius", "a disc needs radius > 0, got " + sdk::format_number(r.radius));
        }
        break;
      case Shape::ring:
        if (!(r.inner >= 0.0 && r.inner < r.outer)) {
          record.fail("fields 'inner', 'outer': a ring needs 0 <= inner < outer, got inner " +
                      sdk::format_number(r.inner) + ", outer " + sdk::format_number(r.outer));
        }
        break;
      case Shape::polygon:
        build_polygon(r, points, record);
        r.points = points;
        break;
    }
    out.push_back(std::move(r));
  }
}

// The regions as host-evaluated primitives: the rules of evaluate_region(),
// number for number. The ROB-IS rule is the open annulus
// radius - 2σ < d < radius + 2σ with 0 (hard) or 1 - N(d) clipped (soft)
// inside; the general shapes are closed, hard 0 inside, soft epsilon or smooth.
void declare_primitives(ZoneSet& set) {
  namespace prim = sdk::primitive;
  for (const Region& r : set.regions) {
    std::vector<taws_primitive> p;
    if (r.profile == Profile::reference) {
      const double inner = r.radius - kRingHalfWidthSigmas * r.std_dev;
      const double outer = r.radius + kRingHalfWidthSigmas * r.std_dev;
      p.push_back(prim::annulus(r.cx, r.cy, inner, outer, TAWS_PRIMITIVE_OPEN));
      p.push_back(r.kind == Kind::hard ? prim::values(0.0f, 1.0f)
                                       : prim::normal_dip(r.cx, r.cy, r.radius, r.std_dev, 1.0f));
    } else {
      switch (r.shape) {
        case Shape::disc:
          p.push_back(prim::disc(r.cx, r.cy, r.radius));
          break;
        case Shape::ring:
          p.push_back(prim::annulus(r.cx, r.cy, r.inner, r.outer));
          break;
        case Shape::polygon:
          p.push_back(prim::polygon(r.points));
          break;
      }
      if (r.kind == Kind::hard) {
        p.push_back(prim::values(0.0f, 1.0f));
      } else if (r.profile == Profile::epsilon) {
        p.push_back(prim::epsilon(r.epsilon));
      } else {
        p.push_back(prim::smooth(r.epsilon, r.std_dev));
      }
    }
    set.primitives.add(p);
  }
  set.primitives.seal();
}

// ---------------------------------------------------------- callbacks -- //

taws_status create(const taws_create_args* args, void** instance) noexcept {
  return sdk::create_instance(args, instance, kApiNeeded, [](const taws_create_args& a) {
    const sdk::OptionReader options(a);
    auto set = std::make_unique<ZoneSet>();
    set->api = a.api;
    std::map<std::string, std::string> seen;
    read_robis(options, kHardRegions, Kind::hard, seen, set->regions);
    read_robis(options, kSoftRegions, Kind::soft, seen, set->regions);
    read_general(options, seen, set->regions);
    const std::uint32_t dim = sdk::space_dimension(a);
    if (dim < 2) {
      sdk::fail(TAWS_STATUS_UNSUPPORTED,
                "needs a configuration space of dimension >= 2 (it uses x, y), the scene has "
                "dimension " +
                    std::to_string(dim));
    }
    if (set->regions.empty()) {
      sdk::log(a.api, a.host, TAWS_LOG_WARNING, (sdk::instance_label(kTemplate, a) + ": no regions given").c_str());
    }
    declare_primitives(*set);
    return set;
  });
}

taws_status preference_count(void* instance, std::uint64_t* count, taws_error* error) noexcept {
  const auto* set = static_cast<const ZoneSet*>(instance);
  if (!set || !count) return TAWS_STATUS_INVALID_ARGUMENT;
  *count = set->regions.size();
  return TAWS_STATUS_OK;
}

taws_status preference_info(void* instance, std::uint64_t index, taws_preference_info* out,
                            taws_error* error) noexcept {
  const auto* set = static_cast<const ZoneSet*>(instance);
  if (!set || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  if (index >= set->regions.size()) {
    sdk::report(set->api, error, "preference_info", "preference index out of range");
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  const Region& r = set->regions[index];
  TAWS_SDK_SET_FIELD(out, id, r.id.c_str());
  TAWS_SDK_SET_FIELD(out, name, r.id.c_str());
  TAWS_SDK_SET_FIELD(out, kind, std::uint32_t(r.kind == Kind::hard ? TAWS_PREFERENCE_HARD : TAWS_PREFERENCE_SOFT));
  return TAWS_STATUS_OK;
}

taws_status evaluate(const taws_evaluate_args* args) noexcept {
  if (!sdk::call_args_ok(args)) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& set = *static_cast<const ZoneSet*>(args->instance);
  return sdk::guarded(set.api, args->error, "evaluate", [&] {
    if (!sdk::check_evaluate(*args, set.regions.size(), 2)) return;
    const std::uint64_t n = args->batch->count;
    const double* x = args->batch->axes[0];
    const double* y = args->batch->axes[1];
    for (std::uint64_t j = 0; j < args->count; ++j) {
      evaluate_region(set.regions[args->first + j], x, y, n, args->out + j * args->out_stride);
    }
  });
}

const taws_preference_template kZoneTemplate = {
    sizeof(taws_preference_template),
    kTemplate,
    "regions to avoid (hard) or to prefer not to stop in (soft): ROB-IS preference records, discs, "
    "rings "
    "and polygons",
    kOptions,
    sdk::count_of(kOptions),
    0,
    create,
    sdk::destroy_instance<ZoneSet>,
    preference_count,
    preference_info,
    evaluate,
    sdk::declared_primitives<ZoneSet, &ZoneSet::primitives>,
};

const taws_preference_template* const kPreferenceTemplates[] = {&kZoneTemplate};

const taws_plugin_library kLibrary = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    "taws-builtin-zone",
    "0.2.0",
    "built-in region preferences",
    nullptr,
    0,
    kPreferenceTemplates,
    1,
    nullptr,
    0,
};

}  // namespace
}  // namespace taws_builtin

extern "C" TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query,
                                                            const taws_plugin_library** library) {
  return taws::sdk::negotiate(query, library, taws_builtin::kLibrary, taws_builtin::kApiNeeded);
}
