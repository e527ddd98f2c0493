// A plugin library that loads fine but whose instances misbehave on request:
// each template takes an option `fault` naming one way to break the contract
// of plugin.h (or `none`, to behave). The host must turn every fault into an
// Error naming the plugin, the instance and the problem, and never crash.
//
// On purpose, nothing here guards its callbacks: exceptions thrown below
// escape across the C boundary, as a careless plugin's would.
#include <taws/plugin.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr const char* kFault = "fault";
constexpr std::uint64_t kFunctions = 2;  // activities / preferences per instance
constexpr std::uint32_t kDimension = 2;  // of the collision back end's space
constexpr double kSpaceSize = 10.0;      // its bounds: [0, 10] on each axis
constexpr double kFreeBelow = 5.0;       // configurations with x < 5 are valid
constexpr float kActivityValue = 0.5f;   // what a well-behaved instance returns
constexpr float kPreferenceValue = 1.0f;

constexpr const char* kActivityFaults =
    "none|create_fails|create_fails_silently|create_no_instance|create_throws|count_fails|"
    "count_throws|info_fails|info_throws|null_id|duplicate_ids|bad_duration|evaluate_fails|"
    "evaluate_throws|evaluate_throws_unknown|nan|above_one|negative|unwritten|destroy_throws|"
    "evaluate_fails_silently|count_fails_silently|create_fails_odd_status";
constexpr const char* kPreferenceFaults =
    "none|create_fails|count_throws|info_throws|evaluate_throws|nan|negative|infinite|unwritten|"
    "neither_kind|soft_above_one|hard_half|hard_none";
constexpr const char* kBackendFaults =
    "none|create_fails|create_throws|space_fails|zero_dimension|no_bounds|inverted_bounds|"
    "space_throws|nan_bounds|points_non_binary|motions_non_binary|points_fail|points_throw|"
    "motions_throw|bad_distance|distance_throws";

const taws_option_decl kActivityOptions[] = {{sizeof(taws_option_decl), kFault, TAWS_OPTION_STRING, "none", 0, 0,
                                              kActivityFaults, "the way this instance breaks the plugin contract",
                                              nullptr, 0, nullptr}};
const taws_option_decl kPreferenceOptions[] = {{sizeof(taws_option_decl), kFault, TAWS_OPTION_STRING, "none", 0, 0,
                                                kPreferenceFaults, "the way this instance breaks the plugin contract",
                                                nullptr, 0, nullptr}};
const taws_option_decl kBackendOptions[] = {{sizeof(taws_option_decl), kFault, TAWS_OPTION_STRING, "none", 0, 0,
                                             kBackendFaults, "the way this instance breaks the plugin contract",
                                             nullptr, 0, nullptr}};

struct Faulty {
  const taws_host_api* api = nullptr;
  std::string fault;
  std::vector<double> lower, upper;
  bool is(const char* f) const { return fault == f; }
};

Faulty& self(void* instance) {
  return *static_cast<Faulty*>(instance);
}

