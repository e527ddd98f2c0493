// taws_rcll_machine: RoboCup Logistics League machines as activities. Each
// machine gives `put <name> input` (standing in front of its input side) and
// `pick <name> output` (in front of its output side). Built against the SDK
// only; nothing but C crosses the boundary.
#include <taws/plugin.h>
#include <taws/plugin.hpp>

#include <cmath>
#include <cstddef>
#include <memory>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "RcllMachines.h"

namespace taws_builtin {
namespace {

namespace sdk = taws::sdk;

constexpr const char* kLibraryName = "taws-builtin-rcll-machine";
constexpr const char* kTemplate = "rcll_machine";
constexpr double kMaxDuration = 1e6;    // seconds
constexpr double kMaxDistance = 100.0;  // metres, for reach / tolerances / sizes
constexpr double kMinSize = 1e-3;       // metres, a machine side
constexpr double kMaxMachines = 100000;
// Declared bounds: the SDK gives no "unbounded", so coordinates get real ones.
constexpr double kMaxCoordinate = 1e6;              // metres, far beyond any map
constexpr double kMaxYaw = 4.0 * std::numbers::pi;  // radians

// ------------------------------------------------------------ options --

constexpr taws_field_decl field(const char* name, taws_option_type type, const char* default_value, double lo,
                                double hi, const char* help) {
  return taws_field_decl{sizeof(taws_field_decl), name, type, default_value, lo, hi, help};
}

const taws_field_decl kMachineFields[] = {
    field("name", TAWS_OPTION_STRING, nullptr, 0, 0, "machine name, e.g. C-CS1 (no spaces; unique)"),
    field("x", TAWS_OPTION_REAL, nullptr, -kMaxCoordinate, kMaxCoordinate, "centre x, metres (world frame)"),
    field("y", TAWS_OPTION_REAL, nullptr, -kMaxCoordinate, kMaxCoordinate, "centre y, metres (world frame)"),
    field("yaw", TAWS_OPTION_REAL, "0", -kMaxYaw, kMaxYaw, "heading of the machine's x axis (the long side), radians"),
    field("width", TAWS_OPTION_REAL, "0.7", kMinSize, kMaxDistance, "long side (machine x axis), metres"),
    field("depth", TAWS_OPTION_REAL, "0.35", kMinSize, kMaxDistance, "short side (machine y axis), metres"),
    field("input", TAWS_OPTION_STRING, "'+y'", 0, 0,
          "+y or -y: the long side (in the machine frame) where work-pieces are put; output is the "
          "other one"),
    field("type", TAWS_OPTION_STRING, "''", 0, 0, "machine type (BS, CS, RS, DS, SS); informational"),
};

constexpr taws_option_decl option(const char* name, taws_option_type type, const char* default_value, double lo,
                                  double hi, const char* help) {
  return taws_option_decl{
      sizeof(taws_option_decl), name, type, default_value, lo, hi, nullptr, help, nullptr, 0, nullptr};
}

const taws_option_decl kOptions[] = {
    taws_option_decl{sizeof(taws_option_decl), "machines", TAWS_OPTION_RECORDS, nullptr, 1, kMaxMachines, nullptr,
                     "the machines, inline or {file: FILE.yaml, key: machines} (flat records)", kMachineFields,
                     sdk::count_of(kMachineFields), "machines"},
    option("reach", TAWS_OPTION_REAL, "0.5", kMinSize, kMaxDistance,
           "furthest the robot's centre may stand in front of a side's face, metres"),
    option("standoff_min", TAWS_OPTION_REAL, "0.15", 0, kMaxDistance,
           "nearest the robot's centre may stand in front of a side's face, metres (< reach)"),
    option("lateral_tolerance", TAWS_OPTION_REAL, "0.2", 0, kMaxDistance,
           "how far the robot's centre may be off the side's centre line, metres"),
    option("put_duration", TAWS_OPTION_REAL, "8", 0, kMaxDuration, "seconds to put a work-piece (input side)"),
    option("pick_duration", TAWS_OPTION_REAL, "8", 0, kMaxDuration, "seconds to pick a work-piece (output side)"),
    taws_option_decl{sizeof(taws_option_decl), "line_of_sight", TAWS_OPTION_BOOL, "true", 0, 0, nullptr,
                     "the robot must see the side's centre point (map's occupied cells block, the target cell "
                     "does not)",
                     nullptr, 0, nullptr},
};

// Host API entries used: options, records, map_info, segments_clear.
constexpr std::size_t kApiNeeded = TAWS_SDK_SIZE_THROUGH(taws_host_api, segments_clear);

// ---------------------------------------------------------- instance --

struct Activity {
  std::string id, name;
  double duration = 0.0;
  MachineSide side;
  double anchor[2] = {0.0, 0.0};  // the side's centre point, for drawing
};

struct MachineSet {
  const taws_host_api* api = nullptr;
  const taws_host* host = nullptr;
  std::vector<RcllMachine> machines;
  std::vector<Activity> activities;  // machine k: 2k = put (input), 2k + 1 = pick (output)
  DockingArea area;
  bool line_of_sight = true;
};

// Segments from the robot to side centres through the host's sight layer.
void sight_query(const MachineSet& self, const double* fx, const double* fy, const double* tx, const double* ty,
                 std::uint64_t n, std::uint8_t* clear, taws_error* error) {
  const double* from_axes[2] = {fx, fy};
  const double* to_axes[2] = {tx, ty};
  const taws_batch from{sizeof(taws_batch), 2, n, from_axes};
  const taws_batch to{sizeof(taws_batch), 2, n, to_axes};
  auto q = sdk::sized<taws_segment_query>();
  q.layer = TAWS_LAYER_SIGHT;
  q.flags = TAWS_SEGMENT_EXEMPT_TARGET_CELL;
  q.from = &from;
  q.to = &to;
  q.clear = clear;
  const taws_status s = self.api->segments_clear(self.host, &q, error);
  if (s == TAWS_STATUS_UNSUPPORTED) {
    sdk::OptionReader::fail("line_of_sight",
                            "this scene has no line-of-sight layer (it needs a 2-D map); set "
                            "line_of_sight: false");
  }
  sdk::check_host(s);  // the host has written the message
}

taws_status create(const taws_create_args* args, void** instance) noexcept {
  return sdk::create_instance(args, instance, kApiNeeded, [](const taws_create_args& a) {
    const sdk::OptionReader o(a);
    auto set = std::make_unique<MachineSet>();
    set->api = a.api;
    set->host = a.host;
    set->area.reach = o.real("reach");
    set->area.standoff_min = o.real("standoff_min");
    set->area.lateral_tolerance = o.real("lateral_tolerance");
    if (!(set->area.standoff_min < set->area.reach)) {
      o.fail("standoff_min", "must be less than reach (" + std::to_string(set->area.reach) + " m)");
    }
    const double put = o.real("put_duration"), pick = o.real("pick_duration");
    set->line_of_sight = o.boolean("line_of_sight");

    const std::uint64_t n = o.record_count("machines");
    std::set<std::string> names;
    for (std::uint64_t i = 0; i < n; ++i) {
      sdk::Record record = o.record("machines", i);
      RcllMachine m;
      m.name = record.string("name");
      record.set_label(m.name);
      if (m.name.empty()) record.fail("name", "empty machine name");
      if (m.name.find_first_of(" \t\r\n") != std::string::npos) {
        record.fail("name", "machine name '" + m.name + "' contains white space");
      }
      if (!names.insert(m.name).second) record.fail("name", "two machines named '" + m.name + "'");
      m.type = record.string("type");
      m.x = record.real("x");
      m.y = record.real("y");
      m.yaw = record.real("yaw");
      m.width = record.real("width");
      m.depth = record.real("depth");
      const std::string input_side = record.string("input");
      if (input_side == "+y")
        m.input_sign = +1;
      else if (input_side == "-y")
        m.input_sign = -1;
      else
        record.fail("input", "expected +y or -y, got '" + input_side + "'");
      set->machines.push_back(m);
      for (const bool input : {true, false}) {
        Activity act{m.name + (input ? ".input" : ".output"),
                     (input ? "put " : "pick ") + m.name + (input ? " input" : " output"), input ? put : pick,
                     MachineSide::of(m, input)};
        act.anchor[0] = act.side.cx;
        act.anchor[1] = act.side.cy;
        set->activities.push_back(act);
      }
    }

    auto info = sdk::sized<taws_map_info>();
    if (a.api->map_info(a.host, &info) == TAWS_STATUS_OK && info.dimension < 2) {
      sdk::fail("needs a configuration space whose first two coordinates are x and y (this one has " +
                std::to_string(info.dimension) + ")");
    }
    // Probe the sight layer now, so that a scene without one fails here with
    // a clear message rather than at the first evaluation.
    if (set->line_of_sight && !set->activities.empty()) {
      const MachineSide& s = set->activities.front().side;
      const double fx = s.cx + s.nx * set->area.reach, fy = s.cy + s.ny * set->area.reach;
      std::uint8_t clear = 0;
      sight_query(*set, &fx, &fy, &s.cx, &s.cy, 1, &clear, a.error);
    }
    return set;
  });
}

taws_status activity_count(void* instance, std::uint64_t* count, taws_error*) noexcept {
  if (!instance || !count) return TAWS_STATUS_INVALID_ARGUMENT;
  *count = static_cast<const MachineSet*>(instance)->activities.size();
  return TAWS_STATUS_OK;
}

taws_status activity_info(void* instance, std::uint64_t index, taws_activity_info* out, taws_error* error) noexcept {
  if (!instance || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const MachineSet*>(instance);
  return sdk::guarded(self.api, error, "activity_info", [&] {
    if (index >= self.activities.size()) {
      sdk::fail("no activity " + std::to_string(index) + " (it has " + std::to_string(self.activities.size()) + ")");
    }
    const Activity& act = self.activities[index];
    TAWS_SDK_SET_FIELD(out, id, act.id.c_str());
    TAWS_SDK_SET_FIELD(out, name, act.name.c_str());
    TAWS_SDK_SET_FIELD(out, duration, act.duration);
    TAWS_SDK_SET_FIELD(out, anchor, act.anchor);
  });
}

taws_status evaluate(const taws_evaluate_args* args) noexcept {
  if (!sdk::call_args_ok(args)) return TAWS_STATUS_INVALID_ARGUMENT;
  const auto& self = *static_cast<const MachineSet*>(args->instance);
  return sdk::guarded(self.api, args->error, "evaluate", [&] {
    if (!sdk::check_evaluate(*args, self.activities.size(), 2)) return;
    const std::uint64_t n = args->batch->count;
    const double* xs = args->batch->axes[0];
    const double* ys = args->batch->axes[1];
    // Scratch for the line-of-sight queries of one side (per call: thread-safe).
    std::vector<std::uint64_t> inside;
    std::vector<double> fx, fy, tx, ty;
    std::vector<std::uint8_t> clear;
    for (std::uint64_t j = 0; j < args->count; ++j) {
      const MachineSide& side = self.activities[args->first + j].side;
      float* out = args->out + j * args->out_stride;
      inside.clear();
      for (std::uint64_t i = 0; i < n; ++i) {
        const bool in = side.in_front(xs[i], ys[i], self.area);
        out[i] = in ? 1.0f : 0.0f;
        if (in) inside.push_back(i);
      }
      if (!self.line_of_sight || inside.empty()) continue;
      const std::size_t m = inside.size();
      fx.resize(m);
      fy.resize(m);
      tx.assign(m, side.cx);
      ty.assign(m, side.cy);
      clear.assign(m, 0);
      for (std::size_t k = 0; k < m; ++k) {
        fx[k] = xs[inside[k]];
        fy[k] = ys[inside[k]];
      }
      sight_query(self, fx.data(), fy.data(), tx.data(), ty.data(), m, clear.data(), args->error);
      for (std::size_t k = 0; k < m; ++k) {
        if (!clear[k]) out[inside[k]] = 0.0f;
      }
    }
  });
}

// ------------------------------------------------------------- tables --

const taws_activity_template kActivity = {
    sizeof(taws_activity_template),
    kTemplate,
    "RoboCup Logistics League machines: put at the input side, pick at the output side (omega = 1 "
    "in a small "
    "area in front of the side, with line of sight)",
    kOptions,
    sdk::count_of(kOptions),
    0,
    create,
    sdk::destroy_instance<MachineSet>,
    activity_count,
    activity_info,
    evaluate,
    nullptr,  // score_primitives: evaluated by the plugin
};

const taws_activity_template* const kActivities[] = {&kActivity};

const taws_plugin_library kLibrary = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    kLibraryName,
    "1.0.0",
    "RoboCup Logistics League machines (rcll_machine)",
    kActivities,
    1,
    nullptr,
    0,
    nullptr,
    0,
};

}  // namespace
}  // namespace taws_builtin

taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** library) {
  return taws::sdk::negotiate(query, library, taws_builtin::kLibrary, taws_builtin::kApiNeeded);
}
