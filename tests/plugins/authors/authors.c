/*
 * A plugin as an outside author writes it, in C99 against <taws/plugin.h>:
 *
 *   activity `sight_probe`: one activity whose value at a configuration is
 *     exp(-d / scale) (d the distance to `target`) where `target` is in line
 *     of sight, 0 elsewhere. evaluate asks the host through the handle kept
 *     from create(), one segments_clear query per batch: broadcast
 *     (TAWS_SEGMENT_BROADCAST_TO, `to` of one) or, with `pairs: true`, a `to`
 *     batch of copies of the target. Calls exp and sqrt from libm.
 *   preference `quiet_zone`: a soft preference of value 1 everywhere; the SDK
 *     example offers a template of the same name.
 *   activity `shelf`: one activity (value 1 everywhere) that hands the host a
 *     shelf segment, a keep-out polygon and a label to draw, or, with
 *     `fault`, a malformed shape table.
 */
#include <taws/plugin.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const taws_option_decl probe_options[] = {
    {sizeof(taws_option_decl), "target", TAWS_OPTION_REAL_LIST, NULL, 2, 2, NULL, "[x, y] to look at", NULL, 0, NULL},
    {sizeof(taws_option_decl), "scale", TAWS_OPTION_REAL, "1", 0.001, 1e6, NULL, "metres", NULL, 0, NULL},
    {sizeof(taws_option_decl), "pairs", TAWS_OPTION_BOOL, "false", 0, 0, NULL,
     "one target copy per configuration instead of the broadcast form", NULL, 0, NULL},
};

typedef struct Probe {
  const taws_host_api* api;
  const taws_host* host; /* kept from create(): valid until destroy() */
  double target[2];
  double scale;
  int pairs;
} Probe;

static void destroy(void* instance) {
  free(instance);
}

/* Every value 1 (the quiet_zone and shelf templates). */
static taws_status ones(const taws_evaluate_args* a) {
  for (uint64_t i = 0; i < a->batch->count; ++i) a->out[i] = 1.0f;
  return TAWS_STATUS_OK;
}

static taws_status probe_create(const taws_create_args* a, void** instance) {
  const taws_host_api* api = a->api;
  *instance = NULL;
  if (!TAWS_HAS_FIELD(api, taws_host_api, status_name)) {
    api->set_error(a->error, "needs a host with option_get and broadcast segment queries");
    return TAWS_STATUS_UNSUPPORTED;
  }
  Probe* p = (Probe*)calloc(1, sizeof *p);
  if (!p) return TAWS_STATUS_OUT_OF_MEMORY;
  p->api = api;
  p->host = a->host;
  taws_option_query q;
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  q.error = a->error;
  q.type = TAWS_OPTION_REAL_LIST;
  q.name = "target";
  taws_status s = api->option_get(a->options, &q);
  if (s == TAWS_STATUS_OK) {
    p->target[0] = q.list_values[0];
    p->target[1] = q.list_values[1];
    q.type = TAWS_OPTION_REAL;
    q.name = "scale";
    s = api->option_get(a->options, &q);
    p->scale = q.real_value;
  }
  if (s == TAWS_STATUS_OK) {
    q.type = TAWS_OPTION_BOOL;
    q.name = "pairs";
    s = api->option_get(a->options, &q);
    p->pairs = q.bool_value;
  }
  if (s != TAWS_STATUS_OK) {
    free(p);
    return s; /* option_get described it */
  }
  *instance = p;
  return TAWS_STATUS_OK;
}

static taws_status one(void* instance, uint64_t* count, taws_error* error) {
  (void)instance;
  (void)error;
  *count = 1;
  return TAWS_STATUS_OK;
}

static taws_status probe_info(void* instance, uint64_t index, taws_activity_info* out, taws_error* error) {
  (void)instance;
  (void)index;
  (void)error;
  out->id = "probe";
  out->name = "look at the target";
  out->duration = 1.0;
  return TAWS_STATUS_OK;
}

static taws_status probe_evaluate(const taws_evaluate_args* a) {
  const Probe* p = (const Probe*)a->instance;
  const taws_batch* b = a->batch;
  const uint64_t n = b->count;
  uint8_t* clear = (uint8_t*)malloc(n ? n : 1);
  double* copies = p->pairs ? (double*)malloc(2 * (n ? n : 1) * sizeof(double)) : NULL;
  if (!clear || (p->pairs && !copies)) {
    free(clear);
    free(copies);
    return TAWS_STATUS_OUT_OF_MEMORY;
  }
  const double* one_axes[2] = {&p->target[0], &p->target[1]};
  const double* copy_axes[2] = {copies, copies ? copies + n : NULL};
  for (uint64_t i = 0; copies && i < n; ++i) {
    copies[i] = p->target[0];
    copies[n + i] = p->target[1];
  }
  const taws_batch to = {sizeof(taws_batch), 2, p->pairs ? n : 1, p->pairs ? copy_axes : one_axes};
  taws_segment_query q;
  memset(&q, 0, sizeof q);
  q.struct_size = sizeof q;
  q.layer = TAWS_LAYER_SIGHT;
  q.flags = p->pairs ? 0u : TAWS_SEGMENT_BROADCAST_TO;
  q.from = b;
  q.to = &to;
  q.clear = clear;
  const taws_status s = p->api->segments_clear(p->host, &q, a->error);
  if (s == TAWS_STATUS_OK) {
    for (uint64_t i = 0; i < n; ++i) {
      const double dx = b->axes[0][i] - p->target[0], dy = b->axes[1][i] - p->target[1];
      a->out[i] = clear[i] ? (float)exp(-sqrt(dx * dx + dy * dy) / p->scale) : 0.0f;
    }
  }
  free(clear);
  free(copies);
  return s;
}

