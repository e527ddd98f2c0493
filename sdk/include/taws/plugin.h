/*
 * taws plugin SDK — the whole contract between the taws engine and its plugins.
 *
 * If it is not in this header, it is not API. A plugin compiles against this
 * file (pure C99) and nothing else of taws, and is loaded at run time from a
 * shared library. Three kinds of plugin exist; one library may provide any
 * number of each:
 *
 *   activity template  from its options, yields activity instances (id, name,
 *                      duration) and evaluates omega_a(m) in [0, 1], the
 *                      probability of succeeding at activity a from
 *                      configuration m, for batches of configurations;
 *   preference         yields preference functions f(m), each declared hard
 *                      (f is 0 = forbidden or 1 = allowed) or soft (f in
 *                      [0, 1]: 1 = neutral, stopping costs 1 - f per second),
 *                      evaluated for batches;
 *   collision back end validity of batches of configurations and of straight
 *                      motions in an n-D configuration space, so that the
 *                      engine's roadmap builders work in any C-space.
 *
 * Rules of the boundary
 *  - The library exports one symbol, taws_plugin_entry (see the end of this
 *    file). Build with hidden visibility and mark it TAWS_PLUGIN_EXPORT.
 *  - Every struct that crosses the boundary starts with `struct_size`, the
 *    size the writer compiled against. Structs only ever grow at the end; a
 *    reader uses a field only when struct_size covers it (TAWS_HAS_FIELD).
 *  - Callbacks take one const struct of arguments, so fields can be added.
 *  - Every call returns a taws_status; on failure the callee describes the
 *    problem with api->set_error(error, ...). No C++ exception, no C++ type,
 *    and no memory ownership crosses the boundary: strings and arrays handed
 *    over stay owned by the side that made them, for the documented lifetime.
 *  - Batches are struct-of-arrays: axes[d][i] is coordinate d of
 *    configuration i.
 *  - Evaluation callbacks may be called concurrently from several threads on
 *    different batches of the same instance, unless the plugin sets
 *    TAWS_FLAG_SERIAL. They must not keep pointers into a batch after
 *    returning.
 *  - Plugins are trusted code that runs inside the engine's process.
 *
 * Lifetimes and threads
 *  - The taws_host_api table handed to taws_plugin_entry and create() stays
 *    valid until the library is unloaded; keep it.
 *  - The `host` and `options` handles of taws_create_args stay valid from
 *    create() until destroy() of that instance has returned: an instance
 *    keeps them and uses them in any later callback (taws_evaluate_args
 *    carries neither). The strings, arrays and grids the host hands out
 *    through them (option values, map_info bounds, read_grid) live as long.
 *  - Every host query (option and record getters, option_get, map_info,
 *    segments_clear, read_grid, log, status_name) may be called from any
 *    thread, concurrently, from concurrent evaluate calls of one or several
 *    instances: the host serialises what it must itself. set_error writes
 *    only the error handle passed to it, which belongs to the one call that
 *    received it.
 *  - A handle must not be used after the instance it came with is destroyed.
 *
 * Versioning: TAWS_ABI_VERSION is the major version of this contract. The
 * host passes its version to taws_plugin_entry; a plugin built for another
 * major version must refuse with TAWS_STATUS_ABI_MISMATCH, and the host also
 * refuses a library whose declared version differs from its own. Additions
 * within a major version only append fields and table entries. Optional
 * capabilities carry a version of their own inside their struct (the
 * host-evaluated score primitives: TAWS_SCORE_PRIMITIVES_VERSION; drawable
 * shapes: TAWS_SHAPES_VERSION).
 */
#ifndef TAWS_PLUGIN_H
#define TAWS_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TAWS_ABI_VERSION 1u

#if defined(_WIN32)
#define TAWS_PLUGIN_EXPORT __declspec(dllexport)
#else
#define TAWS_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* True when a struct written with `struct_size` bytes contains `field`. */
#define TAWS_HAS_FIELD(ptr, type, field) ((ptr)->struct_size >= offsetof(type, field) + sizeof(((type*)0)->field))

/* ---------------------------------------------------------------- status -- */

typedef enum taws_status {
  TAWS_STATUS_OK = 0,
  TAWS_STATUS_ERROR = 1,            /* anything else; the message says what */
  TAWS_STATUS_INVALID_ARGUMENT = 2, /* a bad option value or query */
  TAWS_STATUS_UNSUPPORTED = 3,      /* the host or plugin cannot do this */
  TAWS_STATUS_ABI_MISMATCH = 4,     /* built for another TAWS_ABI_VERSION */
  TAWS_STATUS_OUT_OF_MEMORY = 5,
  /* Not statuses: they make every 32-bit value a valid taws_status in C++ too,
   * so a host can read, and refuse, whatever a plugin returns. */
  TAWS_STATUS_RANGE_MIN_ = -2147483647 - 1,
  TAWS_STATUS_RANGE_MAX_ = 2147483647
} taws_status;

