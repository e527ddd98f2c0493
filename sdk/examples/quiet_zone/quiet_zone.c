/*
 * quiet_zone — an example third-party taws plugin, in plain C99 against
 * <taws/plugin.h> alone.
 *
 * The preference template `quiet_zone` makes one soft preference per circle:
 * f = 1 - epsilon inside the circle (stopping there costs epsilon per second),
 * 1 elsewhere. Circles are records {name, x, y, radius}, given inline or read
 * from a YAML file:
 *
 *   preferences:
 *     - plugin: quiet_zone
 *       library: /path/to/quiet_zone.so      # or put its folder on TAWS_PLUGIN_PATH
 *       options:
 *         epsilon: 0.3
 *         zones: [{name: nursery, x: 2.0, y: 3.5, radius: 1.2}]
 *
 * With `heard_from: [x, y]` a zone costs only where that point (a listener)
 * is in line of sight: evaluate asks the host with one broadcast
 * segments_clear query per batch (TAWS_SEGMENT_BROADCAST_TO: every
 * configuration against the one listener), through the host handle kept from
 * create(), which stays valid until destroy() and may be queried from
 * concurrent evaluate calls (plugin.h, "Lifetimes and threads").
 *
 * It also declares each circle as host-evaluated primitives (plugin.h: an open
 * disc, the epsilon profile and, with a listener, a line-of-sight gate), so
 * that the host scores them itself, in batches and on the GPU too; its
 * evaluate computes the same values. And it hands the host its circles, their
 * names and the listener as drawable shapes (plugin.h: TAWS_SHAPES_VERSION),
 * which `taws plan --svg` draws. Built
 * against a plugin.h older than the capability (no
 * TAWS_SCORE_PRIMITIVES_VERSION), it compiles without the declaration and
 * the host calls evaluate. The template is written with designated
 * initializers, so that entries appended to it in later headers stay zero.
 *
 * Build it out of tree (see CMakeLists.txt next to this file):
 *   cmake -S . -B build -DCMAKE_PREFIX_PATH=<taws prefix> && cmake --build build
 *   taws plugins describe build/quiet_zone.so
 */
#include <taws/plugin.h>

#include <stdlib.h>
#include <string.h>

#define QZ_TEMPLATE "quiet_zone"
#define QZ_ZONES "zones"
#define QZ_EPSILON "epsilon"
#define QZ_HEARD_FROM "heard_from"
#define QZ_MAX_COORDINATE 1e6 /* metres */
#define QZ_MAX_RADIUS 1e4     /* metres */
#define QZ_MAX_ZONES 1e5

/* The host API entries this plugin calls: everything up to map_info. */
#define QZ_API_NEEDED (offsetof(taws_host_api, map_info) + sizeof(void*))

static const taws_field_decl zone_fields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, NULL, 0, 0, "the zone; the preference's id"},
    {sizeof(taws_field_decl), "x", TAWS_OPTION_REAL, NULL, -QZ_MAX_COORDINATE, QZ_MAX_COORDINATE,
     "centre x, metres (world frame)"},
    {sizeof(taws_field_decl), "y", TAWS_OPTION_REAL, NULL, -QZ_MAX_COORDINATE, QZ_MAX_COORDINATE,
     "centre y, metres (world frame)"},
    {sizeof(taws_field_decl), "radius", TAWS_OPTION_REAL, NULL, 0, QZ_MAX_RADIUS, "radius, metres (> 0)"},
};

static const taws_option_decl options[] = {
    {sizeof(taws_option_decl), QZ_ZONES, TAWS_OPTION_RECORDS, NULL, 1, QZ_MAX_ZONES, NULL,
     "the quiet circles, one soft preference each: a list of records or {file: PATH, key: KEY}", zone_fields,
     sizeof zone_fields / sizeof zone_fields[0], "quiet_zones"},
    {sizeof(taws_option_decl), QZ_EPSILON, TAWS_OPTION_REAL, "0.2", 0, 1, NULL,
     "cost per second of stopping inside a zone: f = 1 - epsilon there", NULL, 0, NULL},
    {sizeof(taws_option_decl), QZ_HEARD_FROM, TAWS_OPTION_REAL_LIST, "[]", 0, 2, NULL,
     "[x, y] of a listener: a zone costs only where it is in line of sight (2-D maps); [] = everywhere", NULL, 0, NULL},
};

