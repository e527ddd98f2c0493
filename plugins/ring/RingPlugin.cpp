// The `ring` and `sector` activity templates: the ROB-IS "doughnut" and
// "banana". An item at (x, y) can be inspected from a configuration at
// distance d of it iff radius - 2σ < d < radius + 2σ and (with line_of_sight)
// the straight line to the centre crosses no occupied cell other than the one
// holding the centre; for `sector`, in addition, the bearing from the centre
// to the configuration lies within ±arclen/2 of `angle`.
//
// NOTE: the reference implementation drew the sector from `angle` to
// `angle + arclen` (off-centre); here it is centred on `angle`, and the
// angular test wraps around at ±π (see Sector in common/RingGeometry.h).
//
// Both templates declare their functions as host-evaluated primitives
// (plugin.h), so that the host scores them in batches, on the GPU too; their
// own evaluate computes the same values.
#include <taws/plugin.h>
#include <taws/plugin.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "ring/RingActivity.h"

namespace taws_builtin {
namespace {

constexpr const char* kRingTemplate = "ring";
constexpr const char* kSectorTemplate = "sector";
constexpr const char* kInstances = "instances";
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// ring: the ROB-IS doughnut.
const taws_field_decl kRingFields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, nullptr, 0, 0,
     "the item; the activity's id (e.g. dougnut_3)"},
    {sizeof(taws_field_decl), "x", TAWS_OPTION_REAL, nullptr, -kMaxCoordinate, kMaxCoordinate,
     "centre x, metres (world frame)"},
    {sizeof(taws_field_decl), "y", TAWS_OPTION_REAL, nullptr, -kMaxCoordinate, kMaxCoordinate,
     "centre y, metres (world frame)"},
    {sizeof(taws_field_decl), "radius", TAWS_OPTION_REAL, "1.3", 0, kMaxLength,
     "ring radius, metres: the best inspection distance"},
    {sizeof(taws_field_decl), "std_dev", TAWS_OPTION_REAL, "0.3", 0, kMaxLength,
     "ring spread, metres (> 0): the ring is radius - 2 std_dev < d < radius + 2 std_dev"},
    {sizeof(taws_field_decl), "duration", TAWS_OPTION_REAL, "5", 0, kMaxDuration, "seconds the activity takes"},
    {sizeof(taws_field_decl), "type", TAWS_OPTION_STRING, "''", 0, 0,
     "ignored (ROB-IS object files label records 'doughnut')"},
};

const taws_option_decl kRingOptions[] = {
    {sizeof(taws_option_decl), kInstances, TAWS_OPTION_RECORDS, nullptr, 0, kMaxListLength, nullptr,
     "the items, one activity each: a list of records or {file: PATH, key: KEY} (a ROB-IS object "
     "file)",
     kRingFields, sdk::count_of(kRingFields), "doughnuts"},
    {sizeof(taws_option_decl), "activity_prefix", TAWS_OPTION_STRING, "inspect", 0, 0, nullptr,
     "an activity is called '<prefix> <record name>' (the bare name when empty)", nullptr, 0, nullptr},
    {sizeof(taws_option_decl), "profile", TAWS_OPTION_STRING, "reference", 0, 0, kProfileChoices,
     "omega inside the ring: reference = 1; gaussian = exp(-(d - radius)^2 / (2 std_dev^2))", nullptr, 0, nullptr},
    {sizeof(taws_option_decl), "line_of_sight", TAWS_OPTION_BOOL, "true", 0, 0, nullptr,
     "require a clear straight line to the centre (occupied cells block, except the centre's own "
     "cell)",
     nullptr, 0, nullptr},
};

// sector: the ROB-IS banana, a ring sector centred on a direction.
const taws_field_decl kSectorFields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, nullptr, 0, 0, "the item; the activity's id"},
    {sizeof(taws_field_decl), "x", TAWS_OPTION_REAL, nullptr, -kMaxCoordinate, kMaxCoordinate,
     "centre x, metres (world frame)"},
    {sizeof(taws_field_decl), "y", TAWS_OPTION_REAL, nullptr, -kMaxCoordinate, kMaxCoordinate,
     "centre y, metres (world frame)"},
    {sizeof(taws_field_decl), "radius", TAWS_OPTION_REAL, "0.5", 0, kMaxLength,
     "ring radius, metres: the best working distance"},
    {sizeof(taws_field_decl), "std_dev", TAWS_OPTION_REAL, "0.15", 0, kMaxLength,
     "ring spread, metres (> 0): the ring is radius - 2 std_dev < d < radius + 2 std_dev"},
    {sizeof(taws_field_decl), "angle", TAWS_OPTION_REAL, "0.75", -kTwoPi, kTwoPi,
     "direction of the sector's middle, radians from +x (counter-clockwise)"},
    {sizeof(taws_field_decl), "arclen", TAWS_OPTION_REAL, "1.57", 0, kTwoPi,
     "angular width of the sector, radians (> 0): bearings within angle ± arclen/2"},
    {sizeof(taws_field_decl), "duration", TAWS_OPTION_REAL, "5", 0, kMaxDuration, "seconds the activity takes"},
    {sizeof(taws_field_decl), "type", TAWS_OPTION_STRING, "''", 0, 0,
     "ignored (ROB-IS object files label records 'banana')"},
};

