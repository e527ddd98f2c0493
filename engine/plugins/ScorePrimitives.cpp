#include "taws/plugins/ScorePrimitives.h"

#include <cmath>
#include <cstring>

#include "taws/collision/GridCollisionChecker.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/plugins/PluginHost.h"

namespace taws {

namespace {

// Limits that keep one declaration from asking the GPU for absurd loops.
constexpr std::uint32_t kMaxPrimitives = 256;  // per function
constexpr std::uint32_t kMaxPolygonVertices = 1u << 20;

// The size of the version-1 structs: what struct_size must at least be.
constexpr std::size_t kTableV1 = offsetof(taws_score_primitives, functions) + sizeof(void*);
constexpr std::size_t kFunctionV1 = offsetof(taws_score_function, primitives) + sizeof(void*);
constexpr std::size_t kPrimitiveV1 = offsetof(taws_primitive, outside) + sizeof(float);

const char* kind_name(std::uint32_t kind) {
  switch (kind) {
    case TAWS_PRIMITIVE_DISC:
      return "disc";
    case TAWS_PRIMITIVE_ANNULUS:
      return "annulus";
    case TAWS_PRIMITIVE_SECTOR:
      return "sector";
    case TAWS_PRIMITIVE_POLYGON:
      return "polygon";
    case TAWS_PRIMITIVE_LINE_OF_SIGHT:
      return "line_of_sight";
    case TAWS_PRIMITIVE_VALUES:
      return "values";
    case TAWS_PRIMITIVE_EPSILON:
      return "epsilon";
    case TAWS_PRIMITIVE_GAUSSIAN:
      return "gaussian";
    case TAWS_PRIMITIVE_NORMAL_DIP:
      return "normal_dip";
    case TAWS_PRIMITIVE_SMOOTH:
      return "smooth";
    default:
      return nullptr;
  }
}

bool is_region(std::uint32_t kind) {
  return kind >= TAWS_PRIMITIVE_DISC && kind <= TAWS_PRIMITIVE_POLYGON;
}
bool is_profile(std::uint32_t kind) {
  return kind >= TAWS_PRIMITIVE_VALUES && kind <= TAWS_PRIMITIVE_SMOOTH;
}
bool is_round(std::uint32_t kind) {
  return kind >= TAWS_PRIMITIVE_DISC && kind <= TAWS_PRIMITIVE_SECTOR;
}

std::uint32_t allowed_flags(std::uint32_t kind) {
  if (is_round(kind)) return TAWS_PRIMITIVE_OPEN;
  if (kind == TAWS_PRIMITIVE_LINE_OF_SIGHT) return TAWS_PRIMITIVE_EXEMPT_TARGET_CELL;
  return 0;
}

// Element k of a C array whose elements are `stride` bytes apart.
template <class T>
const T& element(const T* array, std::size_t stride, std::size_t k) {
  return *reinterpret_cast<const T*>(reinterpret_cast<const unsigned char*>(array) + k * stride);
}

// Checks one declaration and writes its program; every failure is one line.
class Reader {
 public:
  Reader(std::span<const std::string> ids, bool activity, const PluginHost& host, const std::string& context,
         std::vector<bool> hard)
      : ids_(ids), activity_(activity), hard_(std::move(hard)), host_(host), context_(context) {}