typedef enum taws_log_level { TAWS_LOG_DEBUG = 0, TAWS_LOG_INFO = 1, TAWS_LOG_WARNING = 2 } taws_log_level;

/* ------------------------------------------------------- opaque handles -- */

/* The engine as one plugin instance sees it (scene, map, logging). */
typedef struct taws_host taws_host;
/* The validated option values of one plugin instance. */
typedef struct taws_options taws_options;
/* Where a failing call writes its message (via taws_host_api.set_error). */
typedef struct taws_error taws_error;

/* --------------------------------------------------------------- batches -- */

typedef struct taws_batch {
  uint32_t struct_size;
  uint32_t dimension;
  uint64_t count;
  const double* const* axes; /* axes[d][i], d < dimension, i < count */
} taws_batch;

/* --------------------------------------------------------------- options -- */

typedef enum taws_option_type {
  TAWS_OPTION_BOOL = 0,
  TAWS_OPTION_INT = 1,
  TAWS_OPTION_REAL = 2,
  TAWS_OPTION_STRING = 3,
  TAWS_OPTION_PATH = 4,      /* a file; relative values are resolved against the scenario file */
  TAWS_OPTION_REAL_LIST = 5, /* numbers; nested lists ([[x, y], ...]) are flattened row by row, and
                                every row must have the shape of the first (ragged lists are refused) */
  TAWS_OPTION_RECORDS = 6    /* a list of records with declared fields (see taws_field_decl) */
} taws_option_type;

/* One field of a record option. Fields are scalars or real lists. */
typedef struct taws_field_decl {
  uint32_t struct_size;
  const char* name;
  taws_option_type type;     /* BOOL, INT, REAL, STRING or REAL_LIST */
  const char* default_value; /* text as in YAML; NULL = required */
  double min_value;          /* inclusive bounds for INT and REAL, and for the length of */
  double max_value;          /* REAL_LIST; min_value == max_value == 0 means unbounded */
  const char* help;
} taws_field_decl;

/*
 * One option a plugin accepts. The host reads scenario values, checks them
 * against the declaration (type, bounds, choices, required) and refuses bad
 * values with a message naming the plugin and the option, before the plugin
 * sees anything. A RECORDS option's value is either an inline list of
 * mappings or {file: PATH, key: KEY}, a list of mappings under KEY in a YAML
 * file (e.g. a ROB-IS object file's `doughnuts`); `default_key` names the key
 * used when only a file is given.
 */
typedef struct taws_option_decl {
  uint32_t struct_size;
  const char* name;
  taws_option_type type;
  const char* default_value; /* text as in YAML; NULL = required */
  double min_value;          /* inclusive bounds for INT and REAL, and for the length of lists */
  double max_value;          /* and record sets; min_value == max_value == 0 means unbounded */
  const char* choices;       /* STRING: allowed values separated by '|', or NULL */
  const char* help;
  /* RECORDS only. */
  const taws_field_decl* fields;
  uint32_t field_count;
  const char* default_key;
} taws_option_decl;

/* --------------------------------------------------------------- the map -- */

typedef struct taws_map_info {
  uint32_t struct_size;
  uint32_t dimension;  /* of the configuration space */
  const double* lower; /* bounds, `dimension` entries */
  const double* upper;
  /* 2-D occupancy maps only (has_grid != 0): */
  uint32_t has_grid;
  uint32_t width; /* cells */
  uint32_t height;
  double resolution; /* metres per cell */
  double origin_x, origin_y, origin_yaw;
  double robot_radius; /* obstacles are inflated by this for motion validity */
} taws_map_info;

/* A grey image registered to the world, read by the host (taws_host_api.read_grid). */
typedef struct taws_grid {
  uint32_t struct_size;
  uint32_t width;
  uint32_t height;
  double resolution;
  double origin_x, origin_y, origin_yaw;
  /* Cell (x, y) with y = 0 the bottom row: occupancy probability in [0, 1]
   * (0 = white/free, 1 = black/occupied, negate applied), or -1 for unknown
   * (a value between the free and occupied thresholds of trinary maps). */
  const float* values;
} taws_grid;

/* ---------------------------------------------------------- scene queries -- */