typedef struct Zone {
  const char* id; /* owned by the options handle, which lives as long as the instance */
  double x, y, radius, radius_sq;
} Zone;

typedef struct QuietZones {
  const taws_host_api* api;
  const taws_host* host; /* valid until destroy(); queried from evaluate */
  int has_listener;
  double listener[2];
  double epsilon;
  float inside; /* 1 - epsilon */
  uint64_t count;
  Zone* zones;
#ifdef TAWS_SCORE_PRIMITIVES_VERSION
  /* The same functions for the host: per zone an open disc and the epsilon profile. */
  taws_primitive* primitives;
  taws_score_function* functions;
  taws_score_primitives table;
#endif
#ifdef TAWS_SHAPES_VERSION
  /* For drawing: per zone a disc and its name; the listener as a point. */
  taws_shape* shapes;
  taws_shapes shape_table;
#endif
} QuietZones;

static void destroy(void* instance) {
  QuietZones* self = (QuietZones*)instance;
  if (!self) return;
#ifdef TAWS_SCORE_PRIMITIVES_VERSION
  free(self->primitives);
  free(self->functions);
#endif
#ifdef TAWS_SHAPES_VERSION
  free(self->shapes);
#endif
  free(self->zones);
  free(self);
}

/* Reads and checks zone `i`; returns a status and describes a failure. */
static taws_status read_zone(const taws_create_args* a, QuietZones* self, uint64_t i) {
  const taws_host_api* api = a->api;
  Zone* z = &self->zones[i];
  double radius = 0.0;
  if (api->record_string(a->options, QZ_ZONES, i, "name", &z->id) != TAWS_STATUS_OK ||
      api->record_real(a->options, QZ_ZONES, i, "x", &z->x) != TAWS_STATUS_OK ||
      api->record_real(a->options, QZ_ZONES, i, "y", &z->y) != TAWS_STATUS_OK ||
      api->record_real(a->options, QZ_ZONES, i, "radius", &radius) != TAWS_STATUS_OK) {
    api->set_error(a->error, "option '%s': record %llu: the host could not read its fields", QZ_ZONES,
                   (unsigned long long)i);
    return TAWS_STATUS_ERROR;
  }
  if (!z->id || !*z->id) {
    api->set_error(a->error, "option '%s': record %llu: field 'name': must not be empty", QZ_ZONES,
                   (unsigned long long)i);
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  if (!(radius > 0.0)) {
    api->set_error(a->error, "option '%s': record %llu (%s): field 'radius': must be > 0, got %g", QZ_ZONES,
                   (unsigned long long)i, z->id, radius);
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  for (uint64_t k = 0; k < i; ++k) {
    if (strcmp(self->zones[k].id, z->id) == 0) {
      api->set_error(a->error, "option '%s': record %llu (%s): field 'name': already used by record %llu", QZ_ZONES,
                     (unsigned long long)i, z->id, (unsigned long long)k);
      return TAWS_STATUS_INVALID_ARGUMENT;
    }
  }
  z->radius = radius;
  z->radius_sq = radius * radius;
  return TAWS_STATUS_OK;
}

#ifdef TAWS_SCORE_PRIMITIVES_VERSION
/* Zone i is inside when d^2 < radius^2 (an open disc: the test of evaluate),
 * with f = (float)(1 - epsilon) there and 1 elsewhere (the epsilon profile). */
static taws_status declare(QuietZones* self) {
  const uint64_t n = self->count ? self->count : 1;
  self->primitives = (taws_primitive*)calloc(3 * n, sizeof(taws_primitive));
  self->functions = (taws_score_function*)calloc(n, sizeof(taws_score_function));
  if (!self->primitives || !self->functions) return TAWS_STATUS_OUT_OF_MEMORY;
  for (uint64_t i = 0; i < self->count; ++i) {
    taws_primitive* p = self->primitives + 3 * i;
    p[0].struct_size = sizeof(taws_primitive);
    p[0].kind = TAWS_PRIMITIVE_DISC;
    p[0].flags = TAWS_PRIMITIVE_OPEN;
    p[0].x = self->zones[i].x;
    p[0].y = self->zones[i].y;
    p[0].radius = self->zones[i].radius;
    p[1].struct_size = sizeof(taws_primitive);
    p[1].kind = TAWS_PRIMITIVE_EPSILON;
    p[1].epsilon = self->epsilon;
    /* Where the listener is out of sight the value becomes 1 (no cost). */
    p[2].struct_size = sizeof(taws_primitive);
    p[2].kind = TAWS_PRIMITIVE_LINE_OF_SIGHT;
    p[2].x = self->listener[0];
    p[2].y = self->listener[1];
    p[2].outside = 1.0f;
    self->functions[i].struct_size = sizeof(taws_score_function);
    self->functions[i].primitive_count = self->has_listener ? 3 : 2;
    self->functions[i].primitives = p;
  }
  self->table.struct_size = sizeof self->table;
  self->table.version = TAWS_SCORE_PRIMITIVES_VERSION;
  self->table.function_count = self->count;
  self->table.functions = self->functions;
  return TAWS_STATUS_OK;
}

static taws_status score_primitives(void* instance, const taws_score_primitives** out, taws_error* error) {
  (void)error;
  if (!instance || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  *out = &((const QuietZones*)instance)->table;
  return TAWS_STATUS_OK;
}
#endif

#ifdef TAWS_SHAPES_VERSION
static taws_status declare_shapes(QuietZones* self) {
  self->shapes = (taws_shape*)calloc(2 * self->count + 1, sizeof(taws_shape));
  if (!self->shapes) return TAWS_STATUS_OUT_OF_MEMORY;
  uint64_t n = 0;
  for (uint64_t i = 0; i < self->count; ++i) {
    taws_shape* disc = &self->shapes[n++];
    disc->struct_size = sizeof(taws_shape);
    disc->kind = TAWS_SHAPE_DISC;
    disc->function = (uint32_t)i;
    disc->x0 = self->zones[i].x;
    disc->y0 = self->zones[i].y;
    disc->radius = self->zones[i].radius;
    taws_shape* label = &self->shapes[n++];
    label->struct_size = sizeof(taws_shape);
    label->kind = TAWS_SHAPE_LABEL;
    label->function = (uint32_t)i;
    label->x0 = self->zones[i].x;
    label->y0 = self->zones[i].y;
    label->text = self->zones[i].id;
  }
  if (self->has_listener) {
    taws_shape* p = &self->shapes[n++];
    p->struct_size = sizeof(taws_shape);
    p->kind = TAWS_SHAPE_POINT;
    p->function = TAWS_SHAPE_NO_FUNCTION;
    p->x0 = self->listener[0];
    p->y0 = self->listener[1];
  }
  self->shape_table.struct_size = sizeof self->shape_table;
  self->shape_table.version = TAWS_SHAPES_VERSION;
  self->shape_table.shape_count = n;
  self->shape_table.shapes = self->shapes;
  return TAWS_STATUS_OK;
}

static taws_status shapes(void* instance, const taws_shapes** out, taws_error* error) {
  (void)error;
  if (!instance || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  *out = &((const QuietZones*)instance)->shape_table;
  return TAWS_STATUS_OK;
}
#endif

static taws_status create(const taws_create_args* a, void** instance) {
  if (!a || !instance || a->struct_size < sizeof *a || !a->api || a->api->struct_size < QZ_API_NEEDED)
    return TAWS_STATUS_INVALID_ARGUMENT;
  *instance = NULL;
  const taws_host_api* api = a->api;

  taws_map_info map;
  memset(&map, 0, sizeof map);
  map.struct_size = sizeof map;
  if (api->map_info(a->host, &map) != TAWS_STATUS_OK || map.dimension < 2) {
    api->set_error(a->error, "needs a configuration space of dimension >= 2 (it uses x, y)");
    return TAWS_STATUS_UNSUPPORTED;
  }

  QuietZones* self = (QuietZones*)calloc(1, sizeof *self);
  if (!self) return TAWS_STATUS_OUT_OF_MEMORY;
  self->api = api;
  double epsilon = 0.0;
  taws_status s = api->option_real(a->options, QZ_EPSILON, &epsilon);
  if (s == TAWS_STATUS_OK) s = api->record_count(a->options, QZ_ZONES, &self->count);
  if (s != TAWS_STATUS_OK) {
    api->set_error(a->error, "the host could not read the options");
    destroy(self);
    return TAWS_STATUS_ERROR;
  }
  self->epsilon = epsilon;
  self->inside = (float)(1.0 - epsilon);
  self->host = a->host;
  const double* listener = NULL;
  uint64_t listener_count = 0;
  if (api->option_real_list(a->options, QZ_HEARD_FROM, &listener, &listener_count) != TAWS_STATUS_OK ||
      (listener_count != 0 && listener_count != 2)) {
    api->set_error(a->error, "option '%s': expected [] or [x, y]", QZ_HEARD_FROM);
    destroy(self);
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  if (listener_count == 2) {
#ifdef TAWS_SEGMENT_BROADCAST_TO
    const int broadcast = TAWS_HAS_FIELD(api, taws_host_api, status_name) && api->status_name != NULL;
#else
    const int broadcast = 0;
#endif
    if (!broadcast || !map.has_grid) {
      api->set_error(a->error, "option '%s': needs a 2-D map and a host with broadcast line-of-sight queries",
                     QZ_HEARD_FROM);
      destroy(self);
      return TAWS_STATUS_UNSUPPORTED;
    }
    self->has_listener = 1;
    self->listener[0] = listener[0];
    self->listener[1] = listener[1];
  }
  self->zones = (Zone*)calloc(self->count ? self->count : 1, sizeof(Zone));
  if (!self->zones) {
    destroy(self);
    return TAWS_STATUS_OUT_OF_MEMORY;
  }
  for (uint64_t i = 0; i < self->count; ++i) {
    s = read_zone(a, self, i);
    if (s != TAWS_STATUS_OK) {
      destroy(self);
      return s;
    }
  }
#ifdef TAWS_SCORE_PRIMITIVES_VERSION
  s = declare(self);
  if (s != TAWS_STATUS_OK) {
    destroy(self);
    return s;
  }
#endif
#ifdef TAWS_SHAPES_VERSION
  s = declare_shapes(self);
  if (s != TAWS_STATUS_OK) {
    destroy(self);
    return s;
  }
#endif
  *instance = self;
  return TAWS_STATUS_OK;
}

static taws_status preference_count(void* instance, uint64_t* count, taws_error* error) {
  (void)error;
  if (!instance || !count) return TAWS_STATUS_INVALID_ARGUMENT;
  *count = ((const QuietZones*)instance)->count;
  return TAWS_STATUS_OK;
}

static taws_status preference_info(void* instance, uint64_t index, taws_preference_info* out, taws_error* error) {
  const QuietZones* self = (const QuietZones*)instance;
  if (!self || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  if (index >= self->count) {
    self->api->set_error(error, "preference_info: index %llu out of range", (unsigned long long)index);
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  /* Write only the fields the host's (possibly older) struct has. */
  if (TAWS_HAS_FIELD(out, taws_preference_info, id)) out->id = self->zones[index].id;
  if (TAWS_HAS_FIELD(out, taws_preference_info, name)) out->name = self->zones[index].id;
  if (TAWS_HAS_FIELD(out, taws_preference_info, kind)) out->kind = TAWS_PREFERENCE_SOFT;
  return TAWS_STATUS_OK;
}

/* Thread-safe: reads the instance, and queries the host, which may be
 * called from concurrent evaluate calls. */
static taws_status evaluate(const taws_evaluate_args* a) {
  if (!a || a->struct_size < sizeof *a || !a->instance) return TAWS_STATUS_INVALID_ARGUMENT;
  const QuietZones* self = (const QuietZones*)a->instance;
  const taws_batch* b = a->batch;
  if (!b || b->dimension < 2 || a->first > self->count || a->count > self->count - a->first) {
    self->api->set_error(a->error, "evaluate called with a bad batch or function range");
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  if (a->count == 0 || b->count == 0) return TAWS_STATUS_OK;
  if (!b->axes || !b->axes[0] || !b->axes[1] || !a->out || (a->count > 1 && a->out_stride < b->count)) {
    self->api->set_error(a->error, "evaluate called without coordinates or output");
    return TAWS_STATUS_INVALID_ARGUMENT;
  }
  const double* x = b->axes[0];
  const double* y = b->axes[1];
  /* With a listener: one query for the whole batch, every configuration
   * against the one listener point (a `to` batch of one). */
  uint8_t* heard = NULL;
#ifdef TAWS_SEGMENT_BROADCAST_TO
  if (self->has_listener) {
    heard = (uint8_t*)malloc(b->count);
    if (!heard) return TAWS_STATUS_OUT_OF_MEMORY;
    const double* listener_axes[2] = {&self->listener[0], &self->listener[1]};
    const taws_batch to = {sizeof(taws_batch), 2, 1, listener_axes};
    const taws_batch from = {sizeof(taws_batch), 2, b->count, b->axes};
    taws_segment_query q;
    memset(&q, 0, sizeof q);
    q.struct_size = sizeof q;
    q.layer = TAWS_LAYER_SIGHT;
    q.flags = TAWS_SEGMENT_BROADCAST_TO;
    q.from = &from;
    q.to = &to;
    q.clear = heard;
    const taws_status s = self->api->segments_clear(self->host, &q, a->error);
    if (s != TAWS_STATUS_OK) {
      free(heard);
      return s; /* the host described the failure */
    }
  }
#endif
  for (uint64_t j = 0; j < a->count; ++j) {
    const Zone* z = &self->zones[a->first + j];
    float* out = a->out + j * a->out_stride;
    for (uint64_t i = 0; i < b->count; ++i) {
      const double dx = x[i] - z->x, dy = y[i] - z->y;
      out[i] = dx * dx + dy * dy < z->radius_sq && (!heard || heard[i]) ? self->inside : 1.0f;
    }
  }
  free(heard);
  return TAWS_STATUS_OK;
}

static const taws_preference_template quiet_zone = {
    .struct_size = sizeof(taws_preference_template),
    .name = QZ_TEMPLATE,
    .description = "soft quiet zones: f = 1 - epsilon inside circles, 1 elsewhere",
    .options = options,
    .option_count = sizeof options / sizeof options[0],
    .flags = 0,
    .create = create,
    .destroy = destroy,
    .preference_count = preference_count,
    .preference_info = preference_info,
    .evaluate = evaluate,
#ifdef TAWS_SCORE_PRIMITIVES_VERSION
    .score_primitives = score_primitives,
#endif
#ifdef TAWS_SHAPES_VERSION
    .shapes = shapes,
#endif
};

static const taws_preference_template* const preference_templates[] = {&quiet_zone};

static const taws_plugin_library library = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    "example-quiet-zone",
    "1.0.0",
    "an example third-party plugin: soft circular quiet zones",
    NULL,
    0,
    preference_templates,
    1,
    NULL,
    0,
};

TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** out) {
  if (!out) return TAWS_STATUS_INVALID_ARGUMENT;
  *out = NULL;
  if (!query || query->struct_size < sizeof *query) return TAWS_STATUS_INVALID_ARGUMENT;
  const taws_host_api* api = query->api;
  if (query->host_abi_version != TAWS_ABI_VERSION) {
    if (api && api->set_error)
      api->set_error(query->error, "%s was built for taws plugin ABI version %u, the host speaks version %u",
                     library.name, (unsigned)TAWS_ABI_VERSION, (unsigned)query->host_abi_version);
    return TAWS_STATUS_ABI_MISMATCH;
  }
  if (!api || api->struct_size < QZ_API_NEEDED) return TAWS_STATUS_UNSUPPORTED;
  *out = &library;
  return TAWS_STATUS_OK;
}
