/* nanosleep is POSIX, not C99. */
#define _POSIX_C_SOURCE 200809L

/*
 * shapes — a third-party-style test plugin in plain C against <taws/plugin.h>
 * alone, for tests/plugins/PrimitivesTest.cpp.
 *
 * `shape_preferences` and `shape_activities` have no evaluate at all: every
 * function is one record of the option `shapes`, declared as host-evaluated
 * primitives (a region, an optional clipping disc, a profile, an optional line
 * of sight to the record's centre: where it is blocked, activities are 0 and
 * preferences 1), so the host's batched evaluation is the
 * only way they are ever scored. The option `fault` makes the declaration
 * malformed in one of several ways, to test that the host refuses it.
 *
 * `metric_box` and `metric_box_serial` (TAWS_FLAG_SERIAL) are collision back
 * ends on [0, 10]^2, everything valid, with a distances callback of their own
 * metric |dx| + 2 |dy|; it can sleep (the watchdog) or fail naming the size
 * of the batch it was called with (batching).
 */
#include <taws/plugin.h>

#include <errno.h>
#include <math.h> /* NAN */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define SH_SHAPES "shapes"
#define SH_MAX_COORDINATE 1e6
#define SH_MAX_LENGTH 1e4
#define SH_MAX_RECORDS 1e6
#define SH_SPACE 10.0

static const taws_field_decl shape_fields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, NULL, 0, 0, "the function's id"},
    {sizeof(taws_field_decl), "kind", TAWS_OPTION_STRING, "soft", 0, 0, "preferences: hard or soft"},
    {sizeof(taws_field_decl), "shape", TAWS_OPTION_STRING, "disc", 0, 0, "disc, annulus, sector, polygon or none"},
    {sizeof(taws_field_decl), "x", TAWS_OPTION_REAL, "0", -SH_MAX_COORDINATE, SH_MAX_COORDINATE, "centre x, metres"},
    {sizeof(taws_field_decl), "y", TAWS_OPTION_REAL, "0", -SH_MAX_COORDINATE, SH_MAX_COORDINATE, "centre y, metres"},
    {sizeof(taws_field_decl), "radius", TAWS_OPTION_REAL, "1", 0, SH_MAX_LENGTH, "disc radius, metres"},
    {sizeof(taws_field_decl), "inner", TAWS_OPTION_REAL, "0", -SH_MAX_LENGTH, SH_MAX_LENGTH,
     "annulus / sector inner radius, metres"},
    {sizeof(taws_field_decl), "outer", TAWS_OPTION_REAL, "1", 0, SH_MAX_LENGTH,
     "annulus / sector outer radius, metres"},
    {sizeof(taws_field_decl), "angle", TAWS_OPTION_REAL, "0", -7, 7, "sector bearing, radians"},
    {sizeof(taws_field_decl), "arclen", TAWS_OPTION_REAL, "1", 0, 7, "sector width, radians"},
    {sizeof(taws_field_decl), "points", TAWS_OPTION_REAL_LIST, "[]", 0, SH_MAX_RECORDS,
     "polygon vertices x0, y0, x1, y1, ..."},
    {sizeof(taws_field_decl), "open", TAWS_OPTION_BOOL, "false", 0, 0, "round regions without their boundary"},
    {sizeof(taws_field_decl), "clip_radius", TAWS_OPTION_REAL, "0", 0, SH_MAX_LENGTH,
     "> 0: the region is intersected with this disc"},
    {sizeof(taws_field_decl), "clip_x", TAWS_OPTION_REAL, "0", -SH_MAX_COORDINATE, SH_MAX_COORDINATE,
     "centre x of the clipping disc"},
    {sizeof(taws_field_decl), "clip_y", TAWS_OPTION_REAL, "0", -SH_MAX_COORDINATE, SH_MAX_COORDINATE,
     "centre y of the clipping disc"},
    {sizeof(taws_field_decl), "profile", TAWS_OPTION_STRING, "values", 0, 0,
     "values, epsilon, gaussian, normal_dip, smooth or default (none given)"},
    {sizeof(taws_field_decl), "inside", TAWS_OPTION_REAL, "1", 0, 1, "values: the value inside"},
    {sizeof(taws_field_decl), "outside", TAWS_OPTION_REAL, "0", 0, 1,
     "values, gaussian, normal_dip: the value outside"},
    {sizeof(taws_field_decl), "epsilon", TAWS_OPTION_REAL, "0.1", 0, 1, "epsilon and smooth: the dip"},
    {sizeof(taws_field_decl), "mean", TAWS_OPTION_REAL, "1", -SH_MAX_LENGTH, SH_MAX_LENGTH,
     "gaussian, normal_dip: the mean distance"},
    {sizeof(taws_field_decl), "std_dev", TAWS_OPTION_REAL, "0.3", 0, SH_MAX_LENGTH,
     "gaussian, normal_dip, smooth: the spread (> 0)"},
    {sizeof(taws_field_decl), "sight", TAWS_OPTION_BOOL, "false", 0, 0,
     "require a clear line of sight to (x, y), its cell exempt"},
};