typedef enum taws_segment_layer {
  /* The robot's collision scene: obstacles inflated by the robot radius,
   * unknown cells blocking unless the scenario frees them. */
  TAWS_LAYER_COLLISION = 0,
  /* Line of sight: only occupied cells block (unknown cells do not), no
   * inflation. For 3-D mesh scenes the meshes themselves. */
  TAWS_LAYER_SIGHT = 1
} taws_segment_layer;

/* Flags of taws_segment_query. */
#define TAWS_SEGMENT_EXEMPT_TARGET_CELL 1u /* the cell holding `to` does not block (SIGHT layer) */
/* One-to-many: `to` holds one configuration (count 1), the target of every
 * segment from[i] -> to[0]; `clear` has from->count entries. Understood by
 * hosts whose taws_host_api covers `status_name` (TAWS_HAS_FIELD); older
 * hosts answer TAWS_STATUS_INVALID_ARGUMENT, as for batches of two sizes. */
#define TAWS_SEGMENT_BROADCAST_TO 2u

typedef struct taws_segment_query {
  uint32_t struct_size;
  uint32_t layer; /* taws_segment_layer */
  uint32_t flags;
  const taws_batch* from; /* same dimension as `to`; same count unless TAWS_SEGMENT_BROADCAST_TO */
  const taws_batch* to;
  uint8_t* clear; /* out: from->count entries, 1 = nothing blocks the segment */
} taws_segment_query;

/* -------------------------------------------------------- option queries -- */

/*
 * One option value or record field, read through taws_host_api.option_get.
 * Unlike the older getters, a failed query describes itself through `error`
 * (when not NULL): the option or field does not exist (the declared names are
 * listed), it has another type than asked, or the record index is out of
 * range. The caller sets struct_size, type, name and, for a field of a
 * RECORDS option, field and index; the host fills the value member of the
 * type (bool_value for BOOL, ...; list_values/list_count for REAL_LIST;
 * string_value for STRING and PATH) and, for a RECORDS option asked with
 * field NULL and type RECORDS, list_count = the number of records. Values
 * live as long as the options handle.
 */
typedef struct taws_option_query {
  uint32_t struct_size;
  uint32_t type;     /* taws_option_type expected */
  const char* name;  /* the option */
  const char* field; /* a field of a RECORDS option, or NULL */
  uint64_t index;    /* the record, when field is set */
  /* out */
  int32_t bool_value;
  int64_t int_value;
  double real_value;
  const char* string_value;
  const double* list_values;
  uint64_t list_count;
  taws_error* error; /* where a failure is described; may be NULL */
} taws_option_query;

/* ------------------------------------------------------------ host API -- */

/* Read access to one option's value; strings and arrays live as long as the
 * taws_options handle (the plugin instance). Fields of RECORDS options are
 * read with the record accessors. */
typedef struct taws_host_api {
  uint32_t struct_size;
  uint32_t abi_version;

  /* Errors and logging. The message is copied; printf-style formatting. */
  void (*set_error)(taws_error* error, const char* format, ...);
  void (*log)(const taws_host* host, taws_log_level level, const char* message);

  /* Options (validated; defaults filled in). */
  taws_status (*option_bool)(const taws_options* options, const char* name, int32_t* out);
  taws_status (*option_int)(const taws_options* options, const char* name, int64_t* out);
  taws_status (*option_real)(const taws_options* options, const char* name, double* out);
  taws_status (*option_string)(const taws_options* options, const char* name, const char** out);
  taws_status (*option_real_list)(const taws_options* options, const char* name, const double** values,
                                  uint64_t* count);
  taws_status (*record_count)(const taws_options* options, const char* name, uint64_t* count);
  taws_status (*record_bool)(const taws_options* options, const char* name, uint64_t index, const char* field,
                             int32_t* out);
  taws_status (*record_int)(const taws_options* options, const char* name, uint64_t index, const char* field,
                            int64_t* out);
  taws_status (*record_real)(const taws_options* options, const char* name, uint64_t index, const char* field,
                             double* out);
  taws_status (*record_string)(const taws_options* options, const char* name, uint64_t index, const char* field,
                               const char** out);
  taws_status (*record_real_list)(const taws_options* options, const char* name, uint64_t index, const char* field,
                                  const double** values, uint64_t* count);

  /* The scene. map_info fills `out` (its struct_size set by the caller). */
  taws_status (*map_info)(const taws_host* host, taws_map_info* out);
  /* Batch segment queries against the loaded scene; UNSUPPORTED when the
   * scene has no such layer (e.g. line of sight in a plugin C-space). */
  taws_status (*segments_clear)(const taws_host* host, const taws_segment_query* query, taws_error* error);
  /* Reads a ROS map_server YAML + PGM pair (path relative to the scenario);
   * the grid stays valid while the host handle does. */
  taws_status (*read_grid)(const taws_host* host, const char* path, taws_grid* out, taws_error* error);

  /* Appended entries: present when struct_size covers them (TAWS_HAS_FIELD). */
  /* Any option or record field, with a message on failure (taws_option_query). */
  taws_status (*option_get)(const taws_options* options, taws_option_query* query);
  /* "TAWS_STATUS_INVALID_ARGUMENT" and so on; "unknown status" for others. A
   * host with this entry also understands TAWS_SEGMENT_BROADCAST_TO. */
  const char* (*status_name)(taws_status status);
} taws_host_api;