const taws_option_decl kSectorOptions[] = {
    {sizeof(taws_option_decl), kInstances, TAWS_OPTION_RECORDS, nullptr, 0, kMaxListLength, nullptr,
     "the items, one activity each: a list of records or {file: PATH, key: KEY} (a ROB-IS object "
     "file)",
     kSectorFields, sdk::count_of(kSectorFields), "bananas"},
    {sizeof(taws_option_decl), "activity_prefix", TAWS_OPTION_STRING, "inspect", 0, 0, nullptr,
     "an activity is called '<prefix> <record name>' (the bare name when empty)", nullptr, 0, nullptr},
    {sizeof(taws_option_decl), "profile", TAWS_OPTION_STRING, "reference", 0, 0, kProfileChoices,
     "omega inside the sector: reference = 1; gaussian = exp(-(d - radius)^2 / (2 std_dev^2))", nullptr, 0, nullptr},
    {sizeof(taws_option_decl), "line_of_sight", TAWS_OPTION_BOOL, "true", 0, 0, nullptr,
     "require a clear straight line to the centre (occupied cells block, except the centre's own "
     "cell)",
     nullptr, 0, nullptr},
};

// Both templates: the records of `instances`, the profile, the line of sight.
std::unique_ptr<RingActivitySet> make_set(const taws_create_args& a, bool sectors) {
  const sdk::OptionReader options(a);
  auto set = std::make_unique<RingActivitySet>();
  set->api = a.api;
  set->host = a.host;
  set->profile = parse_ring_profile(options);
  set->line_of_sight = options.boolean("line_of_sight");
  set->sectors = sectors;
  const std::string prefix = options.string("activity_prefix");
  const std::uint64_t count = options.record_count(kInstances);
  std::map<std::string, std::uint64_t> seen;
  set->activities.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    sdk::Record record = options.record(kInstances, i);
    RingActivity act;
    act.id = record.string("name");
    record.set_label(act.id);
    const double x = record.real("x");
    const double y = record.real("y");
    const double radius = record.real("radius");
    const double std_dev = record.real("std_dev");
    act.duration = record.real("duration");
    check_ring_record(record, act.id, radius, std_dev, act.duration, seen);
    if (sectors) {
      act.angle = record.real("angle");
      act.arclen = record.real("arclen");
      if (!(act.arclen > 0.0 && act.arclen <= kTwoPi)) {
        record.fail("arclen", "must be in (0, 2 pi], got " + sdk::format_number(act.arclen));
      }
      if (!std::isfinite(act.angle)) record.fail("angle", "must be a finite number");
      act.sector = Sector::make(act.angle, act.arclen);
    }
    act.name = activity_name(prefix, act.id);
    act.ring = Ring::make(x, y, radius, std_dev);
    act.anchor = {x, y};
    set->activities.push_back(std::move(act));
  }
  check_ring_scene(a, *set);
  warn_if_empty(a, sectors ? kSectorTemplate : kRingTemplate, *set);
  declare_ring_primitives(*set);
  return set;
}

taws_status create_ring(const taws_create_args* args, void** instance) noexcept {
  return sdk::create_instance(args, instance, kRingApiNeeded,
                              [](const taws_create_args& a) { return make_set(a, false); });
}

taws_status create_sector(const taws_create_args* args, void** instance) noexcept {
  return sdk::create_instance(args, instance, kRingApiNeeded,
                              [](const taws_create_args& a) { return make_set(a, true); });
}

const taws_activity_template kRing = {
    sizeof(taws_activity_template),
    kRingTemplate,
    "ring around an item (ROB-IS doughnut): omega = 1 where radius - 2 std_dev < d < radius + 2 "
    "std_dev "
    "with a clear line of sight to the centre",
    kRingOptions,
    sdk::count_of(kRingOptions),
    0,
    create_ring,
    sdk::destroy_instance<RingActivitySet>,
    ring_activity_count,
    ring_activity_info,
    ring_evaluate,
    sdk::declared_primitives<RingActivitySet, &RingActivitySet::primitives>,
};

const taws_activity_template kSector = {
    sizeof(taws_activity_template),
    kSectorTemplate,
    "ring sector around an item (ROB-IS banana): the ring rule, limited to bearings within "
    "angle ± arclen/2 from the centre",
    kSectorOptions,
    sdk::count_of(kSectorOptions),
    0,
    create_sector,
    sdk::destroy_instance<RingActivitySet>,
    ring_activity_count,
    ring_activity_info,
    ring_evaluate,
    sdk::declared_primitives<RingActivitySet, &RingActivitySet::primitives>,
};

const taws_activity_template* const kActivityTemplates[] = {&kRing, &kSector};

const taws_plugin_library kLibrary = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    "taws-builtin-ring",
    "0.2.0",
    "built-in ring (doughnut) and ring-sector (banana) activities",
    kActivityTemplates,
    sdk::count_of(kActivityTemplates),
    nullptr,
    0,
    nullptr,
    0,
};

}  // namespace
}  // namespace taws_builtin

extern "C" TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query,
                                                            const taws_plugin_library** library) {
  return taws::sdk::negotiate(query, library, taws_builtin::kLibrary, taws_builtin::kRingApiNeeded);
}
