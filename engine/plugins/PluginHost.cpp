#include "taws/plugins/PluginHost.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <set>

#include "plugins/PluginWatchdog.h"
#include "taws/collision/GridCollisionChecker.h"
#include "taws/collision/GridTraversal.h"
#include "taws/core/Error.h"
#include "taws/core/Format.h"
#include "taws/core/Log.h"
#include "taws/core/Stopwatch.h"
#include "taws/map/Inflation.h"
#include "taws/map/MapIO.h"
#include "taws/plugins/ScorePrimitives.h"

namespace taws {

struct PluginHost::LoadedGrid {
  std::string path;
  taws_grid grid{};
  std::vector<float> values;
};

namespace {

std::string str(const char* s) {
  return s ? std::string(s) : std::string();
}

// Copies `full` into a caller's struct of possibly smaller (older) size.
template <class T>
void copy_versioned(const T& full, T* out) {
  const std::uint32_t size = out->struct_size;
  std::memcpy(static_cast<void*>(out), &full, std::min<std::size_t>(size, sizeof(T)));
  out->struct_size = size;
}

const OptionValue* option_of(const taws_options* options, const char* name, taws_option_type type) {
  if (!options || !name) return nullptr;
  const OptionValue* v = PluginOptions::from_handle(options)->find(name);
  return v && v->type == type ? v : nullptr;
}

const OptionScalar* field_of(const taws_options* options, const char* name, std::uint64_t index, const char* field) {
  const OptionValue* v = option_of(options, name, TAWS_OPTION_RECORDS);
  if (!v || index >= v->records.size() || !field) return nullptr;
  const auto it = v->records[index].fields.find(field);
  return it == v->records[index].fields.end() ? nullptr : &it->second;
}

}  // namespace

struct HostApiImpl {
  static void set_error(taws_error* error, const char* format, ...) {
    if (!error || !format) return;
    va_list args;
    va_start(args, format);
    va_list copy;
    va_copy(copy, args);
    const int n = std::vsnprintf(nullptr, 0, format, copy);
    va_end(copy);
    std::string msg(n > 0 ? std::size_t(n) : 0, '\0');
    if (n > 0) std::vsnprintf(msg.data(), msg.size() + 1, format, args);
    va_end(args);
    PluginError::from_handle(error)->set(std::move(msg));
  }

  static void log(const taws_host*, taws_log_level level, const char* message) {
    const std::string m = "plugin: " + str(message);
    if (level >= TAWS_LOG_WARNING)
      log_warning(m);
    else if (level == TAWS_LOG_INFO)
      log_info(m);
    else
      log_debug(m);
  }

  static taws_status option_bool(const taws_options* o, const char* name, std::int32_t* out) {
    const OptionValue* v = option_of(o, name, TAWS_OPTION_BOOL);
    if (!v || !out) return TAWS_STATUS_INVALID_ARGUMENT;
    *out = std::get<bool>(v->scalar) ? 1 : 0;
    return TAWS_STATUS_OK;
  }
  static taws_status option_int(const taws_options* o, const char* name, std::int64_t* out) {
    const OptionValue* v = option_of(o, name, TAWS_OPTION_INT);
    if (!v || !out) return TAWS_STATUS_INVALID_ARGUMENT;
    *out = std::get<std::int64_t>(v->scalar);
    return TAWS_STATUS_OK;
  }
  static taws_status option_real(const taws_options* o, const char* name, double* out) {
    const OptionValue* v = option_of(o, name, TAWS_OPTION_REAL);
    if (!v || !out) return TAWS_STATUS_INVALID_ARGUMENT;
    *out = std::get<double>(v->scalar);
    return TAWS_STATUS_OK;
  }
  static taws_status option_string(const taws_options* o, const char* name, const char** out) {
    const OptionValue* v = option_of(o, name, TAWS_OPTION_STRING);
    if (!v) v = option_of(o, name, TAWS_OPTION_PATH);
    if (!v || !out) return TAWS_STATUS_INVALID_ARGUMENT;
    *out = std::get<std::string>(v->scalar).c_str();
    return TAWS_STATUS_OK;
  }
  static taws_status option_real_list(const taws_options* o, const char* name, const double** values,
                                      std::uint64_t* count) {
    const OptionValue* v = option_of(o, name, TAWS_OPTION_REAL_LIST);
    if (!v || !values || !count) return TAWS_STATUS_INVALID_ARGUMENT;
    const auto& list = std::get<std::vector<double>>(v->scalar);
    *values = list.data();
    *count = list.size();
    return TAWS_STATUS_OK;
  }
  static taws_status record_count(const taws_options* o, const char* name, std::uint64_t* count) {
    const OptionValue* v = option_of(o, name, TAWS_OPTION_RECORDS);
    if (!v || !count) return TAWS_STATUS_INVALID_ARGUMENT;
    *count = v->records.size();
    return TAWS_STATUS_OK;
  }
  template <class T, class Out>
  static taws_status record_get(const taws_options* o, const char* name, std::uint64_t i, const char* field, Out* out) {
    const OptionScalar* f = field_of(o, name, i, field);
    if (!f || !out || !std::holds_alternative<T>(*f)) return TAWS_STATUS_INVALID_ARGUMENT;
    if constexpr (std::is_same_v<T, std::string>)
      *out = std::get<T>(*f).c_str();
    else if constexpr (std::is_same_v<T, bool>)
      *out = std::get<T>(*f) ? 1 : 0;
    else
      *out = std::get<T>(*f);
    return TAWS_STATUS_OK;
  }
  static taws_status record_bool(const taws_options* o, const char* n, std::uint64_t i, const char* f,
                                 std::int32_t* out) {
    return record_get<bool>(o, n, i, f, out);
  }
  static taws_status record_int(const taws_options* o, const char* n, std::uint64_t i, const char* f,
                                std::int64_t* out) {
    return record_get<std::int64_t>(o, n, i, f, out);
  }
  static taws_status record_real(const taws_options* o, const char* n, std::uint64_t i, const char* f, double* out) {
    return record_get<double>(o, n, i, f, out);
  }
  static taws_status record_string(const taws_options* o, const char* n, std::uint64_t i, const char* f,
                                   const char** out) {
    return record_get<std::string>(o, n, i, f, out);
  }
  static taws_status record_real_list(const taws_options* o, const char* n, std::uint64_t i, const char* f,
                                      const double** values, std::uint64_t* count) {
    const OptionScalar* s = field_of(o, n, i, f);
    if (!s || !values || !count || !std::holds_alternative<std::vector<double>>(*s))
      return TAWS_STATUS_INVALID_ARGUMENT;
    const auto& list = std::get<std::vector<double>>(*s);
    *values = list.data();
    *count = list.size();
    return TAWS_STATUS_OK;
  }

