// taws_grid_layer: a grey image registered to the map (ROS costmap style
// layer) as an activity (`grid_activity`) or a preference (`grid_preference`).
// Built against the SDK only; nothing but C crosses the boundary.
#include <taws/plugin.h>
#include <taws/plugin.hpp>

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>

#include "GridLayer.h"

namespace taws_builtin {
namespace {

namespace sdk = taws::sdk;

constexpr const char* kLibraryName = "taws-builtin-grid-layer";
constexpr const char* kActivityTemplate = "grid_activity";
constexpr const char* kPreferenceTemplate = "grid_preference";
constexpr double kMaxDuration = 1e6;  // seconds; anything longer is a typo

// ------------------------------------------------------------ options --

constexpr taws_option_decl option(const char* name, taws_option_type type, const char* default_value, double lo,
                                  double hi, const char* choices, const char* help) {
  return taws_option_decl{
      sizeof(taws_option_decl), name, type, default_value, lo, hi, choices, help, nullptr, 0, nullptr};
}

const taws_option_decl kPreferenceOptions[] = {
    option("map", TAWS_OPTION_PATH, nullptr, 0, 0, nullptr,
           "map_server YAML of the layer image; its own origin (x, y, yaw) and resolution register "
           "it to the "
           "world (use `mode: scale` there for grey values)"),
    option("name", TAWS_OPTION_STRING, "''", 0, 0, nullptr, "id and name of the preference (default: the instance)"),
    option("kind", TAWS_OPTION_STRING, "soft", 0, 0, "hard|soft",
           "hard: f is 0 or 1 (never stop where 0; needs mode threshold); soft: f in [0, 1]"),
    option("mode", TAWS_OPTION_STRING, "cost", 0, 0, "cost|threshold",
           "cost: f = 1 - value * (1 - floor); threshold: f = floor where value >= threshold, else 1"),
    option("floor", TAWS_OPTION_REAL, "0", 0, 1, nullptr,
           "f at value 1 (cost) or above the threshold (threshold); must be 0 for kind hard"),
    option("threshold", TAWS_OPTION_REAL, "0.5", 0, 1, nullptr, "mode threshold: values at or above it are 'in'"),
    option("unknown", TAWS_OPTION_REAL, "1", 0, 1, nullptr, "f at unknown cells (1 = neutral; 0 or 1 for kind hard)"),
    option("outside", TAWS_OPTION_REAL, "1", 0, 1, nullptr, "f outside the image (1 = neutral; 0 or 1 for kind hard)"),
};

const taws_option_decl kActivityOptions[] = {
    option("map", TAWS_OPTION_PATH, nullptr, 0, 0, nullptr,
           "map_server YAML of the layer image; its own origin (x, y, yaw) and resolution register "
           "it to the "
           "world (use `mode: scale` there for grey values)"),
    option("name", TAWS_OPTION_STRING, "''", 0, 0, nullptr, "id of the activity (default: the instance)"),
    option("activity_name", TAWS_OPTION_STRING, "''", 0, 0, nullptr,
           "what a plan calls the activity (default: the id)"),
    option("duration", TAWS_OPTION_REAL, "0", 0, kMaxDuration, nullptr, "seconds the activity takes"),
    option("invert", TAWS_OPTION_BOOL, "false", 0, 0, nullptr,
           "omega = 1 - value (white = success) instead of value (black = success)"),
    option("unknown", TAWS_OPTION_REAL, "0", 0, 1, nullptr, "omega at unknown cells"),
};

// Host API entries used (read_grid is the last in the table).
constexpr std::size_t kApiNeeded = TAWS_SDK_SIZE_THROUGH(taws_host_api, read_grid);

// ---------------------------------------------------------- instances --

enum class Mode { cost, threshold };

struct LayerPreference {
  const taws_host_api* api = nullptr;
  GridLayer layer;
  std::string id;
  bool hard = false;
  Mode mode = Mode::cost;
  float floor = 0.0f, threshold = 0.5f, unknown = 1.0f, outside = 1.0f;