  void read(const taws_score_primitives& table, kernels::ScoreProgramData& data) {
    if (table.struct_size < kTableV1)
      fail("the table is truncated (struct_size " + std::to_string(table.struct_size) + ")");
    if (table.version == 0 || table.version > TAWS_SCORE_PRIMITIVES_VERSION) {
      const std::string reads = TAWS_SCORE_PRIMITIVES_VERSION == 1
                                    ? std::string("version 1")
                                    : "versions 1 to " + std::to_string(TAWS_SCORE_PRIMITIVES_VERSION);
      fail("version " + std::to_string(table.version) + " is not supported (this taws reads " + reads + ")");
    }
    if (table.function_count != ids_.size()) {
      fail("declares " + std::to_string(table.function_count) + " functions, the instance has " +
           std::to_string(ids_.size()));
    }
    if (ids_.empty()) return;
    if (!table.functions) fail("no function list");
    const std::size_t stride = table.functions[0].struct_size;
    if (stride < kFunctionV1) fail("function 0 is truncated (struct_size " + std::to_string(stride) + ")");
    const std::size_t dimension = host_.space() ? host_.space()->dimension() : 0;
    if (dimension < 2) {
      fail("the primitives read coordinates x and y, the scene has dimension " + std::to_string(dimension));
    }
    kernels::ScoreProgramBuilder builder(data);
    for (std::size_t j = 0; j < ids_.size(); ++j) {
      function_ = j;
      read_function(element(table.functions, stride, j), stride, builder);
    }
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw Error(context_ + ": score_primitives: " + message); }
  std::string where() const {
    std::string s = "function " + std::to_string(function_) + " ('" + ids_[function_] + "')";
    if (primitive_ != kNone) s += ", primitive " + std::to_string(primitive_) + " (" + kind_ + ")";
    return s;
  }
  [[noreturn]] void fail_here(const std::string& message) const { fail(where() + ": " + message); }

  void finite(const char* field, double v) const {
    if (!std::isfinite(v))
      fail_here(std::string("field '") + field + "' must be a finite number, got " + format_double(v));
  }
  void positive(const char* field, double v) const {
    if (!(std::isfinite(v) && v > 0.0)) {
      fail_here(std::string("field '") + field + "' must be a finite number > 0, got " + format_double(v));
    }
  }
  void unit(const char* field, double v) const {
    if (!(v >= 0.0 && v <= 1.0))
      fail_here(std::string("field '") + field + "' must be in [0, 1], got " + format_double(v));
  }
  bool hard() const { return !activity_ && function_ < hard_.size() && hard_[function_]; }
  // A value the function may take: [0, 1] for activities and soft
  // preferences, 0 or 1 for hard preferences (plugin.h, taws_preference_kind).
  void value(const char* field, float v) const {
    const bool ok = hard() ? (v == 0.0f || v == 1.0f) : (v >= 0.0f && v <= 1.0f);
    if (!ok) {
      fail_here(std::string("field '") + field + "' must be " +
                (hard()      ? "0 or 1 (a hard preference)"
                 : activity_ ? "in [0, 1]"
                             : "in [0, 1] (a soft preference)") +
                " (the function's value), got " + format_double(v));
    }
  }