/* --------------------------------------- host-evaluated score primitives -- */

/*
 * An optional capability of activity and preference templates, version
 * TAWS_SCORE_PRIMITIVES_VERSION. An instance may declare each of its functions
 * as a composition of geometric primitives that the host evaluates itself:
 * over whole blocks of configurations in vectorised loops on the CPU, and on
 * the GPU when the engine runs on one (falling back to the CPU when the GPU
 * fails). A plugin that does not declare it works exactly as before: its
 * evaluate is called.
 *
 * Declaring. The templates' `score_primitives` entry (appended to
 * taws_activity_template and taws_preference_template; the host reads it only
 * when struct_size covers it and it is set) is called once per instance,
 * after create() and the *_count / *_info calls:
 *
 *   taws_status score_primitives(void* instance,
 *                                const taws_score_primitives** out,
 *                                taws_error* error);
 *
 * It sets *out to a table that stays valid and unchanged as long as the
 * instance, or to NULL when this instance declares nothing (then evaluate is
 * called as always). The host reads and checks the table at once and keeps
 * its own copy. A malformed table is refused then, with one line naming the
 * plugin, the instance, the library, the function and the primitive, e.g.
 *   activity plugin 'ring' (instance 'items', /x/taws_ring.so):
 *   score_primitives: function 2 ('b3'), primitive 0 (annulus): field 'outer'
 *   must be a finite number > 0, got nan
 *
 * evaluate and score_primitives. A template that has score_primitives may
 * leave evaluate NULL; then every instance must declare its functions. Hosts
 * older than the capability refuse a template without evaluate as
 * incomplete, so a plugin that must load there keeps evaluate. When an
 * instance has both, the host may use either, for any batch, and the two
 * must agree bit for bit on the CPU: follow "Arithmetic" below in evaluate,
 * and build it without fused multiply-adds (GCC and clang: -ffp-contract=off;
 * they may contract otherwise when the target has FMA instructions).
 *
 * A function is a list of primitives of three sorts, in any order:
 *   regions  DISC, ANNULUS, SECTOR, POLYGON: the function's region is the
 *            intersection of its regions (every configuration when it has
 *            none);
 *   profile  VALUES, EPSILON, GAUSSIAN, NORMAL_DIP, SMOOTH, at most one: the
 *            value from the configuration's place relative to the region.
 *            Without one the value is 1 inside the region and 0 outside;
 *   gates    LINE_OF_SIGHT, applied after the profile in the order given.
 * Values must stay in range: [0, 1] for activities and soft preferences, 0
 * or 1 for hard preferences (the host refuses parameters that leave it: a
 * hard preference's function takes no profile but VALUES).
 *
 * Arithmetic (what the host computes, and what "bit for bit" means). X and Y
 * are coordinates 0 and 1 of a configuration; other coordinates are ignored,
 * and the space must have at least two. Every operation is IEEE 754 double
 * arithmetic, rounded, in the order written, without fused multiply-adds;
 * sqrt, exp, cos and sin are those of the C library (cos and sin are computed
 * once per primitive on the host). The value is rounded to float once, at the
 * end. pi is the double nearest to pi (M_PI). For a primitive's centre
 * (x, y):
 *   dx = X - x,  dy = Y - y,  d2 = dx*dx + dy*dy,  d = sqrt(d2)
 * and max(a, b) = a < b ? b : a, clamp(v, lo, hi) = v < lo ? lo : (hi < v ? hi : v).
 *
 * Regions; TAWS_PRIMITIVE_OPEN excludes the boundary of a round region:
 *   DISC (x, y, radius)           closed: inside unless s > 0, with
 *                                   s = max(max(0 - d, d - radius), 0) (this s
 *                                   is the distance SMOOTH uses);
 *                                 open: inside iff d2 < radius*radius.
 *   ANNULUS (x, y, inner, outer)  closed: inside unless s > 0, with
 *                                   s = max(max(inner - d, d - outer), 0);
 *                                 open: inside iff (inner <= 0 or
 *                                   d2 > inner*inner) and d2 < outer*outer
 *                                   (inner <= 0: no inner bound; the ROB-IS
 *                                   ring radius - 2 sd < d < radius + 2 sd).
 *   SECTOR (x, y, inner, outer, angle, arclen)
 *                                 the ANNULUS test and, in addition, the
 *                                 bearing from the centre within angle +-
 *                                 arclen/2: dx*ux + dy*uy >= d*c, with
 *                                 ux = cos(angle), uy = sin(angle),
 *                                 c = cos(0.5*arclen), or -2 when
 *                                 0.5*arclen >= pi (the full circle). No atan2,
 *                                 so the test wraps around at +-pi; at the
 *                                 centre (d = 0) every bearing passes.
 *   POLYGON (points, point_count) vertices (points[2k], points[2k+1]),
 *                                 k < point_count >= 3, either orientation,
 *                                 not self-intersecting, nonzero area. Edge k
 *                                 runs from vertex k (x0, y0) to vertex
 *                                 (k + 1) mod point_count (x1, y1); with
 *                                 ex = x1 - x0, ey = y1 - y0, it crosses when
 *                                   (y0 > Y) != (y1 > Y) and
 *                                   X < x0 + (Y - y0) * (ey != 0 ? ex / ey : 0).
 *                                 Inside iff an odd number of edges cross.
 *                                 s = 0 inside, else sqrt of the least
 *                                 qx*qx + qy*qy over the edges, where
 *                                 wx = X - x0, wy = Y - y0,
 *                                 l2 = ex*ex + ey*ey,
 *                                 t = clamp((wx*ex + wy*ey) * (l2 > 0 ? 1 / l2 : 0), 0, 1),
 *                                 qx = wx - t*ex, qy = wy - t*ey.
 *
 * Profiles (in: the configuration is inside the region):
 *   VALUES (inside, outside)      in ? inside : outside (floats as given).
 *                                 A hard preference: inside 0, outside 1.
 *   EPSILON (epsilon)             in ? (float)(1 - epsilon) : 1.
 *   GAUSSIAN (x, y, mean, std_dev, outside)
 *                                 in ? (float)exp(k*u*u) : outside, with
 *                                 u = d - mean, k = -0.5 / (std_dev*std_dev).
 *   NORMAL_DIP (x, y, mean, std_dev, outside)
 *                                 in ? (float)clamp(1 - p*exp(k*u*u), 0, 1)
 *                                 : outside, with u and k as GAUSSIAN and
 *                                 p = 1 / (std_dev*sqrt(2*pi)): one minus the
 *                                 normal density N(d; mean, std_dev), the
 *                                 ROB-IS soft preference.
 *   SMOOTH (epsilon, std_dev)     (float)(1 - epsilon*exp(k*s*s)) everywhere,
 *                                 k as GAUSSIAN, s the distance to the
 *                                 function's one region (exactly one: a DISC,
 *                                 ANNULUS or POLYGON).
 *
 * Gates:
 *   LINE_OF_SIGHT (x, y, outside) where the value so far differs from
 *                                 `outside` and the straight line from (X, Y)
 *                                 to the target (x, y) is blocked, the value
 *                                 becomes `outside` (usually 0). Blocked: the
 *                                 answer of segments_clear on
 *                                 TAWS_LAYER_SIGHT (with
 *                                 TAWS_SEGMENT_EXEMPT_TARGET_CELL when the
 *                                 primitive has TAWS_PRIMITIVE_EXEMPT_TARGET_CELL).
 *                                 Needs a 2-D map scene; refused otherwise.
 *
 * Checks at load (each failure refuses the instance): the version is between
 * 1 and the host's; function_count equals the instance's number of
 * activities or preferences; struct sizes cover version 1 of each struct;
 * every kind is known and every flag defined for its kind; every number the
 * kind reads is finite; DISC radius > 0; ANNULUS and SECTOR outer > 0 and
 * inner < outer; SECTOR arclen > 0; POLYGON at least 3 vertices (at most
 * 2^20) and nonzero area (self-intersection is not checked: the crossing rule
 * then decides); EPSILON and SMOOTH epsilon in [0, 1]; std_dev > 0; at most
 * 256 primitives per function and one profile; SMOOTH with exactly one
 * region, not a SECTOR; values in range for the family; LINE_OF_SIGHT only in
 * a scene with a line-of-sight layer.
 *
 * On the GPU the results are those above exactly, except that the profiles
 * with exp (GAUSSIAN, NORMAL_DIP, SMOOTH) may differ by one float ulp in rare
 * cases (the GPU's exp is not the C library's).
 *
 * Arrays of structs (functions, primitives) are read with the stride of their
 * first element's struct_size, which every element of one array shares (as
 * in a C array of one struct type). A field appended in a later version is
 * read only when struct_size covers it; a table written against an older
 * version of this header means what that version says.
 */