  float value(double x, double y) const {
    float v = 0.0f;
    switch (layer.lookup(x, y, v)) {
      case GridLayer::Cell::outside:
        return outside;
      case GridLayer::Cell::unknown:
        return unknown;
      case GridLayer::Cell::value:
        break;
    }
    if (mode == Mode::threshold) return v >= threshold ? floor : 1.0f;
    return 1.0f - v * (1.0f - floor);
  }
};

struct LayerActivity {
  const taws_host_api* api = nullptr;
  GridLayer layer;
  std::string id, name;
  double duration = 0.0;
  bool invert = false;
  float unknown = 0.0f;

  float value(double x, double y) const {
    float v = 0.0f;
    switch (layer.lookup(x, y, v)) {
      case GridLayer::Cell::outside:
        return 0.0f;
      case GridLayer::Cell::unknown:
        return unknown;
      case GridLayer::Cell::value:
        break;
    }
    const float w = invert ? 1.0f - v : v;
    return w < 0.0f ? 0.0f : w > 1.0f ? 1.0f : w;
  }
};

bool zero_or_one(double v) {
  return v == 0.0 || v == 1.0;
}

// The configuration space must have x and y first.
void check_space(const taws_create_args& a) {
  auto info = sdk::sized<taws_map_info>();
  if (a.api->map_info(a.host, &info) == TAWS_STATUS_OK && info.dimension < 2) {
    sdk::fail("needs a configuration space whose first two coordinates are x and y (this one has " +
              std::to_string(info.dimension) + ")");
  }
}

template <class Instance>
taws_status evaluate_layer(const taws_evaluate_args* args) noexcept {
  if (!sdk::call_args_ok(args)) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const Instance*>(args->instance);
  return sdk::guarded(self.api, args->error, "evaluate", [&] {
    if (!sdk::check_evaluate(*args, 1, 2)) return;  // it provides one function
    const std::uint64_t n = args->batch->count;
    const double* xs = args->batch->axes[0];
    const double* ys = args->batch->axes[1];
    float* out = args->out;
    for (std::uint64_t i = 0; i < n; ++i) out[i] = self.value(xs[i], ys[i]);
  });
}

// ---------------------------------------------------------- preference --

taws_status preference_create(const taws_create_args* args, void** instance) noexcept {
  return sdk::create_instance(args, instance, kApiNeeded, [](const taws_create_args& a) {
    const sdk::OptionReader o(a);
    auto p = std::make_unique<LayerPreference>();
    p->api = a.api;
    p->id = o.string("name");
    if (p->id.empty()) p->id = a.instance_name ? a.instance_name : kPreferenceTemplate;
    p->hard = o.string("kind") == "hard";
    p->mode = o.string("mode") == "threshold" ? Mode::threshold : Mode::cost;
    const double floor = o.real("floor"), unknown = o.real("unknown"), outside = o.real("outside");
    if (p->hard) {
      if (p->mode != Mode::threshold) o.fail("mode", "kind hard needs mode threshold (a hard preference is 0 or 1)");
      if (floor != 0.0) o.fail("floor", "must be 0 for kind hard (a hard preference is 0 or 1)");
      if (!zero_or_one(unknown)) o.fail("unknown", "must be 0 or 1 for kind hard");
      if (!zero_or_one(outside)) o.fail("outside", "must be 0 or 1 for kind hard");
    }
    p->floor = float(floor);
    p->threshold = float(o.real("threshold"));
    p->unknown = float(unknown);
    p->outside = float(outside);
    check_space(a);
    p->layer = GridLayer::read(a.api, a.host, o.string("map"), a.error, o.where("map"));
    return p;
  });
}

taws_status preference_count(void* instance, std::uint64_t* count, taws_error*) noexcept {
  if (!instance || !count) return TAWS_STATUS_INVALID_ARGUMENT;
  *count = 1;
  return TAWS_STATUS_OK;
}

taws_status preference_info(void* instance, std::uint64_t index, taws_preference_info* out,
                            taws_error* error) noexcept {
  if (!instance || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const LayerPreference*>(instance);
  return sdk::guarded(self.api, error, "preference_info", [&] {
    if (index != 0) sdk::fail("no preference " + std::to_string(index) + " (it has one)");
    TAWS_SDK_SET_FIELD(out, id, self.id.c_str());
    TAWS_SDK_SET_FIELD(out, name, self.id.c_str());
    TAWS_SDK_SET_FIELD(out, kind, std::uint32_t(self.hard ? TAWS_PREFERENCE_HARD : TAWS_PREFERENCE_SOFT));
  });
}

// ------------------------------------------------------------ activity --

taws_status activity_create(const taws_create_args* args, void** instance) noexcept {
  return sdk::create_instance(args, instance, kApiNeeded, [](const taws_create_args& a) {
    const sdk::OptionReader o(a);
    auto act = std::make_unique<LayerActivity>();
    act->api = a.api;
    act->id = o.string("name");
    if (act->id.empty()) act->id = a.instance_name ? a.instance_name : kActivityTemplate;
    act->name = o.string("activity_name");
    if (act->name.empty()) act->name = act->id;
    act->duration = o.real("duration");
    act->invert = o.boolean("invert");
    act->unknown = float(o.real("unknown"));
    check_space(a);
    act->layer = GridLayer::read(a.api, a.host, o.string("map"), a.error, o.where("map"));
    return act;
  });
}

taws_status activity_count(void* instance, std::uint64_t* count, taws_error*) noexcept {
  if (!instance || !count) return TAWS_STATUS_INVALID_ARGUMENT;
  *count = 1;
  return TAWS_STATUS_OK;
}

taws_status activity_info(void* instance, std::uint64_t index, taws_activity_info* out, taws_error* error) noexcept {
  if (!instance || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const LayerActivity*>(instance);
  return sdk::guarded(self.api, error, "activity_info", [&] {
    if (index != 0) sdk::fail("no activity " + std::to_string(index) + " (it has one)");
    TAWS_SDK_SET_FIELD(out, id, self.id.c_str());
    TAWS_SDK_SET_FIELD(out, name, self.name.c_str());
    TAWS_SDK_SET_FIELD(out, duration, self.duration);
  });
}

// ------------------------------------------------------------- tables --

const taws_activity_template kActivity = {
    sizeof(taws_activity_template),
    kActivityTemplate,
    "an activity from a grey image registered to the map: omega = the cell's value (or 1 - value), "
    "0 outside",
    kActivityOptions,
    sdk::count_of(kActivityOptions),
    0,
    activity_create,
    sdk::destroy_instance<LayerActivity>,
    activity_count,
    activity_info,
    evaluate_layer<LayerActivity>,
    nullptr,  // score_primitives: a grey image is no geometric primitive
};

const taws_preference_template kPreference = {
    sizeof(taws_preference_template),
    kPreferenceTemplate,
    "a preference from a grey image registered to the map (costmap layer): a soft cost or a hard "
    "threshold",
    kPreferenceOptions,
    sdk::count_of(kPreferenceOptions),
    0,
    preference_create,
    sdk::destroy_instance<LayerPreference>,
    preference_count,
    preference_info,
    evaluate_layer<LayerPreference>,
    nullptr,  // score_primitives
};

const taws_activity_template* const kActivities[] = {&kActivity};
const taws_preference_template* const kPreferences[] = {&kPreference};

const taws_plugin_library kLibrary = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    kLibraryName,
    "1.0.0",
    "grey image layers registered to the map: grid_activity, grid_preference",
    kActivities,
    1,
    kPreferences,
    1,
    nullptr,
    0,
};

}  // namespace
}  // namespace taws_builtin

taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** library) {
  return taws::sdk::negotiate(query, library, taws_builtin::kLibrary, taws_builtin::kApiNeeded);
}
