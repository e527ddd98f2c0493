// taws_planar_arm: the collision back end `planar_arm`, the configuration
// space of a planar serial arm of K revolute joints among circular obstacles.
// Built against the SDK only; nothing but C crosses the boundary.
#include <taws/plugin.h>
#include <taws/plugin.hpp>

#include <cmath>
#include <cstddef>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "PlanarArm.h"

namespace taws_builtin {
namespace {

namespace sdk = taws::sdk;

constexpr const char* kLibraryName = "taws-builtin-planar-arm";
constexpr const char* kBackend = "planar_arm";
constexpr double kTotalReach = 2.0;                   // metres: link_length defaults to kTotalReach / links
constexpr double kMaxJoint = 4.0 * std::numbers::pi;  // radians, widest joint limit accepted
constexpr double kMaxLength = 1000.0;                 // metres
constexpr double kMinResolution = 1e-4;               // radians; finer would make motion checks crawl
constexpr double kMaxResolution = 3.2;                // radians
// Declared bounds: the SDK gives no "unbounded", so coordinates get real ones.
constexpr double kMaxCoordinate = 1e6;  // metres
constexpr double kMaxObstacles = 1e6;

// ------------------------------------------------------------ options --

constexpr taws_field_decl field(const char* name, const char* default_value, double lo, double hi, const char* help) {
  return taws_field_decl{sizeof(taws_field_decl), name, TAWS_OPTION_REAL, default_value, lo, hi, help};
}

const taws_field_decl kObstacleFields[] = {
    field("x", nullptr, -kMaxCoordinate, kMaxCoordinate, "centre x, metres"),
    field("y", nullptr, -kMaxCoordinate, kMaxCoordinate, "centre y, metres"),
    field("radius", nullptr, 0, kMaxLength, "disc radius, metres"),
};

constexpr taws_option_decl option(const char* name, taws_option_type type, const char* default_value, double lo,
                                  double hi, const char* help) {
  return taws_option_decl{
      sizeof(taws_option_decl), name, type, default_value, lo, hi, nullptr, help, nullptr, 0, nullptr};
}

const taws_option_decl kOptions[] = {
    option("links", TAWS_OPTION_INT, "7", 1, double(PlanarArm::kMaxLinks), "number of revolute joints K (= links)"),
    option("link_length", TAWS_OPTION_REAL, "0", 0, kMaxLength,
           "length of every link, metres; 0 = 2 / links (a total reach of 2 m)"),
    option("link_lengths", TAWS_OPTION_REAL_LIST, "[]", 0, double(PlanarArm::kMaxLinks),
           "one length per link, metres (overrides link_length; exactly `links` values)"),
    option("base_x", TAWS_OPTION_REAL, "0", -kMaxCoordinate, kMaxCoordinate, "x of joint 0, metres"),
    option("base_y", TAWS_OPTION_REAL, "0", -kMaxCoordinate, kMaxCoordinate, "y of joint 0, metres"),
    option("joint_min", TAWS_OPTION_REAL, "-3.141592653589793", -kMaxJoint, kMaxJoint,
           "lower limit of every joint, radians"),
    option("joint_max", TAWS_OPTION_REAL, "3.141592653589793", -kMaxJoint, kMaxJoint,
           "upper limit of every joint, radians"),
    option("joint_limits", TAWS_OPTION_REAL_LIST, "[]", 0, 2.0 * PlanarArm::kMaxLinks,
           "per-joint limits [[min, max], ...], radians (overrides joint_min / joint_max; `links` "
           "pairs)"),
    taws_option_decl{sizeof(taws_option_decl), "obstacles", TAWS_OPTION_RECORDS, "[]", 0, kMaxObstacles, nullptr,
                     "circular obstacles in the arm's plane, inline or {file: FILE.yaml, key: obstacles}",
                     kObstacleFields, sdk::count_of(kObstacleFields), "obstacles"},
    option("self_collision", TAWS_OPTION_BOOL, "true", 0, 0, "non-adjacent links must not touch"),
    option("link_radius", TAWS_OPTION_REAL, "0.02", 0, 10, "half the thickness of a link (capsule radius), metres"),
    option("resolution", TAWS_OPTION_REAL, "0.02", kMinResolution, kMaxResolution,
           "motion checks: largest joint change between checked configurations, radians "
           "(discretised check)"),
};

// Host API entries used: options and records only.
constexpr std::size_t kApiNeeded = TAWS_SDK_SIZE_THROUGH(taws_host_api, record_real_list);

// ---------------------------------------------------------- instance --

struct ArmSpace {
  const taws_host_api* api = nullptr;
  PlanarArm arm;
};

PlanarArmParams read_params(const sdk::OptionReader& o) {
  PlanarArmParams p;
  const auto k = static_cast<std::size_t>(o.integer("links"));
  const std::span<const double> lengths = o.real_list("link_lengths");
  if (!lengths.empty()) {
    if (lengths.size() != k) {
      o.fail("link_lengths",
             "has " + std::to_string(lengths.size()) + " values, expected one per link (" + std::to_string(k) + ")");
    }
    for (std::size_t i = 0; i < k; ++i) {
      if (!(lengths[i] > 0.0)) o.fail("link_lengths", "link " + std::to_string(i) + " has a length that is not > 0");
    }
    p.lengths.assign(lengths.begin(), lengths.end());
  } else {
    double l = o.real("link_length");
    if (l == 0.0) l = kTotalReach / double(k);
    p.lengths.assign(k, l);
  }
  p.base_x = o.real("base_x");
  p.base_y = o.real("base_y");

  const std::span<const double> limits = o.real_list("joint_limits");
  if (!limits.empty()) {
    if (limits.size() != 2 * k) {
      o.fail("joint_limits",
             "has " + std::to_string(limits.size()) + " values, expected " + std::to_string(k) + " pairs [min, max]");
    }
    for (std::size_t i = 0; i < k; ++i) {
      const double lo = limits[2 * i], hi = limits[2 * i + 1];
      if (!(lo < hi)) o.fail("joint_limits", "joint " + std::to_string(i) + ": min must be less than max");
      if (lo < -kMaxJoint || hi > kMaxJoint) {
        o.fail("joint_limits", "joint " + std::to_string(i) + ": limits must lie within +-4 pi");
      }
      p.lower.push_back(lo);
      p.upper.push_back(hi);
    }
  } else {
    const double lo = o.real("joint_min"), hi = o.real("joint_max");
    if (!(lo < hi)) o.fail("joint_min", "must be less than joint_max");
    p.lower.assign(k, lo);
    p.upper.assign(k, hi);
  }

  const std::uint64_t n = o.record_count("obstacles");
  for (std::uint64_t i = 0; i < n; ++i) {
    const sdk::Record record = o.record("obstacles", i);
    p.obstacles.push_back({record.real("x"), record.real("y"), record.real("radius")});
  }
  p.self_collision = o.boolean("self_collision");
  p.link_radius = o.real("link_radius");
  p.resolution = o.real("resolution");
  return p;
}

taws_status create(const taws_create_args* args, void** instance) noexcept {
  return sdk::create_instance(args, instance, kApiNeeded, [](const taws_create_args& a) {
    const sdk::OptionReader o(a);
    return std::unique_ptr<ArmSpace>(new ArmSpace{a.api, PlanarArm(read_params(o))});
  });
}

taws_status space_info(void* instance, taws_space_info* out, taws_error* error) noexcept {
  if (!instance || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const ArmSpace*>(instance);
  return sdk::guarded(self.api, error, "space_info", [&] {
    TAWS_SDK_SET_FIELD(out, dimension, std::uint32_t(self.arm.links()));
    TAWS_SDK_SET_FIELD(out, lower, self.arm.params().lower.data());
    TAWS_SDK_SET_FIELD(out, upper, self.arm.params().upper.data());
  });
}

taws_status check_points(const taws_validity_args* args) noexcept {
  if (!sdk::call_args_ok(args)) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const ArmSpace*>(args->instance);
  return sdk::guarded(self.api, args->error, "check_points", [&] {
    const auto k = std::uint32_t(self.arm.links());
    sdk::check_batch(args->configs, k, true, "check_points");
    const std::uint64_t n = args->configs->count;
    if (n && !args->valid) sdk::fail("check_points: no output array");
    const double* const* axes = args->configs->axes;
    double q[PlanarArm::kMaxLinks];
    for (std::uint64_t i = 0; i < n; ++i) {
      for (std::uint32_t d = 0; d < k; ++d) q[d] = axes[d][i];
      args->valid[i] = self.arm.config_valid(q) ? 1 : 0;
    }
  });
}

taws_status check_motions(const taws_motion_args* args) noexcept {
  if (!sdk::call_args_ok(args)) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const ArmSpace*>(args->instance);
  return sdk::guarded(self.api, args->error, "check_motions", [&] {
    const auto k = std::uint32_t(self.arm.links());
    sdk::check_batch(args->from, k, true, "check_motions: from");
    sdk::check_batch(args->to, k, true, "check_motions: to");
    const std::uint64_t n = args->from->count;
    if (args->to->count != n) sdk::fail("check_motions: `from` and `to` differ in count");
    if (n && !args->valid) sdk::fail("check_motions: no output array");
    double a[PlanarArm::kMaxLinks], b[PlanarArm::kMaxLinks];
    for (std::uint64_t i = 0; i < n; ++i) {
      for (std::uint32_t d = 0; d < k; ++d) {
        a[d] = args->from->axes[d][i];
        b[d] = args->to->axes[d][i];
      }
      args->valid[i] = self.arm.motion_valid(a, b) ? 1 : 0;
    }
  });
}

// Joint-space Euclidean length of the straight motion.
taws_status distances(void* instance, const taws_batch* from, const taws_batch* to, double* out,
                      taws_error* error) noexcept {
  if (!instance) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const ArmSpace*>(instance);
  return sdk::guarded(self.api, error, "distances", [&] {
    const auto k = std::uint32_t(self.arm.links());
    sdk::check_batch(from, k, true, "distances: from");
    sdk::check_batch(to, k, true, "distances: to");
    if (to->count != from->count) sdk::fail("distances: `from` and `to` differ in count");
    if (from->count == 0) return;
    if (!out) sdk::fail("distances: no output array");
    for (std::uint64_t i = 0; i < from->count; ++i) out[i] = 0.0;
    for (std::uint32_t d = 0; d < k; ++d) {
      const double* a = from->axes[d];
      const double* b = to->axes[d];
      for (std::uint64_t i = 0; i < from->count; ++i) out[i] += (b[i] - a[i]) * (b[i] - a[i]);
    }
    for (std::uint64_t i = 0; i < from->count; ++i) out[i] = std::sqrt(out[i]);
  });
}

// ------------------------------------------------------------- tables --

const taws_collision_backend kBackendTable = {
    sizeof(taws_collision_backend),
    kBackend,
    "planar serial arm of K revolute joints among circular obstacles (K-D joint space; exact link "
    "distances, "
    "discretised motion checks)",
    kOptions,
    sdk::count_of(kOptions),
    0,
    create,
    sdk::destroy_instance<ArmSpace>,
    space_info,
    check_points,
    check_motions,
    distances,
};

const taws_collision_backend* const kBackends[] = {&kBackendTable};

const taws_plugin_library kLibrary = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    kLibraryName,
    "1.0.0",
    "planar serial arm configuration space (planar_arm)",
    nullptr,
    0,
    nullptr,
    0,
    kBackends,
    1,
};

}  // namespace
}  // namespace taws_builtin

taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** library) {
  return taws::sdk::negotiate(query, library, taws_builtin::kLibrary, taws_builtin::kApiNeeded);
}
