/*
 * Plugin libraries whose entry point or library table is wrong, one way per
 * module: CMake builds this file once per variant with BAD_VARIANT set to one
 * of the BadVariant values. Plain C, as the SDK promises it can be.
 */
#include <taws/plugin.h>

#include <stddef.h>

enum BadVariant {
  BAD_REFUSES_HOST = 1,     /* built for another ABI: refuses the host's version */
  BAD_DECLARES_V2,          /* accepts, but its table says abi_version 2 */
  BAD_INIT_FAILS,           /* returns an error with a message */
  BAD_INIT_FAILS_SILENTLY,  /* returns an error without a message */
  BAD_NO_TABLE,             /* returns OK and no table */
  BAD_TRUNCATED_TABLE,      /* struct_size too small for a version-1 table */
  BAD_NO_NAME,              /* the table has no library name */
  BAD_MISSING_CALLBACK,     /* an activity template without evaluate */
  BAD_NULL_TEMPLATE,        /* a null entry in the template list */
  BAD_COUNT_WITHOUT_LIST,   /* preference_template_count = 1, no list */
  BAD_DUPLICATE_NAMES,      /* two activity templates named alike */
  BAD_OPTIONS_WITHOUT_LIST, /* option_count = 2, no option list */
  BAD_TRUNCATED_TEMPLATE    /* a collision back end whose struct_size stops early */
};

#ifndef BAD_VARIANT
#error "BAD_VARIANT must name one of the BadVariant values"
#endif

/* Callbacks that are never reached: every variant fails at load time. */
static taws_status never_create(const taws_create_args* args, void** instance) {
  (void)args;
  *instance = NULL;
  return TAWS_STATUS_ERROR;
}
static void never_destroy(void* instance) {
  (void)instance;
}
static taws_status never_count(void* instance, uint64_t* count, taws_error* error) {
  (void)instance;
  (void)error;
  *count = 0;
  return TAWS_STATUS_OK;
}
static taws_status never_activity_info(void* instance, uint64_t index, taws_activity_info* out, taws_error* error) {
  (void)instance;
  (void)index;
  (void)out;
  (void)error;
  return TAWS_STATUS_ERROR;
}
static taws_status never_preference_info(void* instance, uint64_t index, taws_preference_info* out, taws_error* error) {
  (void)instance;
  (void)index;
  (void)out;
  (void)error;
  return TAWS_STATUS_ERROR;
}
static taws_status never_evaluate(const taws_evaluate_args* args) {
  (void)args;
  return TAWS_STATUS_ERROR;
}
static taws_status never_space_info(void* instance, taws_space_info* out, taws_error* error) {
  (void)instance;
  (void)out;
  (void)error;
  return TAWS_STATUS_ERROR;
}
static taws_status never_points(const taws_validity_args* args) {
  (void)args;
  return TAWS_STATUS_ERROR;
}
static taws_status never_motions(const taws_motion_args* args) {
  (void)args;
  return TAWS_STATUS_ERROR;
}

static taws_activity_template activity = {sizeof(taws_activity_template),
                                          "bad_activity",
                                          "an activity template that is never created",
                                          NULL,
                                          0,
                                          0,
                                          never_create,
                                          never_destroy,
                                          never_count,
                                          never_activity_info,
                                          never_evaluate,
                                          NULL};
static taws_activity_template twin = {sizeof(taws_activity_template),
                                      "bad_activity",
                                      "a second template of the same name",
                                      NULL,
                                      0,
                                      0,
                                      never_create,
                                      never_destroy,
                                      never_count,
                                      never_activity_info,
                                      never_evaluate,
                                      NULL};
static taws_preference_template preference = {sizeof(taws_preference_template),
                                              "bad_preference",
                                              "a preference template",
                                              NULL,
                                              0,
                                              0,
                                              never_create,
                                              never_destroy,
                                              never_count,
                                              never_preference_info,
                                              never_evaluate,
                                              NULL};
static taws_collision_backend backend = {sizeof(taws_collision_backend),
                                         "bad_backend",
                                         "a collision back end",
                                         NULL,
                                         0,
                                         0,
                                         never_create,
                                         never_destroy,
                                         never_space_info,
                                         never_points,
                                         never_motions,
                                         NULL};

static const taws_activity_template* activities[2] = {&activity, &twin};
static const taws_preference_template* preferences[1] = {&preference};
static const taws_collision_backend* backends[1] = {&backend};

static taws_plugin_library library = {sizeof(taws_plugin_library),
                                      TAWS_ABI_VERSION,
                                      "bad-entry",
                                      "0.0.1",
                                      "libraries that must be refused",
                                      activities,
                                      1,
                                      NULL,
                                      0,
                                      NULL,
                                      0};

/* Built "for ABI version 2" in the BAD_REFUSES_HOST variant. */
#define BAD_BUILT_FOR_ABI 2u

TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** out) {
  *out = NULL;
  switch (BAD_VARIANT) {
    case BAD_REFUSES_HOST:
      if (query->host_abi_version != BAD_BUILT_FOR_ABI) {
        query->api->set_error(query->error, "bad-entry was built for ABI version %u, the host speaks %u",
                              BAD_BUILT_FOR_ABI, query->host_abi_version);
        return TAWS_STATUS_ABI_MISMATCH;
      }
      break;
    case BAD_DECLARES_V2:
      library.abi_version = BAD_BUILT_FOR_ABI;
      break;
    case BAD_INIT_FAILS:
      query->api->set_error(query->error, "licence file %s not found", "/etc/bad-entry.lic");
      return TAWS_STATUS_ERROR;
    case BAD_INIT_FAILS_SILENTLY:
      return TAWS_STATUS_UNSUPPORTED;
    case BAD_NO_TABLE:
      return TAWS_STATUS_OK;
    case BAD_TRUNCATED_TABLE:
      library.struct_size = offsetof(taws_plugin_library, activity_templates);
      break;
    case BAD_NO_NAME:
      library.name = "";
      break;
    case BAD_MISSING_CALLBACK:
      activity.evaluate = NULL;
      break;
    case BAD_NULL_TEMPLATE:
      activities[0] = NULL;
      break;
    case BAD_COUNT_WITHOUT_LIST:
      library.preference_template_count = 1;
      break;
    case BAD_DUPLICATE_NAMES:
      library.activity_template_count = 2;
      break;
    case BAD_OPTIONS_WITHOUT_LIST:
      library.activity_template_count = 0;
      library.preference_templates = preferences;
      library.preference_template_count = 1;
      preference.option_count = 2;
      break;
    case BAD_TRUNCATED_TEMPLATE:
      library.collision_backends = backends;
      library.collision_backend_count = 1;
      backend.struct_size = offsetof(taws_collision_backend, check_points);
      break;
    default:
      return TAWS_STATUS_ERROR;
  }
  *out = &library;
  return TAWS_STATUS_OK;
}