#define SH_FAULTS \
  "none|nan_radius|empty_polygon|unknown_kind|wrong_version|function_count|two_profiles|declare_fails|value_above_one"

static const taws_option_decl options[] = {
    {sizeof(taws_option_decl), SH_SHAPES, TAWS_OPTION_RECORDS, NULL, 0, SH_MAX_RECORDS, NULL, "one function per record",
     shape_fields, sizeof shape_fields / sizeof shape_fields[0], "shapes"},
    {sizeof(taws_option_decl), "fault", TAWS_OPTION_STRING, "none", 0, 0, SH_FAULTS,
     "a way to make the declaration malformed (tests)", NULL, 0, NULL},
};

/* At most: a region, a clipping disc, a profile, a line of sight. */
#define SH_PRIMITIVES 4

typedef struct Shapes {
  const taws_host_api* api;
  int activities;
  uint64_t count;
  const char** ids;
  uint32_t* kinds;            /* taws_preference_kind */
  taws_primitive* primitives; /* SH_PRIMITIVES per function */
  taws_score_function* functions;
  taws_score_primitives table;
  int fails; /* score_primitives fails */
} Shapes;

static void destroy(void* instance) {
  Shapes* s = (Shapes*)instance;
  if (!s) return;
  free(s->ids);
  free(s->kinds);
  free(s->primitives);
  free(s->functions);
  free(s);
}

static int is(const char* a, const char* b) {
  return a && strcmp(a, b) == 0;
}

