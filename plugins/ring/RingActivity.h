#pragma once
// The activity instance of the ring and sector templates: a list of rings
// (each optionally limited to a sector), the profile, the batched
// line-of-sight filter, and the same functions declared as host-evaluated
// primitives (plugin.h), which the host evaluates itself. Immutable after
// create(), so evaluate() is thread-safe; each call keeps its scratch space
// on its own.
#include <taws/plugin.h>
#include <taws/plugin.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/RingGeometry.h"

namespace taws_builtin {

namespace sdk = taws::sdk;

// Host API entries the ring and sector plugins call (options, records,
// map_info, segments_clear).
inline constexpr std::size_t kRingApiNeeded = TAWS_SDK_SIZE_THROUGH(taws_host_api, segments_clear);

struct RingActivity {
  std::string id;
  std::string name;
  double duration = 0.0;
  Ring ring;
  Sector sector;                     // the full circle for the ring template
  double angle = 0.0, arclen = 0.0;  // the sector template's record (for the declaration)
  std::array<double, 2> anchor{};    // the item's centre, for drawing
};

struct RingActivitySet {
  const taws_host_api* api = nullptr;
  const taws_host* host = nullptr;
  RingProfile profile = RingProfile::reference;
  bool line_of_sight = true;
  bool sectors = false;  // apply the sector test
  std::vector<RingActivity> activities;
  sdk::ScoreDeclaration primitives;  // the same functions for the host (declare_ring_primitives)
};

// The options both templates share.
inline constexpr const char* kProfileChoices = "reference|gaussian";

inline RingProfile parse_ring_profile(const sdk::OptionReader& options) {
  const std::string p = options.string("profile");
  if (p == "reference") return RingProfile::reference;
  if (p == "gaussian") return RingProfile::gaussian;
  options.fail("profile", std::string("expected one of ") + kProfileChoices + ", got '" + p + "'");
}

// "<prefix> <record name>", or the bare name when the prefix is empty.
inline std::string activity_name(const std::string& prefix, const std::string& id) {
  return prefix.empty() ? id : prefix + " " + id;
}

// The checks shared by one ring record (labelled with its name): a non-empty,
// unique name, finite numbers, std_dev > 0. `seen` maps names to the record
// index that used them.
inline void check_ring_record(const sdk::Record& record, const std::string& name, double radius, double std_dev,
                              double duration, std::map<std::string, std::uint64_t>& seen) {
  if (name.empty()) record.fail("name", "must not be empty");
  const auto [it, fresh] = seen.emplace(name, record.index());
  if (!fresh) {
    record.fail("name", "'" + name + "' is already used by record " + std::to_string(it->second) +
                            " (activity ids must be unique)");
  }
  if (!(std_dev > 0.0)) record.fail("std_dev", "must be > 0, got " + sdk::format_number(std_dev));
  if (!(radius >= 0.0)) record.fail("radius", "must be >= 0, got " + sdk::format_number(radius));
  if (!(duration >= 0.0) || !std::isfinite(duration)) {
    record.fail("duration", "must be a finite number >= 0, got " + sdk::format_number(duration));
  }
}

// Checks at create() that the scene is 2-D, and that it answers line-of-sight
// queries when they are asked for (a one-segment probe).
inline void check_ring_scene(const taws_create_args& args, const RingActivitySet& set) {
  const std::uint32_t dim = sdk::space_dimension(args);
  if (dim != 2) {
    sdk::fail(TAWS_STATUS_UNSUPPORTED,
              "needs a 2-D configuration space, the scene has dimension " + std::to_string(dim));
  }
  if (!set.line_of_sight || set.activities.empty()) return;
  const double px[1] = {set.activities.front().ring.cx};
  const double py[1] = {set.activities.front().ring.cy};
  const double* axes[2] = {px, py};
  const taws_batch probe{sizeof(taws_batch), 2, 1, axes};
  std::uint8_t clear[1] = {0};
  const taws_segment_query q{
      sizeof(taws_segment_query), TAWS_LAYER_SIGHT, TAWS_SEGMENT_EXEMPT_TARGET_CELL, &probe, &probe, clear};
  const taws_status s = args.api->segments_clear(args.host, &q, args.error);
  if (s == TAWS_STATUS_UNSUPPORTED) {
    sdk::OptionReader::fail("line_of_sight", "the scene has no line-of-sight layer; set line_of_sight: false");
  }
  if (s != TAWS_STATUS_OK) sdk::fail(s, "option 'line_of_sight': the line-of-sight probe failed");
}

// The activities as host-evaluated primitives: the open annulus
// radius - 2σ < d < radius + 2σ (a ring sector for the sector template), the
// profile, and the line of sight to the centre with the centre's cell exempt:
// the rules of ring_values() and filter_line_of_sight(), number for number.
inline void declare_ring_primitives(RingActivitySet& set) {
  for (const RingActivity& a : set.activities) {
    const Ring& r = a.ring;
    const double inner = r.radius - kRingHalfWidthSigmas * r.std_dev;
    const double outer = r.radius + kRingHalfWidthSigmas * r.std_dev;
    std::vector<taws_primitive> p;
    if (set.sectors) {
      p.push_back(sdk::primitive::sector(r.cx, r.cy, inner, outer, a.angle, a.arclen, TAWS_PRIMITIVE_OPEN));
    } else {
      p.push_back(sdk::primitive::annulus(r.cx, r.cy, inner, outer, TAWS_PRIMITIVE_OPEN));
    }
    if (set.profile == RingProfile::gaussian)
      p.push_back(sdk::primitive::gaussian(r.cx, r.cy, r.radius, r.std_dev, 0.0f));
    if (set.line_of_sight)
      p.push_back(sdk::primitive::line_of_sight(r.cx, r.cy, TAWS_PRIMITIVE_EXEMPT_TARGET_CELL, 0.0f));
    set.primitives.add(p);
  }
  set.primitives.seal();
}

// Warns (api->log, which names no plugin by itself) when an instance has no activity.
inline void warn_if_empty(const taws_create_args& args, const char* template_name, const RingActivitySet& set) {
  if (!set.activities.empty()) return;
  sdk::log(args.api, args.host, TAWS_LOG_WARNING,
           (sdk::instance_label(template_name, args) + ": no instances given").c_str());
}

// ---------------------------------------------------------- callbacks -- //

inline taws_status ring_activity_count(void* instance, std::uint64_t* count, taws_error* error) noexcept {
  const auto* set = static_cast<const RingActivitySet*>(instance);
  if (!set || !count) return TAWS_STATUS_INVALID_ARGUMENT;
  *count = set->activities.size();
  return TAWS_STATUS_OK;
}

inline taws_status ring_activity_info(void* instance, std::uint64_t index, taws_activity_info* out,
                                      taws_error* error) noexcept {
  const auto* set = static_cast<const RingActivitySet*>(instance);
  if (!set || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  if (index >= set->activities.size()) {
    sdk::report(set->api, error, "activity_info", "activity index out of range");
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  const RingActivity& a = set->activities[index];
  TAWS_SDK_SET_FIELD(out, id, a.id.c_str());
  TAWS_SDK_SET_FIELD(out, name, a.name.c_str());
  TAWS_SDK_SET_FIELD(out, duration, a.duration);
  TAWS_SDK_SET_FIELD(out, anchor, a.anchor.data());
  return TAWS_STATUS_OK;
}

// Zeroes the entries whose sight line to the centre is blocked: every
// (configuration, centre) pair with a positive value goes into one query.
inline taws_status filter_line_of_sight(const RingActivitySet& set, const taws_evaluate_args& a) {
  const std::uint64_t n = a.batch->count;
  const double* x = a.batch->axes[0];
  const double* y = a.batch->axes[1];
  std::uint64_t pairs = 0;
  for (std::uint64_t j = 0; j < a.count; ++j) {
    const float* row = a.out + j * a.out_stride;
    for (std::uint64_t i = 0; i < n; ++i) pairs += row[i] > 0.0f;
  }
  if (pairs == 0) return TAWS_STATUS_OK;

  std::vector<double> coords(4 * pairs);  // from x | from y | to x | to y
  std::vector<std::uint64_t> slots(pairs);
  std::vector<std::uint8_t> clear(pairs, 0);
  double* fx = coords.data();
  double* fy = fx + pairs;
  double* tx = fy + pairs;
  double* ty = tx + pairs;
  std::uint64_t k = 0;
  for (std::uint64_t j = 0; j < a.count; ++j) {
    const Ring& ring = set.activities[a.first + j].ring;
    const std::uint64_t base = j * a.out_stride;
    for (std::uint64_t i = 0; i < n; ++i) {
      if (!(a.out[base + i] > 0.0f)) continue;
      fx[k] = x[i];
      fy[k] = y[i];
      tx[k] = ring.cx;
      ty[k] = ring.cy;
      slots[k] = base + i;
      ++k;
    }
  }
  const double* from_axes[2] = {fx, fy};
  const double* to_axes[2] = {tx, ty};
  const taws_batch from{sizeof(taws_batch), 2, pairs, from_axes};
  const taws_batch to{sizeof(taws_batch), 2, pairs, to_axes};
  const taws_segment_query q{
      sizeof(taws_segment_query), TAWS_LAYER_SIGHT, TAWS_SEGMENT_EXEMPT_TARGET_CELL, &from, &to, clear.data()};
  const taws_status s = set.api->segments_clear(set.host, &q, a.error);
  if (s != TAWS_STATUS_OK) return s;  // the host has described the problem
  for (std::uint64_t p = 0; p < pairs; ++p) {
    if (!clear[p]) a.out[slots[p]] = 0.0f;
  }
  return TAWS_STATUS_OK;
}

inline taws_status ring_evaluate(const taws_evaluate_args* args) noexcept {
  if (!sdk::call_args_ok(args)) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& set = *static_cast<const RingActivitySet*>(args->instance);
  return sdk::guarded(set.api, args->error, "evaluate", [&]() -> taws_status {
    if (!sdk::check_evaluate(*args, set.activities.size(), 2)) return TAWS_STATUS_OK;
    const std::uint64_t n = args->batch->count;
    const double* x = args->batch->axes[0];
    const double* y = args->batch->axes[1];
    for (std::uint64_t j = 0; j < args->count; ++j) {
      const RingActivity& act = set.activities[args->first + j];
      float* row = args->out + j * args->out_stride;
      if (set.sectors) {
        ring_values<true>(act.ring, act.sector, set.profile, x, y, n, row);
      } else {
        ring_values<false>(act.ring, act.sector, set.profile, x, y, n, row);
      }
    }
    return set.line_of_sight ? filter_line_of_sight(set, *args) : TAWS_STATUS_OK;
  });
}

}  // namespace taws_builtin
