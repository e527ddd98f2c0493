/*
 * An activity plugin written against the frozen version-1 header next to this
 * file (taws/plugin.h, before the host-evaluated score primitives): its
 * template tables end at evaluate. tests/plugins/PrimitivesTest.cpp loads it
 * into the current host and evaluates it.
 *
 * Template `v1_disc`: one activity per record {name, x, y, radius}, omega =
 * 1 where d < radius and 0.25 elsewhere (so that a value the host made up
 * would show).
 */
#include <taws/plugin.h>

#include <stdlib.h>

static const taws_field_decl disc_fields[] = {
    {sizeof(taws_field_decl), "name", TAWS_OPTION_STRING, NULL, 0, 0, "the activity's id"},
    {sizeof(taws_field_decl), "x", TAWS_OPTION_REAL, NULL, -1e6, 1e6, "centre x, metres"},
    {sizeof(taws_field_decl), "y", TAWS_OPTION_REAL, NULL, -1e6, 1e6, "centre y, metres"},
    {sizeof(taws_field_decl), "radius", TAWS_OPTION_REAL, "1", 0, 1e4, "radius, metres"},
};

static const taws_option_decl options[] = {
    {sizeof(taws_option_decl), "discs", TAWS_OPTION_RECORDS, NULL, 1, 1e5, NULL, "one activity per disc",
     disc_fields, sizeof disc_fields / sizeof disc_fields[0], "discs"},
};

typedef struct Disc {
  const char* id;
  double x, y, radius_sq;
} Disc;

typedef struct Discs {
  uint64_t count;
  Disc* discs;
} Discs;

static void destroy(void* instance) {
  Discs* d = (Discs*)instance;
  if (!d) return;
  free(d->discs);
  free(d);
}

static taws_status create(const taws_create_args* a, void** instance) {
  const taws_host_api* api = a->api;
  Discs* d = (Discs*)calloc(1, sizeof(Discs));
  *instance = NULL;
  if (!d) return TAWS_STATUS_OUT_OF_MEMORY;
  if (api->record_count(a->options, "discs", &d->count) != TAWS_STATUS_OK ||
      !(d->discs = (Disc*)calloc(d->count ? d->count : 1, sizeof(Disc)))) {
    destroy(d);
    return TAWS_STATUS_ERROR;
  }
  for (uint64_t i = 0; i < d->count; ++i) {
    double r = 0.0;
    Disc* c = &d->discs[i];
    if (api->record_string(a->options, "discs", i, "name", &c->id) != TAWS_STATUS_OK ||
        api->record_real(a->options, "discs", i, "x", &c->x) != TAWS_STATUS_OK ||
        api->record_real(a->options, "discs", i, "y", &c->y) != TAWS_STATUS_OK ||
        api->record_real(a->options, "discs", i, "radius", &r) != TAWS_STATUS_OK) {
      destroy(d);
      return TAWS_STATUS_ERROR;
    }
    c->radius_sq = r * r;
  }
  *instance = d;
  return TAWS_STATUS_OK;
}

static taws_status activity_count(void* instance, uint64_t* count, taws_error* error) {
  (void)error;
  *count = ((const Discs*)instance)->count;
  return TAWS_STATUS_OK;
}

static taws_status activity_info(void* instance, uint64_t i, taws_activity_info* out, taws_error* error) {
  const Discs* d = (const Discs*)instance;
  (void)error;
  out->id = d->discs[i].id;
  out->name = d->discs[i].id;
  out->duration = 2.0;
  if (TAWS_HAS_FIELD(out, taws_activity_info, anchor)) out->anchor = NULL;
  return TAWS_STATUS_OK;
}

static taws_status evaluate(const taws_evaluate_args* a) {
  const Discs* d = (const Discs*)a->instance;
  const double* x = a->batch->axes[0];
  const double* y = a->batch->axes[1];
  for (uint64_t j = 0; j < a->count; ++j) {
    const Disc* c = &d->discs[a->first + j];
    float* out = a->out + j * a->out_stride;
    for (uint64_t i = 0; i < a->batch->count; ++i) {
      const double dx = x[i] - c->x, dy = y[i] - c->y;
      out[i] = dx * dx + dy * dy < c->radius_sq ? 1.0f : 0.25f;
    }
  }
  return TAWS_STATUS_OK;
}

static const taws_activity_template v1_disc = {
    sizeof(taws_activity_template),
    "v1_disc",
    "discs, built against the version-1 header (tests)",
    options,
    sizeof options / sizeof options[0],
    0,
    create,
    destroy,
    activity_count,
    activity_info,
    evaluate,
};

static const taws_activity_template* const activity_templates[] = {&v1_disc};

static const taws_plugin_library library = {
    sizeof(taws_plugin_library),
    TAWS_ABI_VERSION,
    "taws-test-abi-v1",
    "1.0.0",
    "an activity plugin built against the version-1 header (tests)",
    activity_templates,
    1,
    NULL,
    0,
    NULL,
    0,
};

TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** out) {
  if (!query || !out) return TAWS_STATUS_INVALID_ARGUMENT;
  *out = NULL;
  if (query->host_abi_version != TAWS_ABI_VERSION) return TAWS_STATUS_ABI_MISMATCH;
  *out = &library;
  return TAWS_STATUS_OK;
}