/* Reads record i into its primitives; 0 on a host failure. */
static int read_shape(const taws_create_args* a, Shapes* s, uint64_t i) {
  const taws_host_api* api = a->api;
  const taws_options* o = a->options;
  const char *shape = NULL, *profile = NULL, *kind = NULL;
  double x = 0, y = 0, radius = 0, inner = 0, outer = 0, angle = 0, arclen = 0, clip_r = 0, clip_x = 0, clip_y = 0;
  double inside = 0, outside = 0, epsilon = 0, mean = 0, std_dev = 0;
  int32_t open = 0, sight = 0;
  const double* points = NULL;
  uint64_t point_numbers = 0;
  int ok = api->record_string(o, SH_SHAPES, i, "name", &s->ids[i]) == TAWS_STATUS_OK &&
           api->record_string(o, SH_SHAPES, i, "kind", &kind) == TAWS_STATUS_OK &&
           api->record_string(o, SH_SHAPES, i, "shape", &shape) == TAWS_STATUS_OK &&
           api->record_string(o, SH_SHAPES, i, "profile", &profile) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "x", &x) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "y", &y) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "radius", &radius) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "inner", &inner) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "outer", &outer) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "angle", &angle) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "arclen", &arclen) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "clip_radius", &clip_r) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "clip_x", &clip_x) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "clip_y", &clip_y) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "inside", &inside) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "outside", &outside) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "epsilon", &epsilon) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "mean", &mean) == TAWS_STATUS_OK &&
           api->record_real(o, SH_SHAPES, i, "std_dev", &std_dev) == TAWS_STATUS_OK &&
           api->record_bool(o, SH_SHAPES, i, "open", &open) == TAWS_STATUS_OK &&
           api->record_bool(o, SH_SHAPES, i, "sight", &sight) == TAWS_STATUS_OK &&
           api->record_real_list(o, SH_SHAPES, i, "points", &points, &point_numbers) == TAWS_STATUS_OK;
  if (!ok) return 0;
  s->kinds[i] = is(kind, "hard") ? TAWS_PREFERENCE_HARD : TAWS_PREFERENCE_SOFT;

  taws_primitive* p = s->primitives + i * SH_PRIMITIVES;
  uint32_t n = 0;
  const uint32_t flags = open ? TAWS_PRIMITIVE_OPEN : 0u;
  if (!is(shape, "none")) {
    taws_primitive r = {.struct_size = sizeof(taws_primitive)};
    r.flags = flags;
    r.x = x;
    r.y = y;
    if (is(shape, "disc")) {
      r.kind = TAWS_PRIMITIVE_DISC;
      r.radius = radius;
    } else if (is(shape, "annulus") || is(shape, "sector")) {
      r.kind = is(shape, "annulus") ? TAWS_PRIMITIVE_ANNULUS : TAWS_PRIMITIVE_SECTOR;
      r.inner = inner;
      r.outer = outer;
      r.angle = angle;
      r.arclen = arclen;
    } else {
      r.kind = TAWS_PRIMITIVE_POLYGON;
      r.flags = 0;
      r.points = points;
      r.point_count = (uint32_t)(point_numbers / 2);
    }
    p[n++] = r;
  }
  if (clip_r > 0) {
    taws_primitive c = {.struct_size = sizeof(taws_primitive), .kind = TAWS_PRIMITIVE_DISC};
    c.x = clip_x;
    c.y = clip_y;
    c.radius = clip_r;
    p[n++] = c;
  }
  if (!is(profile, "default")) {
    taws_primitive f = {.struct_size = sizeof(taws_primitive)};
    f.x = x;
    f.y = y;
    f.inside = (float)inside;
    f.outside = (float)outside;
    f.epsilon = epsilon;
    f.mean = mean;
    f.std_dev = std_dev;
    f.kind = is(profile, "epsilon")      ? TAWS_PRIMITIVE_EPSILON
             : is(profile, "gaussian")   ? TAWS_PRIMITIVE_GAUSSIAN
             : is(profile, "normal_dip") ? TAWS_PRIMITIVE_NORMAL_DIP
             : is(profile, "smooth")     ? TAWS_PRIMITIVE_SMOOTH
                                         : TAWS_PRIMITIVE_VALUES;
    p[n++] = f;
  }
  if (sight) {
    taws_primitive g = {.struct_size = sizeof(taws_primitive),
                        .kind = TAWS_PRIMITIVE_LINE_OF_SIGHT,
                        .flags = TAWS_PRIMITIVE_EXEMPT_TARGET_CELL};
    g.x = x;
    g.y = y;
    g.outside = s->activities ? 0.0f : 1.0f; /* not seen: not enabled / no cost */
    p[n++] = g;
  }
  s->functions[i].struct_size = sizeof(taws_score_function);
  s->functions[i].primitive_count = n;
  s->functions[i].primitives = p;
  return 1;
}

/* One of the malformed declarations of the option `fault`. */
static void break_declaration(Shapes* s, const char* fault) {
  taws_primitive* first = s->count ? s->primitives : NULL;
  if (is(fault, "wrong_version")) s->table.version = TAWS_SCORE_PRIMITIVES_VERSION + 1;
  if (is(fault, "function_count")) s->table.function_count = s->count + 1;
  if (is(fault, "declare_fails")) s->fails = 1;
  if (!first) return;
  if (is(fault, "nan_radius")) {
    first->kind = TAWS_PRIMITIVE_DISC;
    first->radius = NAN;
  }
  if (is(fault, "empty_polygon")) {
    first->kind = TAWS_PRIMITIVE_POLYGON;
    first->flags = 0;
    first->points = NULL;
    first->point_count = 0;
  }
  if (is(fault, "unknown_kind")) first->kind = 99;
  if (is(fault, "value_above_one")) {
    for (uint32_t k = 0; k < s->functions[0].primitive_count; ++k)
      if (first[k].kind == TAWS_PRIMITIVE_VALUES) first[k].inside = 1.5f;
  }
  if (is(fault, "two_profiles")) {
    taws_primitive v = {.struct_size = sizeof(taws_primitive), .kind = TAWS_PRIMITIVE_VALUES};
    v.inside = 1.0f;
    first[0] = v;
    first[1] = v;
    s->functions[0].primitive_count = 2;
  }
}