  static taws_status map_info(const taws_host* h, taws_map_info* out) {
    if (!h || !out || out->struct_size < offsetof(taws_map_info, lower)) return TAWS_STATUS_INVALID_ARGUMENT;
    const PluginHost* host = PluginHost::from_handle(h);
    taws_map_info full{};
    full.struct_size = sizeof full;
    full.dimension = static_cast<std::uint32_t>(host->lower_.size());
    full.lower = host->lower_.data();
    full.upper = host->upper_.data();
    if (const GridCollisionChecker* g = host->grid_) {
      full.has_grid = 1;
      full.width = g->grid().width();
      full.height = g->grid().height();
      full.resolution = g->grid().resolution();
      full.origin_x = g->grid().origin().x;
      full.origin_y = g->grid().origin().y;
      full.origin_yaw = g->grid().origin().yaw;
      full.robot_radius = g->options().robot_radius;
    }
    copy_versioned(full, out);
    return TAWS_STATUS_OK;
  }

  static taws_status segments_clear(const taws_host* h, const taws_segment_query* q, taws_error* error) {
    if (!h || !q || q->struct_size < sizeof(taws_segment_query) || !q->from || !q->to || !q->clear) {
      set_error(error, "segments_clear: incomplete query");
      return TAWS_STATUS_INVALID_ARGUMENT;
    }
    const PluginHost* host = PluginHost::from_handle(h);
    const taws_batch& a = *q->from;
    const taws_batch& b = *q->to;
    // One-to-many: every segment ends at to[0].
    const bool broadcast = (q->flags & TAWS_SEGMENT_BROADCAST_TO) != 0;
    if (broadcast && b.count != 1) {
      set_error(error, "segments_clear: TAWS_SEGMENT_BROADCAST_TO needs one configuration in `to`, got %llu",
                static_cast<unsigned long long>(b.count));
      return TAWS_STATUS_INVALID_ARGUMENT;
    }
    if ((!broadcast && a.count != b.count) || a.dimension != b.dimension || (a.count && (!a.axes || !b.axes))) {
      set_error(error, "segments_clear: `from` and `to` differ in size or dimension");
      return TAWS_STATUS_INVALID_ARGUMENT;
    }
    const auto target = [broadcast](std::uint64_t i) { return broadcast ? std::uint64_t(0) : i; };
    const GridCollisionChecker* g = host->grid_;
    if (q->layer == TAWS_LAYER_SIGHT) {
      if (!g || a.dimension != 2) {
        set_error(error, "segments_clear: line of sight needs a 2-D map scene");
        return TAWS_STATUS_UNSUPPORTED;
      }
      const bool exempt = (q->flags & TAWS_SEGMENT_EXEMPT_TARGET_CELL) != 0;
      for (std::uint64_t i = 0; i < a.count; ++i) {
        const std::uint64_t j = target(i);
        q->clear[i] = host->sight_clear(a.axes[0][i], a.axes[1][i], b.axes[0][j], b.axes[1][j], exempt) ? 1 : 0;
      }
      return TAWS_STATUS_OK;
    }
    if (q->layer != TAWS_LAYER_COLLISION) {
      set_error(error, "segments_clear: unknown layer %u", q->layer);
      return TAWS_STATUS_INVALID_ARGUMENT;
    }
    const CollisionChecker* cc = g ? static_cast<const CollisionChecker*>(g) : host->space_;
    if (!cc || cc->dimension() != a.dimension) {
      set_error(error, "segments_clear: no %u-D collision scene", a.dimension);
      return TAWS_STATUS_UNSUPPORTED;
    }
    const std::size_t dim = a.dimension;
    std::vector<double> from(a.count * dim), to(a.count * dim);
    for (std::uint64_t i = 0; i < a.count; ++i)
      for (std::size_t d = 0; d < dim; ++d) {
        from[i * dim + d] = a.axes[d][i];
        to[i * dim + d] = b.axes[d][target(i)];
      }
    cc->check_motions(from, to, {q->clear, a.count});
    return TAWS_STATUS_OK;
  }

  static const char* status_name(taws_status status) { return to_string(status); }

  // option_get: any option or record field, every failure described.
  static taws_status option_get(const taws_options* o, taws_option_query* q) {
    if (!q || q->struct_size < offsetof(taws_option_query, error) + sizeof(taws_error*)) {
      return TAWS_STATUS_INVALID_ARGUMENT;  // no error handle to write to
    }
    taws_error* e = q->error;
    if (!o || !q->name) {
      set_error(e, "option_get: no options handle or no option name");
      return TAWS_STATUS_INVALID_ARGUMENT;
    }
    const PluginOptions& options = *PluginOptions::from_handle(o);
    const std::string name = q->name;
    const OptionValue* v = options.find(name);
    if (!v) {
      std::string names;
      for (const auto& [n, value] : options.values()) names += (names.empty() ? "" : ", ") + n;
      set_error(e, "option '%s': the plugin declares no such option (declared: %s)", q->name,
                names.empty() ? "none" : names.c_str());
      return TAWS_STATUS_INVALID_ARGUMENT;
    }
    const auto wrong_type = [&](const std::string& what, taws_option_type actual) {
      set_error(e, "%s is a %s option, asked for as %s", what.c_str(), to_string(actual),
                to_string(static_cast<taws_option_type>(q->type)));
      return TAWS_STATUS_INVALID_ARGUMENT;
    };
    const std::string where = "option '" + name + "'";
    const OptionScalar* scalar = &v->scalar;
    taws_option_type actual = v->type;
    std::string what = where;
    if (q->field) {
      if (v->type != TAWS_OPTION_RECORDS) {
        set_error(e, "%s is a %s option, not records (asked for field '%s')", where.c_str(), to_string(v->type),
                  q->field);
        return TAWS_STATUS_INVALID_ARGUMENT;
      }
      if (q->index >= v->records.size()) {
        set_error(e, "%s: record %llu does not exist (%zu records)", where.c_str(),
                  static_cast<unsigned long long>(q->index), v->records.size());
        return TAWS_STATUS_INVALID_ARGUMENT;
      }
      const auto& fields = v->records[q->index].fields;
      const auto it = fields.find(q->field);
      if (it == fields.end()) {
        std::string names;
        for (const auto& [n, value] : fields) names += (names.empty() ? "" : ", ") + n;
        set_error(e, "%s: records have no field '%s' (fields: %s)", where.c_str(), q->field, names.c_str());
        return TAWS_STATUS_INVALID_ARGUMENT;
      }
      scalar = &it->second;
      what = where + ": record " + std::to_string(q->index) + ": field '" + q->field + "'";
      constexpr taws_option_type kByIndex[] = {TAWS_OPTION_BOOL, TAWS_OPTION_INT, TAWS_OPTION_REAL, TAWS_OPTION_STRING,
                                               TAWS_OPTION_REAL_LIST};
      actual = kByIndex[scalar->index()];
    }
    const bool as_string = q->type == TAWS_OPTION_STRING && actual == TAWS_OPTION_PATH;
    if (q->type != std::uint32_t(actual) && !as_string) return wrong_type(what, actual);
    switch (actual) {
      case TAWS_OPTION_BOOL:
        q->bool_value = std::get<bool>(*scalar) ? 1 : 0;
        break;
      case TAWS_OPTION_INT:
        q->int_value = std::get<std::int64_t>(*scalar);
        break;
      case TAWS_OPTION_REAL:
        q->real_value = std::get<double>(*scalar);
        break;
      case TAWS_OPTION_STRING:
      case TAWS_OPTION_PATH:
        q->string_value = std::get<std::string>(*scalar).c_str();
        break;
      case TAWS_OPTION_REAL_LIST: {
        const auto& list = std::get<std::vector<double>>(*scalar);
        q->list_values = list.data();
        q->list_count = list.size();
        break;
      }
      case TAWS_OPTION_RECORDS:
        q->list_count = v->records.size();
        break;
    }
    return TAWS_STATUS_OK;
  }