#define TAWS_SCORE_PRIMITIVES_VERSION 1u

typedef enum taws_primitive_kind {
  /* regions */
  TAWS_PRIMITIVE_DISC = 1,
  TAWS_PRIMITIVE_ANNULUS = 2,
  TAWS_PRIMITIVE_SECTOR = 3,
  TAWS_PRIMITIVE_POLYGON = 4,
  /* gates */
  TAWS_PRIMITIVE_LINE_OF_SIGHT = 16,
  /* profiles */
  TAWS_PRIMITIVE_VALUES = 32,
  TAWS_PRIMITIVE_EPSILON = 33,
  TAWS_PRIMITIVE_GAUSSIAN = 34,
  TAWS_PRIMITIVE_NORMAL_DIP = 35,
  TAWS_PRIMITIVE_SMOOTH = 36
} taws_primitive_kind;

/* Flags of taws_primitive. */
#define TAWS_PRIMITIVE_OPEN 1u               /* DISC, ANNULUS, SECTOR: boundary excluded */
#define TAWS_PRIMITIVE_EXEMPT_TARGET_CELL 2u /* LINE_OF_SIGHT: the target's own cell does not block */

/* One primitive. Each kind reads the fields named in its comment and ignores
 * the others (zero them: a C designated initializer does). */