taws_status create(const taws_create_args* args, void** instance) {
  *instance = nullptr;
  const char* fault = nullptr;
  if (args->api->option_string(args->options, kFault, &fault) != TAWS_STATUS_OK) return TAWS_STATUS_ERROR;
  auto made = std::make_unique<Faulty>();
  made->api = args->api;
  made->fault = fault;
  if (made->is("create_fails")) {
    args->api->set_error(args->error, "option 'fault': refusing to create (as asked)");
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  if (made->is("create_fails_silently")) return TAWS_STATUS_ERROR;
  if (made->is("create_fails_odd_status")) return static_cast<taws_status>(42);
  if (made->is("create_no_instance")) return TAWS_STATUS_OK;
  if (made->is("create_throws")) throw std::runtime_error("thrown from create");
  made->lower.assign(kDimension, 0.0);
  made->upper.assign(kDimension, kSpaceSize);
  *instance = made.release();
  return TAWS_STATUS_OK;
}

void destroy(void* instance) {
  std::unique_ptr<Faulty> f(static_cast<Faulty*>(instance));
  if (f->is("destroy_throws")) throw std::runtime_error("thrown from destroy");
}

taws_status function_count(void* instance, std::uint64_t* count, taws_error* error) {
  const Faulty& f = self(instance);
  if (f.is("count_fails")) {
    f.api->set_error(error, "the function table is corrupt");
    return TAWS_STATUS_ERROR;
  }
  if (f.is("count_throws")) throw std::runtime_error("thrown from the function count");
  if (f.is("count_fails_silently")) return TAWS_STATUS_UNSUPPORTED;
  *count = kFunctions;
  return TAWS_STATUS_OK;
}

// "f0", "f1": ids and names that live as long as the library.
const char* const kIds[kFunctions] = {"f0", "f1"};

taws_status activity_info(void* instance, std::uint64_t index, taws_activity_info* out, taws_error* error) {
  const Faulty& f = self(instance);
  if (f.is("info_fails")) {
    f.api->set_error(error, "no such activity");
    return TAWS_STATUS_ERROR;
  }
  if (f.is("info_throws")) throw std::runtime_error("thrown from activity_info");
  out->id = f.is("null_id") ? nullptr : f.is("duplicate_ids") ? kIds[0] : kIds[index];
  out->name = kIds[index];
  out->duration = f.is("bad_duration") ? -1.0 : 1.0;
  out->anchor = nullptr;
  return TAWS_STATUS_OK;
}

taws_status preference_info(void* instance, std::uint64_t index, taws_preference_info* out, taws_error*) {
  const Faulty& f = self(instance);
  if (f.is("info_throws")) throw std::runtime_error("thrown from preference_info");
  out->id = kIds[index];
  out->name = kIds[index];
  const bool hard = f.is("hard_half") || f.is("hard_none");
  out->kind = f.is("neither_kind") ? 7u : std::uint32_t(hard ? TAWS_PREFERENCE_HARD : TAWS_PREFERENCE_SOFT);
  return TAWS_STATUS_OK;
}

// Writes `good` everywhere, then breaks the value of function 1 at
// configuration 1 (the last configuration when there is only one) as asked.
taws_status evaluate(const taws_evaluate_args* args, float good) {
  const Faulty& f = self(args->instance);
  if (f.is("evaluate_fails")) {
    f.api->set_error(args->error, "lookup table missing");
    return TAWS_STATUS_ERROR;
  }
  if (f.is("evaluate_fails_silently")) return TAWS_STATUS_OUT_OF_MEMORY;
  if (f.is("evaluate_throws")) throw std::runtime_error("thrown from evaluate");
  if (f.is("evaluate_throws_unknown")) throw 42;
  const std::uint64_t n = args->batch->count;
  for (std::uint64_t j = 0; j < args->count; ++j) {
    float* row = args->out + j * args->out_stride;
    const bool last = j + 1 == args->count;
    for (std::uint64_t i = 0; i < n; ++i) {
      if (last && i + 1 == n && f.is("unwritten")) continue;
      row[i] = good;
    }
    if (!last || n == 0) continue;
    float& bad = row[n - 1];
    if (f.is("nan")) bad = std::numeric_limits<float>::quiet_NaN();
    if (f.is("above_one")) bad = 1.5f;
    if (f.is("negative")) bad = -0.5f;
    if (f.is("infinite")) bad = std::numeric_limits<float>::infinity();
    if (f.is("soft_above_one")) bad = 1.5f;
    if (f.is("hard_half")) bad = 0.5f;
    if (f.is("hard_none")) bad = 0.0f;  // in range: a hard preference forbids there
  }
  return TAWS_STATUS_OK;
}
taws_status evaluate_activity(const taws_evaluate_args* args) {
  return evaluate(args, kActivityValue);
}
taws_status evaluate_preference(const taws_evaluate_args* args) {
  return evaluate(args, kPreferenceValue);
}

taws_status space_info(void* instance, taws_space_info* out, taws_error* error) {
  Faulty& f = self(instance);
  if (f.is("space_fails")) {
    f.api->set_error(error, "the robot model is missing");
    return TAWS_STATUS_ERROR;
  }
  if (f.is("space_throws")) throw std::runtime_error("thrown from space_info");
  if (f.is("inverted_bounds")) f.lower[1] = kSpaceSize + 1.0;
  if (f.is("nan_bounds")) f.upper[0] = std::numeric_limits<double>::quiet_NaN();
  out->dimension = f.is("zero_dimension") ? 0 : kDimension;
  out->lower = f.is("no_bounds") ? nullptr : f.lower.data();
  out->upper = f.upper.data();
  return TAWS_STATUS_OK;
}

taws_status check_points(const taws_validity_args* args) {
  const Faulty& f = self(args->instance);
  if (f.is("points_fail")) {
    f.api->set_error(args->error, "the scene is not loaded");
    return TAWS_STATUS_ERROR;
  }
  if (f.is("points_throw")) throw std::runtime_error("thrown from check_points");
  const taws_batch& b = *args->configs;
  for (std::uint64_t i = 0; i < b.count; ++i) args->valid[i] = b.axes[0][i] < kFreeBelow ? 1 : 0;
  if (f.is("points_non_binary") && b.count > 0) args->valid[b.count - 1] = 2;
  return TAWS_STATUS_OK;
}

taws_status check_motions(const taws_motion_args* args) {
  const Faulty& f = self(args->instance);
  if (f.is("motions_throw")) throw std::runtime_error("thrown from check_motions");
  const taws_batch& a = *args->from;
  const taws_batch& b = *args->to;
  for (std::uint64_t i = 0; i < a.count; ++i)
    args->valid[i] = a.axes[0][i] < kFreeBelow && b.axes[0][i] < kFreeBelow ? 1 : 0;
  if (f.is("motions_non_binary") && a.count > 0) args->valid[0] = 255;
  return TAWS_STATUS_OK;
}

taws_status distances(void* instance, const taws_batch* from, const taws_batch* to, double* out, taws_error*) {
  const Faulty& f = self(instance);
  if (f.is("distance_throws")) throw std::runtime_error("thrown from distances");
  for (std::uint64_t i = 0; i < from->count; ++i) {
    const double dx = to->axes[0][i] - from->axes[0][i], dy = to->axes[1][i] - from->axes[1][i];
    out[i] = f.is("bad_distance") ? -1.0 : std::sqrt(dx * dx + dy * dy);
  }
  return TAWS_STATUS_OK;
}

const taws_activity_template kActivity = {sizeof(taws_activity_template),
                                          "faulty_activity",
                                          "activities that break the contract on request",
                                          kActivityOptions,
                                          1,
                                          0,
                                          create,
                                          destroy,
                                          function_count,
                                          activity_info,
                                          evaluate_activity,
                                          nullptr};
const taws_preference_template kPreference = {sizeof(taws_preference_template),
                                              "faulty_preference",
                                              "preferences that break the contract on request",
                                              kPreferenceOptions,
                                              1,
                                              0,
                                              create,
                                              destroy,
                                              function_count,
                                              preference_info,
                                              evaluate_preference,
                                              nullptr};
const taws_collision_backend kBackend = {sizeof(taws_collision_backend),
                                         "faulty_backend",
                                         "a 2-D space that breaks the contract on request",
                                         kBackendOptions,
                                         1,
                                         0,
                                         create,
                                         destroy,
                                         space_info,
                                         check_points,
                                         check_motions,
                                         distances};

const taws_activity_template* const kActivities[] = {&kActivity};
const taws_preference_template* const kPreferences[] = {&kPreference};
const taws_collision_backend* const kBackends[] = {&kBackend};

const taws_plugin_library kLibrary = {sizeof(taws_plugin_library),
                                      TAWS_ABI_VERSION,
                                      "taws-test-faulty",
                                      "0.0.1",
                                      "instances that misbehave on request (loader tests)",
                                      kActivities,
                                      1,
                                      kPreferences,
                                      1,
                                      kBackends,
                                      1};

}  // namespace

extern "C" TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query,
                                                            const taws_plugin_library** library) {
  *library = nullptr;
  if (query->host_abi_version != TAWS_ABI_VERSION) return TAWS_STATUS_ABI_MISMATCH;
  *library = &kLibrary;
  return TAWS_STATUS_OK;
}