  static taws_status read_grid(const taws_host* h, const char* path, taws_grid* out, taws_error* error) {
    if (!h || !path || !out || out->struct_size < offsetof(taws_grid, values)) {
      set_error(error, "read_grid: bad arguments");
      return TAWS_STATUS_INVALID_ARGUMENT;
    }
    const PluginHost* host = PluginHost::from_handle(h);
    std::filesystem::path p = path;
    if (p.is_relative()) p = host->base_dir_ / p;
    try {
      const RosMap map = load_ros_map(p);
      auto loaded = std::make_unique<PluginHost::LoadedGrid>();
      loaded->path = p.string();
      const OccupancyGrid& g = map.grid;
      loaded->values.resize(g.cell_count());
      for (std::size_t i = 0; i < g.cell_count(); ++i) {
        const std::int8_t v = g.values()[i];
        loaded->values[i] = v < 0 ? -1.0f : float(v) / 100.0f;
      }
      taws_grid& t = loaded->grid;
      t.struct_size = sizeof t;
      t.width = g.width();
      t.height = g.height();
      t.resolution = g.resolution();
      t.origin_x = g.origin().x;
      t.origin_y = g.origin().y;
      t.origin_yaw = g.origin().yaw;
      t.values = loaded->values.data();
      const PluginHost::LoadedGrid& kept = host->keep_grid(std::move(loaded));
      copy_versioned(kept.grid, out);
      return TAWS_STATUS_OK;
    } catch (const Error& e) {
      set_error(error, "%s", e.what());
      return TAWS_STATUS_ERROR;
    }
  }
};

const taws_host_api* PluginHost::api() {
  static const taws_host_api table = [] {
    taws_host_api t{};
    t.struct_size = sizeof t;
    t.abi_version = TAWS_ABI_VERSION;
    t.set_error = &HostApiImpl::set_error;
    t.log = &HostApiImpl::log;
    t.option_bool = &HostApiImpl::option_bool;
    t.option_int = &HostApiImpl::option_int;
    t.option_real = &HostApiImpl::option_real;
    t.option_string = &HostApiImpl::option_string;
    t.option_real_list = &HostApiImpl::option_real_list;
    t.record_count = &HostApiImpl::record_count;
    t.record_bool = &HostApiImpl::record_bool;
    t.record_int = &HostApiImpl::record_int;
    t.record_real = &HostApiImpl::record_real;
    t.record_string = &HostApiImpl::record_string;
    t.record_real_list = &HostApiImpl::record_real_list;
    t.map_info = &HostApiImpl::map_info;
    t.segments_clear = &HostApiImpl::segments_clear;
    t.read_grid = &HostApiImpl::read_grid;
    t.option_get = &HostApiImpl::option_get;
    t.status_name = &HostApiImpl::status_name;
    return t;
  }();
  return &table;
}

PluginHost::PluginHost(const GridCollisionChecker* grid_scene, std::filesystem::path base_dir, PluginCallPolicy policy)
    : PluginHost(static_cast<const CollisionChecker*>(grid_scene), std::move(base_dir), std::move(policy)) {}

PluginHost::PluginHost(const CollisionChecker* space, std::filesystem::path base_dir, PluginCallPolicy policy)
    : space_(space), base_dir_(std::move(base_dir)) {
  if (policy.call_limit > 0.0) watchdog_ = std::make_unique<PluginWatchdog>(std::move(policy), overrun_);
  grid_ = dynamic_cast<const GridCollisionChecker*>(space);
  if (grid_) {
    const OccupancyGrid& g = grid_->grid();
    sight_ = g.occupied_mask();
    // No inflation: the clearance is of the occupied cells themselves.
    inflate(sight_, g.width(), g.height(), 0.0, sight_clearance_);
  }
  if (space_) {
    lower_ = space_->bounds().lower;
    upper_ = space_->bounds().upper;
  }
}

bool PluginHost::sight_clear(double wx0, double wy0, double wx1, double wy1, bool exempt_target) const {
  const OccupancyGrid& grid = grid_->grid();
  double x0, y0, x1, y1;
  grid.world_to_grid(wx0, wy0, x0, y0);
  grid.world_to_grid(wx1, wy1, x1, y1);
  const GridView view{sight_.data(), grid.width(), grid.height()};
  const double W = grid.width(), H = grid.height();
  if (!(x0 >= 0 && y0 >= 0 && x0 < W && y0 < H && x1 >= 0 && y1 >= 0 && x1 < W && y1 < H)) {
    return segment_clear(view, x0, y0, x1, y1, exempt_target);
  }
  // Sphere tracing: the ball of radius clearance(q) around q holds no occupied
  // cell, so the segment is clear up to that far. When the balls reach the end
  // the answer is "clear"; when the free space gets narrower than a cell, the
  // exact traversal decides, over the whole segment. (Restarting it midway
  // would change how it breaks ties at lattice corners, and the reference
  // dataset puts object centres exactly on them.)
  const double dx = x1 - x0, dy = y1 - y0;
  const double length = std::sqrt(dx * dx + dy * dy);
  constexpr double kMinStep = 1.0;  // cells
  double t = 0.0;
  while (true) {
    const double qx = x0 + dx * (length > 0 ? t / length : 0.0), qy = y0 + dy * (length > 0 ? t / length : 0.0);
    const double r = sight_clearance_[grid.index(std::uint32_t(qx), std::uint32_t(qy))];
    if (t + r >= length) return true;
    if (r < kMinStep) return segment_clear(view, x0, y0, x1, y1, exempt_target);
    t += r;
  }
}

PluginHost::~PluginHost() = default;

const PluginHost::LoadedGrid& PluginHost::keep_grid(std::unique_ptr<LoadedGrid> grid) const {
  std::lock_guard lock(grids_mutex_);
  grids_.push_back(std::move(grid));
  return *grids_.back();
}

// ------------------------------------------------------------------ instances

namespace {

// Struct-of-arrays view of a configuration-major block, in per-thread scratch.
struct SoaBatch {
  std::vector<double> storage;
  std::vector<const double*> axes;
  taws_batch batch{};
  void fill(std::span<const double> configs, std::size_t dim) {
    const std::size_t n = dim ? configs.size() / dim : 0;
    storage.resize(n * dim);
    axes.resize(dim);
    for (std::size_t d = 0; d < dim; ++d) {
      double* a = storage.data() + d * n;
      for (std::size_t i = 0; i < n; ++i) a[i] = configs[i * dim + d];
      axes[d] = a;
    }
    batch.struct_size = sizeof batch;
    batch.dimension = static_cast<std::uint32_t>(dim);
    batch.count = n;
    batch.axes = axes.data();
  }
};

std::string config_text(std::span<const double> configs, std::size_t dim, std::size_t i) {
  std::string s = "(";
  for (std::size_t d = 0; d < dim; ++d) s += (d ? ", " : "") + format_double(configs[i * dim + d]);
  return s + ")";
}

}  // namespace

ScoringPlugin::ScoringPlugin(PluginTemplateRef ref, std::string instance_name, PluginOptions options)
    : ref_(std::move(ref)),
      instance_name_(std::move(instance_name)),
      template_name_(ref_.name()),
      options_(std::move(options)) {}

ScoringPlugin::~ScoringPlugin() = default;

std::string ScoringPlugin::context() const {
  return std::string(to_string(ref_.kind)) + " plugin '" + template_name_ + "' (instance '" + instance_name_ + "', " +
         ref_.library->path().string() + ")";
}

void ScoringPlugin::create(const PluginHost& host) {
  host_ = &host;
  PluginError error;
  taws_create_args args{};
  args.struct_size = sizeof args;
  args.api = PluginHost::api();
  args.host = host.handle();
  args.options = options_.handle();
  args.instance_name = instance_name_.c_str();
  args.error = error.handle();
  taws_status status = TAWS_STATUS_ERROR;
  {
    const auto who = [this] { return context(); };
    const PluginCallWatch watch(watchdog(), "create", who);
    try {
      if (activity_)
        status = static_cast<const taws_activity_template*>(ref_.table)->create(&args, &instance_);
      else
        status = static_cast<const taws_preference_template*>(ref_.table)->create(&args, &instance_);
    } catch (...) {
      throw Error(context() + ": create threw an exception across the C boundary");
    }
    watch.check();
  }
  if (status != TAWS_STATUS_OK) {
    instance_ = nullptr;
    throw Error(context() + ": " + (error.message().empty() ? call_failure("create", status, "") : error.message()));
  }
  if (!instance_) throw Error(context() + ": create returned TAWS_STATUS_OK but no instance");
}

bool ScoringPlugin::has_evaluate_callback() const {
  if (activity_) return static_cast<const taws_activity_template*>(ref_.table)->evaluate != nullptr;
  return static_cast<const taws_preference_template*>(ref_.table)->evaluate != nullptr;
}

void ScoringPlugin::evaluate(std::span<const double> configs, std::size_t dim, std::size_t first, std::size_t count,
                             float* out, std::size_t stride) const {
  if (!primitives_) return evaluate_callback(configs, dim, first, count, out, stride);
  if (count == 0 || configs.empty()) return;
  if (first > functions_ || count > functions_ - first) {
    throw Error(context() + ": evaluate asked for functions " + std::to_string(first) + " .. " +
                std::to_string(first + count) + " of " + std::to_string(functions_));
  }
  if (dim < 2) {
    throw Error(context() + ": the declared primitives read coordinates x and y, the configurations have dimension " +
                std::to_string(dim));
  }
  const std::size_t n = configs.size() / dim;
  thread_local std::vector<double> xy;  // x | y of the block
  xy.resize(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    xy[i] = configs[i * dim];
    xy[n + i] = configs[i * dim + 1];
  }
  Stopwatch clock;
  primitives_->evaluate(xy.data(), xy.data() + n, n, first, count, out, stride);
  evaluate_ns_ += static_cast<std::uint64_t>(clock.seconds() * 1e9);
}

void ScoringPlugin::evaluate_callback(std::span<const double> configs, std::size_t dim, std::size_t first,
                                      std::size_t count, float* out, std::size_t stride) const {
  if (!has_evaluate_callback()) throw Error(context() + ": the template has no evaluate callback");
  if (count == 0 || configs.empty()) return;
  thread_local SoaBatch soa;
  soa.fill(configs, dim);
  const std::size_t n = soa.batch.count;
  // Poison the output so that values the plugin failed to write are caught.
  for (std::size_t j = 0; j < count; ++j)
    for (std::size_t i = 0; i < n; ++i) out[j * stride + i] = std::numeric_limits<float>::quiet_NaN();
  PluginError error;
  taws_evaluate_args args{};
  args.struct_size = sizeof args;
  args.instance = instance_;
  args.batch = &soa.batch;
  args.first = first;
  args.count = count;
  args.out = out;
  args.out_stride = stride;
  args.error = error.handle();
  taws_status status = TAWS_STATUS_ERROR;
  Stopwatch clock;
  {
    std::unique_lock lock(serial_, std::defer_lock);
    if (ref_.flags() & TAWS_FLAG_SERIAL) lock.lock();
    const auto who = [this] { return context(); };
    const PluginCallWatch watch(watchdog(), "evaluate", who);
    try {
      if (activity_)
        status = static_cast<const taws_activity_template*>(ref_.table)->evaluate(&args);
      else
        status = static_cast<const taws_preference_template*>(ref_.table)->evaluate(&args);
    } catch (...) {
      throw Error(context() + ": evaluate threw an exception across the C boundary");
    }
    watch.check();
  }
  evaluate_ns_ += static_cast<std::uint64_t>(clock.seconds() * 1e9);
  if (status != TAWS_STATUS_OK) {
    throw Error(context() + ": " + call_failure("evaluate", status, error.message()));
  }
  // One range per family and kind (plugin.h): activities and soft
  // preferences [0, 1], hard preferences exactly 0 or 1.
  for (std::size_t j = 0; j < count; ++j) {
    const bool hard = !activity_ && static_cast<const PreferencePlugin*>(this)->preferences()[first + j].hard;
    for (std::size_t i = 0; i < n; ++i) {
      const float v = out[j * stride + i];
      const bool ok = hard ? (v == 0.0f || v == 1.0f) : (v >= 0.0f && v <= 1.0f);
      if (!ok) {
        const std::string what =
            activity_ ? "activity '" + static_cast<const ActivityPlugin*>(this)->activities()[first + j].id + "'"
                      : std::string(hard ? "hard" : "soft") + " preference '" +
                            static_cast<const PreferencePlugin*>(this)->preferences()[first + j].id + "'";
        const std::string value = std::isnan(v) ? std::string("NaN (or no value)") : format_double(v);
        throw Error(context() + ": returned " + value + " for " + what + " at " + config_text(configs, dim, i) +
                    (hard ? ", expected 0 (forbidden) or 1 (allowed)" : ", expected a value in [0, 1]"));
      }
    }
  }
}

double ScoringPlugin::evaluate_seconds() const {
  return double(evaluate_ns_.load()) * 1e-9;
}

namespace {
void check_text(const char* s, const std::string& what, const std::string& context) {
  if (!s || !*s) throw Error(context + ": " + what + " is empty");
}

// destroy may not throw (plugin.h); when it does anyway the host notes it and
// goes on, as it is called from destructors.
template <class Context>
void destroy_quietly(void (*destroy)(void*), void* instance, const Context& context) noexcept {
  try {
    destroy(instance);
  } catch (...) {
    try {
      log_warning(context() + ": destroy threw an exception across the C boundary");
    } catch (...) {
    }
  }
}

// Calls a callback of an instance the constructor still owns. An exception
// escaping the plugin destroys the instance and becomes an Error naming the
// plugin and the callback.
template <class Context, class Call>
taws_status owned_call(const Context& context, const char* callback, void (*destroy)(void*), void* instance,
                       Call&& call) {
  try {
    return call();
  } catch (...) {
    destroy_quietly(destroy, instance, context);
    throw Error(context() + ": " + callback + " threw an exception across the C boundary");
  }
}

// Reads the entries a new instance declares (its activities or preferences):
// `count` and `info_at(i, info, error)` are its callbacks, `check` the
// family's own checks of one entry (throws Error), `take` keeps it. Every
// entry needs an id and a name, ids are unique; on any failure the instance
// is destroyed and the Error names the plugin, the callback or the entry.
template <class Info, class Context, class Count, class InfoAt, class Check, class Take>
void read_entries(const Context& context, const std::string& noun, const std::string& nouns, void (*destroy)(void*),
                  void* instance, Count&& count, InfoAt&& info_at, Check&& check, Take&& take) {
  PluginError error;
  std::uint64_t n = 0;
  if (const taws_status status =
          owned_call(context, (noun + "_count").c_str(), destroy, instance, [&] { return count(&n, error.handle()); });
      status != TAWS_STATUS_OK) {
    destroy_quietly(destroy, instance, context);
    throw Error(context() + ": " + call_failure(noun + "_count", status, error.message()));
  }
  std::set<std::string> ids;
  for (std::uint64_t i = 0; i < n; ++i) {
    Info info{};
    info.struct_size = sizeof info;
    if (const taws_status status = owned_call(context, (noun + "_info").c_str(), destroy, instance,
                                              [&] { return info_at(i, &info, error.handle()); });
        status != TAWS_STATUS_OK) {
      destroy_quietly(destroy, instance, context);
      throw Error(context() + ": " + call_failure(noun + "_info(" + std::to_string(i) + ")", status, error.message()));
    }
    try {
      check_text(info.id, noun + " " + std::to_string(i) + " id", context());
      check_text(info.name, noun + " " + std::to_string(i) + " name", context());
      check(info);
      if (!ids.insert(info.id).second)
        throw Error(context() + ": two " + nouns + " with id '" + std::string(info.id) + "'");
      take(info);
    } catch (...) {
      destroy_quietly(destroy, instance, context);
      throw;
    }
  }
}
}  // namespace

void ScoringPlugin::read_primitives(const PluginHost& host, taws_score_primitives_fn declare, void (*destroy)(void*),
                                    std::vector<std::string> ids, std::vector<bool> hard) {
  const auto ctx = [this] { return context(); };
  if (!declare) return;
  PluginError error;
  const taws_score_primitives* table = nullptr;
  const PluginCallWatch watch(watchdog(), "score_primitives", ctx);
  const taws_status status = owned_call(ctx, "score_primitives", destroy, instance_,
                                        [&] { return declare(instance_, &table, error.handle()); });
  try {
    watch.check();
    if (status != TAWS_STATUS_OK) {
      throw Error(context() + ": " + call_failure("score_primitives", status, error.message()));
    }
    if (table)
      primitives_ = std::make_unique<ScorePrimitives>(*table, ids, activity_, host, context(), std::move(hard));
  } catch (...) {
    destroy_quietly(destroy, instance_, ctx);
    instance_ = nullptr;
    throw;
  }
}

namespace {
constexpr std::uint64_t kMaxShapes = std::uint64_t(1) << 16;
constexpr std::uint32_t kMaxShapeVertices = std::uint32_t(1) << 16;
constexpr std::size_t kShapeV1 = offsetof(taws_shape, rgba) + sizeof(std::uint32_t);
constexpr std::size_t kShapesV1 = offsetof(taws_shapes, shapes) + sizeof(void*);

const char* shape_kind_name(std::uint32_t kind) {
  switch (kind) {
    case TAWS_SHAPE_POINT:
      return "point";
    case TAWS_SHAPE_SEGMENT:
      return "segment";
    case TAWS_SHAPE_POLYGON:
      return "polygon";
    case TAWS_SHAPE_DISC:
      return "disc";
    case TAWS_SHAPE_LABEL:
      return "label";
  }
  return nullptr;
}

// Copies and checks one table of shapes; `fail(message)` throws.
template <class Fail>
std::vector<PluginShape> read_shape_table(const taws_shapes& table, std::size_t functions, const Fail& fail) {
  if (table.struct_size < kShapesV1)
    fail("the table is truncated (struct_size " + std::to_string(table.struct_size) + ")");
  if (table.version == 0 || table.version > TAWS_SHAPES_VERSION) {
    fail("version " + std::to_string(table.version) + " is not supported (this taws reads version 1)");
  }
  if (table.shape_count > kMaxShapes) {
    fail(std::to_string(table.shape_count) + " shapes, at most " + std::to_string(kMaxShapes));
  }
  std::vector<PluginShape> out;
  if (table.shape_count == 0) return out;
  if (!table.shapes) fail("no shape list");
  const std::size_t stride = table.shapes[0].struct_size;
  if (stride < kShapeV1) fail("shape 0 is truncated (struct_size " + std::to_string(stride) + ")");
  for (std::uint64_t k = 0; k < table.shape_count; ++k) {
    const auto& s =
        *reinterpret_cast<const taws_shape*>(reinterpret_cast<const unsigned char*>(table.shapes) + k * stride);
    const char* name = shape_kind_name(s.kind);
    const std::string where = "shape " + std::to_string(k) + (name ? std::string(" (") + name + ")" : "");
    if (!name) fail(where + ": unknown kind " + std::to_string(s.kind));
    if (s.struct_size != stride) fail(where + ": struct_size differs from shape 0's");
    if (s.function != TAWS_SHAPE_NO_FUNCTION && s.function >= functions) {
      fail(where + ": function " + std::to_string(s.function) + ", the instance has " + std::to_string(functions));
    }
    PluginShape shape;
    shape.kind = static_cast<taws_shape_kind>(s.kind);
    shape.function = s.function == TAWS_SHAPE_NO_FUNCTION ? PluginShape::kNoFunction : s.function;
    shape.rgba = s.rgba;
    switch (s.kind) {
      case TAWS_SHAPE_SEGMENT:
        shape.points = {s.x0, s.y0, s.x1, s.y1};
        break;
      case TAWS_SHAPE_POLYGON:
        if (s.point_count < 3 || s.point_count > kMaxShapeVertices || !s.points) {
          fail(where + ": expected 3 to " + std::to_string(kMaxShapeVertices) + " vertices, got " +
               std::to_string(s.points ? s.point_count : 0));
        }
        shape.points.assign(s.points, s.points + 2 * std::size_t(s.point_count));
        break;
      case TAWS_SHAPE_DISC:
        if (!(std::isfinite(s.radius) && s.radius > 0))
          fail(where + ": radius must be > 0, got " + format_double(s.radius));
        shape.radius = s.radius;
        shape.points = {s.x0, s.y0};
        break;
      case TAWS_SHAPE_LABEL:
        if (!s.text || !*s.text) fail(where + ": a label needs text");
        shape.text = s.text;
        shape.points = {s.x0, s.y0};
        break;
      default:
        shape.points = {s.x0, s.y0};
        break;
    }
    for (double v : shape.points)
      if (!std::isfinite(v)) fail(where + ": coordinates must be finite, got " + format_double(v));
    out.push_back(std::move(shape));
  }
  return out;
}
}  // namespace

void ScoringPlugin::read_shapes(taws_shapes_fn declare, void (*destroy)(void*)) {
  if (!declare) return;
  const auto ctx = [this] { return context(); };
  PluginError error;
  const taws_shapes* table = nullptr;
  const PluginCallWatch watch(watchdog(), "shapes", ctx);
  const taws_status status =
      owned_call(ctx, "shapes", destroy, instance_, [&] { return declare(instance_, &table, error.handle()); });
  try {
    watch.check();
    if (status != TAWS_STATUS_OK) throw Error(context() + ": " + call_failure("shapes", status, error.message()));
    if (table) {
      shapes_ = read_shape_table(*table, functions_,
                                 [this](const std::string& m) { throw Error(context() + ": shapes: " + m); });
    }
  } catch (...) {
    destroy_quietly(destroy, instance_, ctx);
    instance_ = nullptr;
    throw;
  }
}

ActivityPlugin::ActivityPlugin(PluginTemplateRef ref, const std::string& instance_name, const Value& options,
                               const PluginHost& host, const std::string& where)
    : ScoringPlugin(
          ref, instance_name,
          PluginOptions::parse(ref.options(), ref.option_count(), options, ref.name(), where, host.base_dir())) {
  if (ref_.kind != PluginKind::activity) throw Error(context() + ": not an activity template");
  activity_ = true;
  create(host);
  const auto* t = static_cast<const taws_activity_template*>(ref_.table);
  read_entries<taws_activity_info>(
      [this] { return context(); }, "activity", "activities", t->destroy, instance_,
      [&](std::uint64_t* n, taws_error* e) { return t->activity_count(instance_, n, e); },
      [&](std::uint64_t i, taws_activity_info* info, taws_error* e) { return t->activity_info(instance_, i, info, e); },
      [&](const taws_activity_info& info) {
        if (!std::isfinite(info.duration) || info.duration < 0) {
          throw Error(context() + ": activity '" + std::string(info.id) + "' has duration " +
                      format_double(info.duration) + ", expected a finite number >= 0");
        }
      },
      [&](const taws_activity_info& info) {
        ActivityInstance a{info.id, info.name, info.duration, {}};
        if (TAWS_HAS_FIELD(&info, taws_activity_info, anchor) && info.anchor) {
          taws_map_info map{};
          map.struct_size = sizeof map;
          PluginHost::api()->map_info(host.handle(), &map);
          a.anchor.assign(info.anchor, info.anchor + map.dimension);
        }
        activities_.push_back(std::move(a));
      });
  functions_ = activities_.size();
  std::vector<std::string> ids;
  for (const ActivityInstance& a : activities_) ids.push_back(a.id);
  read_primitives(host, TAWS_HAS_FIELD(t, taws_activity_template, score_primitives) ? t->score_primitives : nullptr,
                  t->destroy, std::move(ids));
  read_shapes(TAWS_HAS_FIELD(t, taws_activity_template, shapes) ? t->shapes : nullptr, t->destroy);
  if (!primitives_ && !t->evaluate) {
    destroy_quietly(t->destroy, instance_, [this] { return context(); });
    instance_ = nullptr;
    throw Error(context() + ": the template has no evaluate and the instance declares no score primitives");
  }
}

ActivityPlugin::~ActivityPlugin() {
  if (instance_) {
    destroy_quietly(static_cast<const taws_activity_template*>(ref_.table)->destroy, instance_,
                    [this] { return context(); });
  }
}

PreferencePlugin::PreferencePlugin(PluginTemplateRef ref, const std::string& instance_name, const Value& options,
                                   const PluginHost& host, const std::string& where)
    : ScoringPlugin(
          ref, instance_name,
          PluginOptions::parse(ref.options(), ref.option_count(), options, ref.name(), where, host.base_dir())) {
  if (ref_.kind != PluginKind::preference) throw Error(context() + ": not a preference template");
  activity_ = false;
  create(host);
  const auto* t = static_cast<const taws_preference_template*>(ref_.table);
  read_entries<taws_preference_info>(
      [this] { return context(); }, "preference", "preferences", t->destroy, instance_,
      [&](std::uint64_t* n, taws_error* e) { return t->preference_count(instance_, n, e); },
      [&](std::uint64_t i, taws_preference_info* info, taws_error* e) {
        return t->preference_info(instance_, i, info, e);
      },
      [&](const taws_preference_info& info) {
        if (info.kind != TAWS_PREFERENCE_HARD && info.kind != TAWS_PREFERENCE_SOFT) {
          throw Error(context() + ": preference '" + std::string(info.id) + "' is neither hard nor soft");
        }
      },
      [&](const taws_preference_info& info) {
        preferences_.push_back({info.id, info.name, info.kind == TAWS_PREFERENCE_HARD});
      });
  functions_ = preferences_.size();
  std::vector<std::string> ids;
  std::vector<bool> hard;
  for (const PreferenceInstance& f : preferences_) {
    ids.push_back(f.id);
    hard.push_back(f.hard);
  }
  read_primitives(host, TAWS_HAS_FIELD(t, taws_preference_template, score_primitives) ? t->score_primitives : nullptr,
                  t->destroy, std::move(ids), std::move(hard));
  read_shapes(TAWS_HAS_FIELD(t, taws_preference_template, shapes) ? t->shapes : nullptr, t->destroy);
  if (!primitives_ && !t->evaluate) {
    destroy_quietly(t->destroy, instance_, [this] { return context(); });
    instance_ = nullptr;
    throw Error(context() + ": the template has no evaluate and the instance declares no score primitives");
  }
}

PreferencePlugin::~PreferencePlugin() {
  if (instance_) {
    destroy_quietly(static_cast<const taws_preference_template*>(ref_.table)->destroy, instance_,
                    [this] { return context(); });
  }
}

// ----------------------------------------------------------- collision plugin

namespace {
constexpr std::size_t kCollisionGrain = 256;  // configurations per parallel task
}

PluginCollisionChecker::PluginCollisionChecker(PluginTemplateRef ref, const std::string& instance_name,
                                               const Value& options, const std::filesystem::path& base_dir,
                                               const std::string& where, PluginCallPolicy policy)
    : ref_(std::move(ref)),
      instance_name_(instance_name),
      options_(PluginOptions::parse(ref_.options(), ref_.option_count(), options, ref_.name(), where, base_dir)),
      host_(std::make_unique<PluginHost>(static_cast<const CollisionChecker*>(nullptr), base_dir, std::move(policy))) {
  if (ref_.kind != PluginKind::collision) throw Error(context() + ": not a collision back end");
  const auto* t = static_cast<const taws_collision_backend*>(ref_.table);
  PluginError error;
  taws_create_args args{};
  args.struct_size = sizeof args;
  args.api = PluginHost::api();
  args.host = host_->handle();
  args.options = options_.handle();
  args.instance_name = instance_name_.c_str();
  args.error = error.handle();
  taws_status status = TAWS_STATUS_ERROR;
  {
    const auto who = [this] { return context(); };
    const PluginCallWatch watch(host_->watchdog(), "create", who);
    try {
      status = t->create(&args, &instance_);
    } catch (...) {
      throw Error(context() + ": create threw an exception across the C boundary");
    }
    watch.check();
  }
  if (status != TAWS_STATUS_OK) {
    instance_ = nullptr;
    throw Error(context() + ": " + (error.message().empty() ? call_failure("create", status, "") : error.message()));
  }
  if (!instance_) throw Error(context() + ": create returned TAWS_STATUS_OK but no instance");
  taws_space_info info{};
  info.struct_size = sizeof info;
  const auto ctx = [this] { return context(); };
  const taws_status space_status = owned_call(ctx, "space_info", t->destroy, instance_,
                                              [&] { return t->space_info(instance_, &info, error.handle()); });
  const bool status_ok = space_status == TAWS_STATUS_OK;
  if (!status_ok || info.dimension == 0 || !info.lower || !info.upper) {
    destroy_quietly(t->destroy, instance_, ctx);
    throw Error(context() + ": " +
                (status_ok ? std::string("space_info failed: no dimension or no bounds")
                           : call_failure("space_info", space_status, error.message())));
  }
  bounds_.lower.assign(info.lower, info.lower + info.dimension);
  bounds_.upper.assign(info.upper, info.upper + info.dimension);
  for (std::size_t d = 0; d < info.dimension; ++d) {
    if (!std::isfinite(bounds_.lower[d]) || !std::isfinite(bounds_.upper[d]) || bounds_.lower[d] > bounds_.upper[d]) {
      destroy_quietly(t->destroy, instance_, ctx);
      throw Error(context() + ": space_info gave invalid bounds on axis " + std::to_string(d));
    }
  }
}

PluginCollisionChecker::~PluginCollisionChecker() {
  if (instance_) {
    destroy_quietly(static_cast<const taws_collision_backend*>(ref_.table)->destroy, instance_,
                    [this] { return context(); });
  }
}

std::string PluginCollisionChecker::context() const {
  return "collision plugin '" + ref_.name() + "' (instance '" + instance_name_ + "', " + ref_.library->path().string() +
         ")";
}

std::string PluginCollisionChecker::describe() const {
  return ref_.name() + " (" + std::to_string(dimension()) + "-D, " + ref_.library->path().filename().string() + ")";
}

template <class Prepare>
void PluginCollisionChecker::run_validity(const char* callback, std::span<std::uint8_t> valid,
                                          Prepare&& prepare) const {
  const std::size_t n = valid.size();
  const auto run = [&](std::size_t b, std::size_t e) {
    PluginError error;
    const auto invoke = prepare(b, e, error.handle());
    std::fill(valid.begin() + std::ptrdiff_t(b), valid.begin() + std::ptrdiff_t(e), std::uint8_t(2));
    taws_status status;
    {
      std::unique_lock lock(serial_, std::defer_lock);
      if (ref_.flags() & TAWS_FLAG_SERIAL) lock.lock();
      const auto who = [this] { return context(); };
      const PluginCallWatch watch(host_->watchdog(), callback, who);
      try {
        status = invoke();
      } catch (...) {
        throw Error(context() + ": " + callback + " threw an exception across the C boundary");
      }
      watch.check();
    }
    if (status != TAWS_STATUS_OK) throw Error(context() + ": " + call_failure(callback, status, error.message()));
    for (std::size_t i = b; i < e; ++i)
      if (valid[i] > 1) throw Error(context() + ": " + callback + " returned a value other than 0 or 1");
  };
  if (n <= kCollisionGrain || (ref_.flags() & TAWS_FLAG_SERIAL)) return run(0, n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kCollisionGrain),
                    [&](const tbb::blocked_range<std::size_t>& r) { run(r.begin(), r.end()); });
}