typedef struct taws_primitive {
  uint32_t struct_size;
  uint32_t kind;        /* taws_primitive_kind */
  uint32_t flags;       /* TAWS_PRIMITIVE_* */
  uint32_t point_count; /* POLYGON: vertices in `points` */
  double x, y;          /* centre: DISC, ANNULUS, SECTOR, GAUSSIAN, NORMAL_DIP; target: LINE_OF_SIGHT */
  double radius;        /* DISC, metres */
  double inner, outer;  /* ANNULUS, SECTOR: radii, metres */
  double angle, arclen; /* SECTOR: bearing of the middle (radians from +x, counter-clockwise) and width */
  const double* points; /* POLYGON: x0, y0, x1, y1, ...; lives as long as the table */
  double mean, std_dev; /* GAUSSIAN, NORMAL_DIP: of the distance to (x, y); SMOOTH: std_dev */
  double epsilon;       /* EPSILON, SMOOTH */
  float inside;         /* VALUES */
  float outside;        /* VALUES, GAUSSIAN, NORMAL_DIP; LINE_OF_SIGHT: the value where blocked */
} taws_primitive;

/* One function (activity or preference) of the instance, in the order of
 * its activity_info / preference_info indices. */
typedef struct taws_score_function {
  uint32_t struct_size;
  uint32_t primitive_count;
  const taws_primitive* primitives; /* may be NULL when primitive_count is 0 */
} taws_score_function;

/* The capability's table, as score_primitives hands it over. */
typedef struct taws_score_primitives {
  uint32_t struct_size;
  uint32_t version;        /* TAWS_SCORE_PRIMITIVES_VERSION the table was written for */
  uint64_t function_count; /* = activity_count / preference_count */
  const taws_score_function* functions;
} taws_score_primitives;

/* The entry of the templates: see above. */
typedef taws_status (*taws_score_primitives_fn)(void* instance, const taws_score_primitives** out, taws_error* error);

/* ------------------------------------------------------- drawable shapes -- */

/*
 * An optional capability of activity and preference templates, version
 * TAWS_SHAPES_VERSION: an instance hands the host the geometry behind its
 * functions (a shelf as a segment, a keep-out area as a polygon, a label),
 * which the host draws in the plan SVG (`taws plan --svg`) under the
 * roadmap's scores, and may draw elsewhere later (e.g. ROS markers). Shapes
 * are for people: they never change a value.
 *
 * The templates' `shapes` entry (appended after score_primitives; read only
 * when struct_size covers it and it is set) is called once per instance,
 * after score_primitives:
 *
 *   taws_status shapes(void* instance, const taws_shapes** out, taws_error* error);
 *
 * It sets *out to a table that stays valid while the host reads it, during
 * the call's return (the host copies it at once), or to NULL for none. World
 * coordinates (metres, the map frame); x and y only. Checked at once: a
 * known kind, finite coordinates, radius > 0, polygons of 3 to 2^16
 * vertices, labels with text, at most 2^16 shapes, `function` below the
 * instance's number of functions or TAWS_SHAPE_NO_FUNCTION; a malformed
 * table is refused with one line naming the plugin, instance, library and
 * shape. Arrays are read with the stride of the first element's struct_size.
 */
