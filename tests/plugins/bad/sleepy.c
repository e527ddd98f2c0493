/* nanosleep is POSIX, not C99. */
#define _POSIX_C_SOURCE 200809L

/* An activity plugin that sleeps in evaluate for `sleep_seconds` (then
 * behaves: one activity "nap", enabled everywhere), so that the host's
 * watchdog for plugin calls (scenario plugins.call_limit) can be tested. A
 * plugin stuck in a loop or a blocking call looks the same to the host. */
#include <taws/plugin.h>

#include <errno.h>
#include <stdlib.h>
#include <time.h>

static const taws_option_decl kOptions[] = {{sizeof(taws_option_decl), "sleep_seconds", TAWS_OPTION_REAL, "0", 0, 3600,
                                             NULL, "how long each evaluate call sleeps", NULL, 0, NULL}};

typedef struct Sleepy {
  double seconds;
} Sleepy;

static taws_status create(const taws_create_args* args, void** instance) {
  Sleepy* s = (Sleepy*)malloc(sizeof(Sleepy));
  *instance = NULL;
  if (!s) return TAWS_STATUS_ERROR;
  if (args->api->option_real(args->options, "sleep_seconds", &s->seconds) != TAWS_STATUS_OK) {
    free(s);
    return TAWS_STATUS_ERROR;
  }
  *instance = s;
  return TAWS_STATUS_OK;
}

static void destroy(void* instance) {
  free(instance);
}

static taws_status function_count(void* instance, uint64_t* count, taws_error* error) {
  (void)instance;
  (void)error;
  *count = 1;
  return TAWS_STATUS_OK;
}

static taws_status activity_info(void* instance, uint64_t index, taws_activity_info* out, taws_error* error) {
  (void)instance;
  (void)index;
  (void)error;
  out->id = "nap";
  out->name = "nap";
  out->duration = 1.0;
  out->anchor = NULL;
  return TAWS_STATUS_OK;
}

static taws_status evaluate(const taws_evaluate_args* args) {
  const Sleepy* s = (const Sleepy*)args->instance;
  struct timespec left;
  left.tv_sec = (time_t)s->seconds;
  left.tv_nsec = (long)((s->seconds - (double)left.tv_sec) * 1e9);
  while (nanosleep(&left, &left) != 0 && errno == EINTR) {
  }
  for (uint64_t j = 0; j < args->count; ++j)
    for (uint64_t i = 0; i < args->batch->count; ++i) args->out[j * args->out_stride + i] = 1.0f;
  return TAWS_STATUS_OK;
}

static const taws_activity_template kActivity = {sizeof(taws_activity_template),
                                                 "sleepy_activity",
                                                 "an activity whose evaluate sleeps (watchdog tests)",
                                                 kOptions,
                                                 1,
                                                 0,
                                                 create,
                                                 destroy,
                                                 function_count,
                                                 activity_info,
                                                 evaluate,
                                                 NULL};
static const taws_activity_template* const kActivities[] = {&kActivity};
static const taws_plugin_library kLibrary = {sizeof(taws_plugin_library),
                                             TAWS_ABI_VERSION,
                                             "taws-test-sleepy",
                                             "0.0.1",
                                             "an activity that sleeps in evaluate (watchdog tests)",
                                             kActivities,
                                             1,
                                             NULL,
                                             0,
                                             NULL,
                                             0};

TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** library) {
  *library = NULL;
  if (query->host_abi_version != TAWS_ABI_VERSION) return TAWS_STATUS_ABI_MISMATCH;
  *library = &kLibrary;
  return TAWS_STATUS_OK;
}
