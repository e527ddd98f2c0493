// The `sector` activity template: the ROB-IS "banana", a ring sector. omega is
// the ring rule of the `ring` template and, in addition, the bearing from the
// centre to the configuration lies within ±arclen/2 of `angle`.
//
// NOTE: the reference implementation drew the sector from `angle` to
// `angle + arclen` (off-centre); here it is centred on `angle`, and the
// angular test wraps around at ±π (see Sector in common/RingGeometry.h).
#include <taws/plugin.h>
#include <taws/plugin.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "common/RingActivity.h"

namespace taws_builtin {
namespace {

constexpr const char* kTemplate = "sector";
constexpr const char* kInstances = "instances";
constexpr double kTwoPi = 2.0 * std::numbers::pi;

const taws_field_decl kInstanceFields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, nullptr, 0, 0,
     "the item; the activity's id"},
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
    {sizeof(taws_field_decl), "duration", TAWS_OPTION_REAL, "5", 0, kMaxDuration,
     "seconds the activity takes"},
    {sizeof(taws_field_decl), "type", TAWS_OPTION_STRING, "''", 0, 0,
     "ignored (ROB-IS object files label records 'banana')"},
};

const taws_option_decl kOptions[] = {
    {sizeof(taws_option_decl), kInstances, TAWS_OPTION_RECORDS, nullptr, 0, kMaxListLength, nullptr,
     "the items, one activity each: a list of records or {file: PATH, key: KEY} (a ROB-IS object "
     "file)",
     kInstanceFields, sdk::count_of(kInstanceFields), "bananas"},
    {sizeof(taws_option_decl), "activity_prefix", TAWS_OPTION_STRING, "inspect", 0, 0, nullptr,
     "an activity is called '<prefix> <record name>' (the bare name when empty)", nullptr, 0,
     nullptr},
    {sizeof(taws_option_decl), "profile", TAWS_OPTION_STRING, "reference", 0, 0, kProfileChoices,
     "omega inside the sector: reference = 1; gaussian = exp(-(d - radius)^2 / (2 std_dev^2))",
     nullptr, 0, nullptr},
    {sizeof(taws_option_decl), "line_of_sight", TAWS_OPTION_BOOL, "true", 0, 0, nullptr,
     "require a clear straight line to the centre (occupied cells block, except the centre's own "
     "cell)",
     nullptr, 0, nullptr},
};

taws_status create(const taws_create_args* args, void** instance) noexcept {
  return sdk::create_instance(args, instance, kRingApiNeeded, [](const taws_create_args& a) {
    const sdk::OptionReader options(a);
    auto set = std::make_unique<RingActivitySet>();
    set->api = a.api;
    set->host = a.host;
    set->profile = parse_ring_profile(options);
    set->line_of_sight = options.boolean("line_of_sight");
    set->sectors = true;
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
      const double angle = record.real("angle");
      const double arclen = record.real("arclen");
      act.duration = record.real("duration");
      check_ring_record(record, act.id, radius, std_dev, act.duration, seen);
      if (!(arclen > 0.0 && arclen <= kTwoPi)) {
        record.fail("arclen", "must be in (0, 2 pi], got " + sdk::format_number(arclen));
      }
      if (!std::isfinite(angle)) record.fail("angle", "must be a finite number");
      act.name = activity_name(prefix, act.id);
      act.ring = Ring::make(x, y, radius, std_dev);
      act.anchor = {x, y};
      act.sector = Sector::make(angle, arclen);
      set->activities.push_back(std::move(act));
    }
    check_ring_scene(a, *set);
    warn_if_empty(a, kTemplate, *set);
    return set;
  });
}

const taws_activity_template kSectorTemplate = {
    sizeof(taws_activity_template),
    kTemplate,
    "ring sector around an item (ROB-IS banana): the ring rule, limited to bearings within "
    "angle ± arclen/2 from the centre",
    kOptions,
    sdk::count_of(kOptions),
    0,
    create,
    sdk::destroy_instance<RingActivitySet>,
    ring_activity_count,
    ring_activity_info,
    ring_evaluate,
};

const taws_activity_template* const kActivityTemplates[] = {&kSectorTemplate};

const taws_plugin_library kLibrary = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    "taws-builtin-sector",
    "0.1.0",
    "built-in ring-sector (banana) activities",
    kActivityTemplates,
    1,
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