#define TAWS_SHAPES_VERSION 1u
#define TAWS_SHAPE_NO_FUNCTION 0xffffffffu

typedef enum taws_shape_kind {
  TAWS_SHAPE_POINT = 1,   /* (x0, y0) */
  TAWS_SHAPE_SEGMENT = 2, /* (x0, y0) to (x1, y1) */
  TAWS_SHAPE_POLYGON = 3, /* points[2k], points[2k + 1], k < point_count */
  TAWS_SHAPE_DISC = 4,    /* centre (x0, y0), radius */
  TAWS_SHAPE_LABEL = 5    /* text at (x0, y0) */
} taws_shape_kind;

typedef struct taws_shape {
  uint32_t struct_size;
  uint32_t kind;        /* taws_shape_kind */
  uint32_t function;    /* the activity / preference it shows, or TAWS_SHAPE_NO_FUNCTION */
  uint32_t point_count; /* POLYGON */
  double x0, y0, x1, y1;
  double radius;        /* DISC, metres */
  const double* points; /* POLYGON */
  const char* text;     /* LABEL */
  uint32_t rgba;        /* 0xRRGGBBAA; 0: the host's colour for the function's family */
} taws_shape;

typedef struct taws_shapes {
  uint32_t struct_size;
  uint32_t version; /* TAWS_SHAPES_VERSION the table was written for */
  uint64_t shape_count;
  const taws_shape* shapes;
} taws_shapes;

typedef taws_status (*taws_shapes_fn)(void* instance, const taws_shapes** out, taws_error* error);

/* ----------------------------------------------------- plugin instances -- */

/* Arguments of create(): the instance's validated options and the host. */
typedef struct taws_create_args {
  uint32_t struct_size;
  const taws_host_api* api;
  const taws_host* host;
  const taws_options* options;
  const char* instance_name; /* the scenario's name for this instance */
  taws_error* error;
} taws_create_args;

/* Flags of the template structs. */
#define TAWS_FLAG_SERIAL 1u /* evaluation is not thread-safe; the host serialises calls */

/* One activity instance. Strings live as long as the plugin instance. */
typedef struct taws_activity_info {
  uint32_t struct_size;
  const char* id;   /* unique within the instance, e.g. "dougnut_3" */
  const char* name; /* what a plan calls it, e.g. "inspect dougnut_3" */
  double duration;  /* seconds, >= 0 */
  /* Optional: a representative point of the activity (`dimension` values, e.g.
   * the object inspected), used for drawing; NULL when there is none. */
  const double* anchor;
} taws_activity_info;

typedef struct taws_evaluate_args {
  uint32_t struct_size;
  void* instance;
  const taws_batch* batch;
  uint64_t first; /* evaluate functions first .. first + count - 1 */
  uint64_t count;
  /* out[j * out_stride + i]: function first + j at configuration i. Values:
   * activities in [0, 1]; preferences as their kind says (hard: 0 or 1,
   * soft: [0, 1]); anything else (NaN included) is refused by the host as an
   * error of the plugin, naming the plugin, the instance, the library, the
   * function, its kind and the configuration. */
  float* out;
  uint64_t out_stride;
  taws_error* error;
} taws_evaluate_args;

typedef struct taws_activity_template {
  uint32_t struct_size;
  const char* name; /* e.g. "ring"; unique within the library */
  const char* description;
  const taws_option_decl* options;
  uint32_t option_count;
  uint32_t flags;
  taws_status (*create)(const taws_create_args* args, void** instance);
  void (*destroy)(void* instance);
  taws_status (*activity_count)(void* instance, uint64_t* count, taws_error* error);
  taws_status (*activity_info)(void* instance, uint64_t index, taws_activity_info* out, taws_error* error);
  /* May be NULL when score_primitives is set (see the score primitives above). */
  taws_status (*evaluate)(const taws_evaluate_args* args);
  /* Optional (NULL: none): the instance's functions as host-evaluated primitives. */
  taws_score_primitives_fn score_primitives;
  /* Optional (NULL: none): drawable shapes of the instance (see above). */
  taws_shapes_fn shapes;
} taws_activity_template;