  void read_function(const taws_score_function& f, std::size_t stride, kernels::ScoreProgramBuilder& builder) {
    primitive_ = kNone;
    if (f.struct_size != stride) {
      fail_here("struct_size " + std::to_string(f.struct_size) + " differs from function 0's (" +
                std::to_string(stride) + ")");
    }
    if (f.primitive_count > kMaxPrimitives) {
      fail_here(std::to_string(f.primitive_count) + " primitives, at most " + std::to_string(kMaxPrimitives));
    }
    if (f.primitive_count && !f.primitives) fail_here("no primitive list");
    const std::size_t pstride = f.primitive_count ? f.primitives[0].struct_size : 0;
    if (f.primitive_count && pstride < kPrimitiveV1) {
      fail_here("primitive 0 is truncated (struct_size " + std::to_string(pstride) + ")");
    }
    // First every check, then the program in a fixed order: regions, profile, gates.
    const taws_primitive* profile = nullptr;
    std::size_t profile_index = 0, regions = 0;
    const taws_primitive* region = nullptr;
    for (std::uint32_t k = 0; k < f.primitive_count; ++k) {
      const taws_primitive& p = element(f.primitives, pstride, k);
      primitive_ = k;
      const char* name = kind_name(p.kind);
      kind_ = name ? name : "?";
      if (!name) {
        primitive_ = kNone;
        fail_here("primitive " + std::to_string(k) + ": unknown kind " + std::to_string(p.kind));
      }
      if (p.struct_size != pstride) {
        fail_here("struct_size " + std::to_string(p.struct_size) + " differs from primitive 0's (" +
                  std::to_string(pstride) + ")");
      }
      if (p.flags & ~allowed_flags(p.kind)) fail_here("flags " + std::to_string(p.flags) + " are not defined for it");
      check(p);
      if (is_profile(p.kind) && p.kind != TAWS_PRIMITIVE_VALUES && hard()) {
        fail_here("a hard preference takes 0 or 1 only: its profile can be VALUES alone");
      }
      if (is_profile(p.kind)) {
        if (profile) fail_here("a second profile (the first is primitive " + std::to_string(profile_index) + ")");
        profile = &p;
        profile_index = k;
      }
      if (is_region(p.kind)) {
        ++regions;
        region = &p;
      }
    }
    if (profile && profile->kind == TAWS_PRIMITIVE_SMOOTH) {
      primitive_ = static_cast<std::uint32_t>(profile_index);
      kind_ = "smooth";
      if (regions != 1) fail_here("needs exactly one region, the function has " + std::to_string(regions));
      if (region->kind == TAWS_PRIMITIVE_SECTOR) fail_here("needs a disc, annulus or polygon, not a sector");
    }
    builder.begin_function();
    for (std::uint32_t k = 0; k < f.primitive_count; ++k) {
      const taws_primitive& p = element(f.primitives, pstride, k);
      const bool open = (p.flags & TAWS_PRIMITIVE_OPEN) != 0;
      switch (p.kind) {
        case TAWS_PRIMITIVE_DISC:
          builder.add_disc(p.x, p.y, p.radius, open);
          break;
        case TAWS_PRIMITIVE_ANNULUS:
          builder.add_annulus(p.x, p.y, p.inner, p.outer, open);
          break;
        case TAWS_PRIMITIVE_SECTOR:
          builder.add_sector(p.x, p.y, p.inner, p.outer, p.angle, p.arclen, open);
          break;
        case TAWS_PRIMITIVE_POLYGON:
          builder.add_polygon(p.points, p.point_count);
          break;
        default:
          break;
      }
    }
    if (profile) {
      const taws_primitive& p = *profile;
      switch (p.kind) {
        case TAWS_PRIMITIVE_VALUES:
          builder.set_values(p.inside, p.outside);
          break;
        case TAWS_PRIMITIVE_EPSILON:
          builder.set_epsilon(p.epsilon);
          break;
        case TAWS_PRIMITIVE_GAUSSIAN:
          builder.set_gaussian(p.x, p.y, p.mean, p.std_dev, p.outside);
          break;
        case TAWS_PRIMITIVE_NORMAL_DIP:
          builder.set_normal_dip(p.x, p.y, p.mean, p.std_dev, p.outside);
          break;
        case TAWS_PRIMITIVE_SMOOTH:
          builder.set_smooth(p.epsilon, p.std_dev);
          break;
        default:
          break;
      }
    }
    for (std::uint32_t k = 0; k < f.primitive_count; ++k) {
      const taws_primitive& p = element(f.primitives, pstride, k);
      if (p.kind == TAWS_PRIMITIVE_LINE_OF_SIGHT) {
        builder.add_line_of_sight(p.x, p.y, p.outside, (p.flags & TAWS_PRIMITIVE_EXEMPT_TARGET_CELL) != 0);
      }
    }
  }

  void check(const taws_primitive& p) const {
    switch (p.kind) {
      case TAWS_PRIMITIVE_DISC:
        finite("x", p.x);
        finite("y", p.y);
        positive("radius", p.radius);
        break;
      case TAWS_PRIMITIVE_ANNULUS:
      case TAWS_PRIMITIVE_SECTOR:
        finite("x", p.x);
        finite("y", p.y);
        finite("inner", p.inner);
        positive("outer", p.outer);
        if (!(p.inner < p.outer)) {
          fail_here("field 'inner' must be < 'outer', got inner " + format_double(p.inner) + ", outer " +
                    format_double(p.outer));
        }
        if (p.kind == TAWS_PRIMITIVE_SECTOR) {
          finite("angle", p.angle);
          positive("arclen", p.arclen);
        }
        break;
      case TAWS_PRIMITIVE_POLYGON:
        check_polygon(p);
        break;
      case TAWS_PRIMITIVE_LINE_OF_SIGHT:
        finite("x", p.x);
        finite("y", p.y);
        value("outside", p.outside);
        if (!host_.grid_scene())
          fail_here("line of sight needs a 2-D map scene; this scene has no line-of-sight layer");
        break;
      case TAWS_PRIMITIVE_VALUES:
        value("inside", p.inside);
        value("outside", p.outside);
        break;
      case TAWS_PRIMITIVE_EPSILON:
        unit("epsilon", p.epsilon);
        break;
      case TAWS_PRIMITIVE_GAUSSIAN:
      case TAWS_PRIMITIVE_NORMAL_DIP:
        finite("x", p.x);
        finite("y", p.y);
        finite("mean", p.mean);
        positive("std_dev", p.std_dev);
        value("outside", p.outside);
        break;
      case TAWS_PRIMITIVE_SMOOTH:
        unit("epsilon", p.epsilon);
        positive("std_dev", p.std_dev);
        break;
      default:
        break;
    }
  }