static taws_status create(const taws_create_args* a, void** instance, int activities) {
  const taws_host_api* api = a->api;
  uint64_t count = 0;
  const char* fault = NULL;
  *instance = NULL;
  if (api->record_count(a->options, SH_SHAPES, &count) != TAWS_STATUS_OK ||
      api->option_string(a->options, "fault", &fault) != TAWS_STATUS_OK) {
    api->set_error(a->error, "the host could not read the options");
    return TAWS_STATUS_ERROR;
  }
  Shapes* s = (Shapes*)calloc(1, sizeof(Shapes));
  if (!s) return TAWS_STATUS_OUT_OF_MEMORY;
  s->api = api;
  s->activities = activities;
  s->count = count;
  s->ids = (const char**)calloc(count ? count : 1, sizeof(const char*));
  s->kinds = (uint32_t*)calloc(count ? count : 1, sizeof(uint32_t));
  s->primitives = (taws_primitive*)calloc(count ? count * SH_PRIMITIVES : 1, sizeof(taws_primitive));
  s->functions = (taws_score_function*)calloc(count ? count : 1, sizeof(taws_score_function));
  if (!s->ids || !s->kinds || !s->primitives || !s->functions) {
    destroy(s);
    return TAWS_STATUS_OUT_OF_MEMORY;
  }
  for (uint64_t i = 0; i < count; ++i) {
    if (!read_shape(a, s, i)) {
      api->set_error(a->error, "option 'shapes': record %llu: the host could not read its fields",
                     (unsigned long long)i);
      destroy(s);
      return TAWS_STATUS_ERROR;
    }
  }
  s->table.struct_size = sizeof(taws_score_primitives);
  s->table.version = TAWS_SCORE_PRIMITIVES_VERSION;
  s->table.function_count = count;
  s->table.functions = s->functions;
  break_declaration(s, fault);
  *instance = s;
  return TAWS_STATUS_OK;
}

static taws_status create_preferences(const taws_create_args* a, void** instance) {
  return create(a, instance, 0);
}
static taws_status create_activities(const taws_create_args* a, void** instance) {
  return create(a, instance, 1);
}

static taws_status function_count(void* instance, uint64_t* count, taws_error* error) {
  (void)error;
  *count = ((const Shapes*)instance)->count;
  return TAWS_STATUS_OK;
}

static taws_status preference_info(void* instance, uint64_t i, taws_preference_info* out, taws_error* error) {
  const Shapes* s = (const Shapes*)instance;
  (void)error;
  out->id = s->ids[i];
  out->name = s->ids[i];
  out->kind = s->kinds[i];
  return TAWS_STATUS_OK;
}

static taws_status activity_info(void* instance, uint64_t i, taws_activity_info* out, taws_error* error) {
  const Shapes* s = (const Shapes*)instance;
  (void)error;
  out->id = s->ids[i];
  out->name = s->ids[i];
  out->duration = 1.0;
  out->anchor = NULL;
  return TAWS_STATUS_OK;
}

static taws_status score_primitives(void* instance, const taws_score_primitives** out, taws_error* error) {
  const Shapes* s = (const Shapes*)instance;
  if (s->fails) {
    s->api->set_error(error, "the declaration is not ready (as asked)");
    return TAWS_STATUS_ERROR;
  }
  *out = &s->table;
  return TAWS_STATUS_OK;
}

static const taws_preference_template shape_preferences = {
    sizeof(taws_preference_template),
    "shape_preferences",
    "one preference per record, declared as host-evaluated primitives (no evaluate)",
    options,
    sizeof options / sizeof options[0],
    0,
    create_preferences,
    destroy,
    function_count,
    preference_info,
    NULL,
    score_primitives};

static const taws_activity_template shape_activities = {
    sizeof(taws_activity_template),
    "shape_activities",
    "one activity per record, declared as host-evaluated primitives (no evaluate)",
    options,
    sizeof options / sizeof options[0],
    0,
    create_activities,
    destroy,
    function_count,
    activity_info,
    NULL,
    score_primitives};

/* ------------------------------------------------------ the metric box -- */

static const taws_option_decl box_options[] = {
    {sizeof(taws_option_decl), "sleep_seconds", TAWS_OPTION_REAL, "0", 0, 3600, NULL,
     "how long each distances call sleeps (watchdog tests)", NULL, 0, NULL},
    {sizeof(taws_option_decl), "report_batch", TAWS_OPTION_BOOL, "false", 0, 0, NULL,
     "distances fails, naming the number of motions it was asked for", NULL, 0, NULL},
};