/* The value range of each kind, checked by the host on every value evaluate
 * returns and on the values declared as score primitives. */
typedef enum taws_preference_kind {
  TAWS_PREFERENCE_HARD = 0, /* f is exactly 0 where forbidden (never stop there) or 1 elsewhere */
  TAWS_PREFERENCE_SOFT = 1  /* f in [0, 1]: 1 is neutral, stopping there costs (1 - f) per second */
} taws_preference_kind;

typedef struct taws_preference_info {
  uint32_t struct_size;
  const char* id;
  const char* name;
  uint32_t kind; /* taws_preference_kind */
} taws_preference_info;

typedef struct taws_preference_template {
  uint32_t struct_size;
  const char* name;
  const char* description;
  const taws_option_decl* options;
  uint32_t option_count;
  uint32_t flags;
  taws_status (*create)(const taws_create_args* args, void** instance);
  void (*destroy)(void* instance);
  taws_status (*preference_count)(void* instance, uint64_t* count, taws_error* error);
  taws_status (*preference_info)(void* instance, uint64_t index, taws_preference_info* out, taws_error* error);
  /* May be NULL when score_primitives is set (see the score primitives above). */
  taws_status (*evaluate)(const taws_evaluate_args* args);
  /* Optional (NULL: none): the instance's functions as host-evaluated primitives. */
  taws_score_primitives_fn score_primitives;
  /* Optional (NULL: none): drawable shapes of the instance (see above). */
  taws_shapes_fn shapes;
} taws_preference_template;

/* Arguments of the collision queries. */
typedef struct taws_validity_args {
  uint32_t struct_size;
  void* instance;
  const taws_batch* configs;
  uint8_t* valid; /* out: count entries, 1 = valid */
  taws_error* error;
} taws_validity_args;

typedef struct taws_motion_args {
  uint32_t struct_size;
  void* instance;
  const taws_batch* from; /* same count as `to` */
  const taws_batch* to;
  uint8_t* valid; /* out: 1 = the whole straight motion (endpoints included) is valid */
  taws_error* error;
} taws_motion_args;

typedef struct taws_space_info {
  uint32_t struct_size;
  uint32_t dimension;
  const double* lower; /* sampling bounds; live as long as the instance */
  const double* upper;
} taws_space_info;

typedef struct taws_collision_backend {
  uint32_t struct_size;
  const char* name;
  const char* description;
  const taws_option_decl* options;
  uint32_t option_count;
  uint32_t flags;
  taws_status (*create)(const taws_create_args* args, void** instance);
  void (*destroy)(void* instance);
  taws_status (*space_info)(void* instance, taws_space_info* out, taws_error* error);
  taws_status (*check_points)(const taws_validity_args* args);
  taws_status (*check_motions)(const taws_motion_args* args);
  /* Optional (NULL: Euclidean). out[i] = cost of the motion from[i] -> to[i]. */
  taws_status (*distances)(void* instance, const taws_batch* from, const taws_batch* to, double* out,
                           taws_error* error);
} taws_collision_backend;

/* ------------------------------------------------------------- the library -- */

typedef struct taws_plugin_library {
  uint32_t struct_size;
  uint32_t abi_version; /* TAWS_ABI_VERSION the library was built with */
  const char* name;     /* e.g. "taws-builtin-ring" */
  const char* version;  /* the library's own version text */
  const char* description;
  const taws_activity_template* const* activity_templates;
  uint32_t activity_template_count;
  const taws_preference_template* const* preference_templates;
  uint32_t preference_template_count;
  const taws_collision_backend* const* collision_backends;
  uint32_t collision_backend_count;
} taws_plugin_library;

typedef struct taws_plugin_query {
  uint32_t struct_size;
  uint32_t host_abi_version;
  const taws_host_api* api;
  taws_error* error;
} taws_plugin_query;

/*
 * The one entry point. The plugin checks query->host_abi_version (returning
 * TAWS_STATUS_ABI_MISMATCH with a message when it differs from the version it
 * was built with), keeps `api` if it wants to, and sets *library to a table
 * that stays valid until the library is unloaded. Called once per load.
 */
typedef taws_status (*taws_plugin_entry_fn)(const taws_plugin_query* query, const taws_plugin_library** library);
#define TAWS_PLUGIN_ENTRY_SYMBOL "taws_plugin_entry"

/* Defined by every plugin library (and only there). */
TAWS_PLUGIN_EXPORT taws_status taws_plugin_entry(const taws_plugin_query* query, const taws_plugin_library** library);

#ifdef __cplusplus
}
#endif

#endif /* TAWS_PLUGIN_H */