  void check_polygon(const taws_primitive& p) const {
    if (p.point_count == 0 || !p.points) fail_here("an empty polygon (no vertices)");
    if (p.point_count < 3) fail_here("a polygon needs at least 3 vertices, got " + std::to_string(p.point_count));
    if (p.point_count > kMaxPolygonVertices) {
      fail_here(std::to_string(p.point_count) + " vertices, at most " + std::to_string(kMaxPolygonVertices));
    }
    double twice_area = 0.0;
    for (std::uint32_t i = 0; i < p.point_count; ++i) {
      const std::uint32_t j = (i + 1) % p.point_count;
      const double x0 = p.points[2 * i], y0 = p.points[2 * i + 1];
      if (!std::isfinite(x0) || !std::isfinite(y0)) {
        fail_here("vertex " + std::to_string(i) + " is not finite (" + format_double(x0) + ", " + format_double(y0) +
                  ")");
      }
      twice_area += x0 * p.points[2 * j + 1] - p.points[2 * j] * y0;
    }
    if (!(twice_area != 0.0)) fail_here("the polygon has zero area");
  }

  static constexpr std::uint32_t kNone = ~0u;
  std::span<const std::string> ids_;
  bool activity_;
  std::vector<bool> hard_;
  const PluginHost& host_;
  const std::string& context_;
  std::size_t function_ = 0;
  std::uint32_t primitive_ = kNone;
  std::string kind_;
};

// The line-of-sight test of the CPU path: the host's own (the one segments_clear answers with).
class HostSight final : public kernels::SightTest {
 public:
  explicit HostSight(const PluginHost& host) : host_(host) {}
  bool clear(double x0, double y0, double x1, double y1, bool exempt_target_cell) const override {
    return host_.sight_clear(x0, y0, x1, y1, exempt_target_cell);
  }

 private:
  const PluginHost& host_;
};

}  // namespace

ScorePrimitives::ScorePrimitives(const taws_score_primitives& table, std::span<const std::string> ids, bool activity,
                                 const PluginHost& host, const std::string& context, std::vector<bool> hard)
    : host_(&host) {
  Reader(ids, activity, host, context, std::move(hard)).read(table, data_);
}

void ScorePrimitives::evaluate(const double* x, const double* y, std::size_t n, std::size_t first, std::size_t count,
                               float* out, std::size_t stride) const {
  const kernels::ScoreProgram p = program();
  if (!p.has_gates()) return kernels::score_primitives(p, first, count, x, y, n, out, stride, nullptr);
  const HostSight sight(*host_);
  kernels::score_primitives(p, first, count, x, y, n, out, stride, &sight);
}

bool ScorePrimitives::evaluate_cuda(const double* x, const double* y, std::size_t n, float* out, std::size_t stride,
                                    std::string* error, kernels::CudaTiming* timing) const {
  const kernels::ScoreProgram p = program();
  kernels::SightGrid sight;
  if (p.has_gates()) {
    const OccupancyGrid& g = host_->grid_scene()->grid();
    sight.occupied = {host_->sight_mask().data(), g.width(), g.height()};
    sight.frame = {g.origin().x, g.origin().y, std::cos(g.origin().yaw), std::sin(g.origin().yaw), g.resolution()};
  }
  return kernels::score_primitives_cuda(p, x, y, n, out, stride, p.has_gates() ? &sight : nullptr, error, timing);
}

}  // namespace taws