typedef struct Box {
  const taws_host_api* api;
  double sleep_seconds;
  int32_t report_batch;
  double lower[2], upper[2];
} Box;

static taws_status box_create(const taws_create_args* a, void** instance) {
  Box* b = (Box*)calloc(1, sizeof(Box));
  *instance = NULL;
  if (!b) return TAWS_STATUS_OUT_OF_MEMORY;
  b->api = a->api;
  if (a->api->option_real(a->options, "sleep_seconds", &b->sleep_seconds) != TAWS_STATUS_OK ||
      a->api->option_bool(a->options, "report_batch", &b->report_batch) != TAWS_STATUS_OK) {
    free(b);
    return TAWS_STATUS_ERROR;
  }
  b->upper[0] = b->upper[1] = SH_SPACE;
  *instance = b;
  return TAWS_STATUS_OK;
}

static void box_destroy(void* instance) {
  free(instance);
}

static taws_status box_space(void* instance, taws_space_info* out, taws_error* error) {
  const Box* b = (const Box*)instance;
  (void)error;
  out->dimension = 2;
  out->lower = b->lower;
  out->upper = b->upper;
  return TAWS_STATUS_OK;
}

static taws_status box_points(const taws_validity_args* a) {
  memset(a->valid, 1, a->configs->count);
  return TAWS_STATUS_OK;
}

static taws_status box_motions(const taws_motion_args* a) {
  memset(a->valid, 1, a->from->count);
  return TAWS_STATUS_OK;
}

static taws_status box_distances(void* instance, const taws_batch* from, const taws_batch* to, double* out,
                                 taws_error* error) {
  const Box* b = (const Box*)instance;
  if (b->sleep_seconds > 0) {
    struct timespec left;
    left.tv_sec = (time_t)b->sleep_seconds;
    left.tv_nsec = (long)((b->sleep_seconds - (double)left.tv_sec) * 1e9);
    while (nanosleep(&left, &left) != 0 && errno == EINTR) {
    }
  }
  if (b->report_batch) {
    b->api->set_error(error, "called with %llu motions", (unsigned long long)from->count);
    return TAWS_STATUS_ERROR;
  }
  for (uint64_t i = 0; i < from->count; ++i) {
    const double dx = to->axes[0][i] - from->axes[0][i], dy = to->axes[1][i] - from->axes[1][i];
    out[i] = (dx < 0 ? -dx : dx) + 2.0 * (dy < 0 ? -dy : dy);
  }
  return TAWS_STATUS_OK;
}

static const taws_collision_backend metric_box = {sizeof(taws_collision_backend),
                                                  "metric_box",
                                                  "[0, 10]^2, all valid, distance |dx| + 2 |dy|",
                                                  box_options,
                                                  sizeof box_options / sizeof box_options[0],
                                                  0,
                                                  box_create,
                                                  box_destroy,
                                                  box_space,
                                                  box_points,
                                                  box_motions,
                                                  box_distances};
static const taws_collision_backend metric_box_serial = {sizeof(taws_collision_backend),
                                                         "metric_box_serial",
                                                         "metric_box, evaluated one call at a time",
                                                         box_options,
                                                         sizeof box_options / sizeof box_options[0],
                                                         TAWS_FLAG_SERIAL,
                                                         box_create,
                                                         box_destroy,
                                                         box_space,
                                                         box_points,
                                                         box_motions,
                                                         box_distances};

static const taws_activity_template* const activities[] = {&shape_activities};
static const taws_preference_template* const preferences[] = {&shape_preferences};
static const taws_collision_backend* const backends[] = {&metric_box, &metric_box_serial};

static const taws_plugin_library library = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    "taws-test-shapes",
    "1.0.0",
    "host-evaluated primitives without evaluate, and a back end with its own metric (tests)",
    activities,
    1,
    preferences,
    1,
    backends,
    2};

TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** out) {
  if (!query || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  *out = NULL;
  if (query->host_abi_version != TAWS_ABI_VERSION) return TAWS_STATUS_ABI_MISMATCH;
  *out = &library;
  return TAWS_STATUS_OK;
}