static taws_status quiet_create(const taws_create_args* a, void** instance) {
  (void)a;
  *instance = malloc(1);
  return *instance ? TAWS_STATUS_OK : TAWS_STATUS_OUT_OF_MEMORY;
}

static taws_status quiet_info(void* instance, uint64_t index, taws_preference_info* out, taws_error* error) {
  (void)instance;
  (void)index;
  (void)error;
  out->id = "anywhere";
  out->name = "anywhere";
  out->kind = TAWS_PREFERENCE_SOFT;
  return TAWS_STATUS_OK;
}

static const taws_activity_template probe = {
    .struct_size = sizeof(taws_activity_template),
    .name = "sight_probe",
    .description = "exp(-d / scale) where a target is in line of sight",
    .options = probe_options,
    .option_count = sizeof probe_options / sizeof probe_options[0],
    .create = probe_create,
    .destroy = destroy,
    .activity_count = one,
    .activity_info = probe_info,
    .evaluate = probe_evaluate,
};

static const taws_preference_template quiet = {
    .struct_size = sizeof(taws_preference_template),
    .name = "quiet_zone",
    .description = "f = 1 everywhere (a name the SDK example uses too)",
    .create = quiet_create,
    .destroy = destroy,
    .preference_count = one,
    .preference_info = quiet_info,
    .evaluate = ones,
};

/* ------------------------------------------------------------- shelf -- */

static const taws_option_decl shelf_options[] = {
    {sizeof(taws_option_decl), "fault", TAWS_OPTION_STRING, "none", 0, 0,
     "none|unknown_kind|short_polygon|nan|function|no_text", "how the shape table is broken", NULL, 0, NULL},
};

static const double kKeepOut[] = {1, 1, 3, 1, 3, 2, 1, 2};

typedef struct Shelf {
  taws_shape shapes[3];
  taws_shapes table;
} Shelf;

static taws_status shelf_create(const taws_create_args* a, void** instance) {
  const char* fault = NULL;
  *instance = NULL;
  if (a->api->option_string(a->options, "fault", &fault) != TAWS_STATUS_OK) return TAWS_STATUS_ERROR;
  Shelf* s = (Shelf*)calloc(1, sizeof *s);
  if (!s) return TAWS_STATUS_OUT_OF_MEMORY;
  for (int k = 0; k < 3; ++k) s->shapes[k].struct_size = sizeof(taws_shape);
  s->shapes[0].kind = TAWS_SHAPE_SEGMENT;
  s->shapes[0].function = 0;
  s->shapes[0].x0 = 4;
  s->shapes[0].y0 = 1;
  s->shapes[0].x1 = 4;
  s->shapes[0].y1 = 4;
  s->shapes[0].rgba = 0x804020ffu;
  s->shapes[1].kind = TAWS_SHAPE_POLYGON;
  s->shapes[1].function = TAWS_SHAPE_NO_FUNCTION;
  s->shapes[1].points = kKeepOut;
  s->shapes[1].point_count = 4;
  s->shapes[2].kind = TAWS_SHAPE_LABEL;
  s->shapes[2].function = 0;
  s->shapes[2].x0 = 4;
  s->shapes[2].y0 = 4.2;
  s->shapes[2].text = "shelf A";
  if (strcmp(fault, "unknown_kind") == 0) s->shapes[1].kind = 9;
  if (strcmp(fault, "short_polygon") == 0) s->shapes[1].point_count = 2;
  if (strcmp(fault, "nan") == 0) s->shapes[0].y1 = NAN;
  if (strcmp(fault, "function") == 0) s->shapes[2].function = 1;
  if (strcmp(fault, "no_text") == 0) s->shapes[2].text = NULL;
  s->table.struct_size = sizeof s->table;
  s->table.version = TAWS_SHAPES_VERSION;
  s->table.shape_count = 3;
  s->table.shapes = s->shapes;
  *instance = s;
  return TAWS_STATUS_OK;
}

static taws_status shelf_info(void* instance, uint64_t index, taws_activity_info* out, taws_error* error) {
  (void)instance;
  (void)index;
  (void)error;
  out->id = "shelf_a";
  out->name = "inspect shelf A";
  out->duration = 2.0;
  return TAWS_STATUS_OK;
}

static taws_status shelf_shapes(void* instance, const taws_shapes** out, taws_error* error) {
  (void)error;
  *out = &((const Shelf*)instance)->table;
  return TAWS_STATUS_OK;
}

static const taws_activity_template shelf = {
    .struct_size = sizeof(taws_activity_template),
    .name = "shelf",
    .description = "one activity that hands over shapes to draw",
    .options = shelf_options,
    .option_count = 1,
    .create = shelf_create,
    .destroy = destroy,
    .activity_count = one,
    .activity_info = shelf_info,
    .evaluate = ones,
    .shapes = shelf_shapes,
};

static const taws_activity_template* const activities[] = {&probe, &shelf};
static const taws_preference_template* const preferences[] = {&quiet};

static const taws_plugin_library library = {sizeof(taws_plugin_library),
                                            TAWS_ABI_VERSION,
                                            "taws-test-authors",
                                            "0.0.1",
                                            "what plugin authors write (tests)",
                                            activities,
                                            2,
                                            preferences,
                                            1,
                                            NULL,
                                            0};

TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** out) {
  *out = NULL;
  if (query->host_abi_version != TAWS_ABI_VERSION) return TAWS_STATUS_ABI_MISMATCH;
  *out = &library;
  return TAWS_STATUS_OK;
}