void PluginCollisionChecker::check_points(std::span<const double> configs, std::span<std::uint8_t> valid) const {
  const std::size_t dim = dimension(), n = valid.size();
  if (configs.size() != n * dim) throw Error(context() + ": check_points: batch has the wrong size");
  const auto* t = static_cast<const taws_collision_backend*>(ref_.table);
  run_validity("check_points", valid, [&](std::size_t b, std::size_t e, taws_error* error) {
    thread_local SoaBatch soa;
    soa.fill(configs.subspan(b * dim, (e - b) * dim), dim);
    taws_validity_args args{};
    args.struct_size = sizeof args;
    args.instance = instance_;
    args.configs = &soa.batch;
    args.valid = valid.data() + b;
    args.error = error;
    return [t, args] { return t->check_points(&args); };
  });
}

void PluginCollisionChecker::check_motions(std::span<const double> from, std::span<const double> to,
                                           std::span<std::uint8_t> valid) const {
  const std::size_t dim = dimension(), n = valid.size();
  if (from.size() != n * dim || to.size() != n * dim)
    throw Error(context() + ": check_motions: batch has the wrong size");
  const auto* t = static_cast<const taws_collision_backend*>(ref_.table);
  run_validity("check_motions", valid, [&](std::size_t b, std::size_t e, taws_error* error) {
    thread_local SoaBatch sa, sb;
    sa.fill(from.subspan(b * dim, (e - b) * dim), dim);
    sb.fill(to.subspan(b * dim, (e - b) * dim), dim);
    taws_motion_args args{};
    args.struct_size = sizeof args;
    args.instance = instance_;
    args.from = &sa.batch;
    args.to = &sb.batch;
    args.valid = valid.data() + b;
    args.error = error;
    return [t, args] { return t->check_motions(&args); };
  });
}

void PluginCollisionChecker::call_distances(const taws_batch& from, const taws_batch& to, double* out) const {
  const auto* t = static_cast<const taws_collision_backend*>(ref_.table);
  PluginError error;
  taws_status status = TAWS_STATUS_ERROR;
  {
    std::unique_lock lock(serial_, std::defer_lock);
    if (ref_.flags() & TAWS_FLAG_SERIAL) lock.lock();
    const auto who = [this] { return context(); };
    const PluginCallWatch watch(host_->watchdog(), "distances", who);
    try {
      status = t->distances(instance_, &from, &to, out, error.handle());
    } catch (...) {
      throw Error(context() + ": distances threw an exception across the C boundary");
    }
    watch.check();
  }
  if (status != TAWS_STATUS_OK) throw Error(context() + ": " + call_failure("distances", status, error.message()));
  for (std::uint64_t i = 0; i < from.count; ++i) {
    if (!std::isfinite(out[i]) || out[i] < 0) throw Error(context() + ": distances returned " + format_double(out[i]));
  }
}

double PluginCollisionChecker::distance(const double* a, const double* b) const {
  const auto* t = static_cast<const taws_collision_backend*>(ref_.table);
  if (!t->distances) return euclidean_distance(a, b, dimension());
  const std::size_t dim = dimension();
  std::vector<const double*> pa(dim), pb(dim);
  for (std::size_t d = 0; d < dim; ++d) {
    pa[d] = a + d;  // a single configuration: axis d has one element
    pb[d] = b + d;
  }
  const taws_batch ba{sizeof(taws_batch), static_cast<std::uint32_t>(dim), 1, pa.data()};
  const taws_batch bb{sizeof(taws_batch), static_cast<std::uint32_t>(dim), 1, pb.data()};
  double out = 0.0;
  call_distances(ba, bb, &out);
  return out;
}

void PluginCollisionChecker::motion_costs(std::span<const double> from, std::span<const double> to,
                                          std::span<const std::uint8_t> valid, std::span<float> cost) const {
  const auto* t = static_cast<const taws_collision_backend*>(ref_.table);
  if (!t->distances) return CollisionChecker::motion_costs(from, to, valid, cost);
  const std::size_t dim = dimension(), n = valid.size();
  if (from.size() != n * dim || to.size() != n * dim || cost.size() < n) {
    throw Error(context() + ": motion_costs: batch has the wrong size");
  }
  // The valid motions, struct-of-arrays, in one call: the batch is the caller's block.
  thread_local std::vector<std::size_t> index;
  thread_local std::vector<double> soa, out;
  index.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (valid[i]) index.push_back(i);
  const std::size_t m = index.size();
  if (m == 0) return;
  soa.resize(2 * m * dim);
  out.assign(m, 0.0);
  std::vector<const double*> fa(dim), ta(dim);
  for (std::size_t d = 0; d < dim; ++d) {
    double* f = soa.data() + d * m;
    double* g = soa.data() + (dim + d) * m;
    for (std::size_t k = 0; k < m; ++k) {
      f[k] = from[index[k] * dim + d];
      g[k] = to[index[k] * dim + d];
    }
    fa[d] = f;
    ta[d] = g;
  }
  const taws_batch bf{sizeof(taws_batch), static_cast<std::uint32_t>(dim), m, fa.data()};
  const taws_batch bt{sizeof(taws_batch), static_cast<std::uint32_t>(dim), m, ta.data()};
  call_distances(bf, bt, out.data());
  for (std::size_t k = 0; k < m; ++k) cost[index[k]] = static_cast<float>(out[k]);
}

}  // namespace taws
