/* delone.h - the host-facing C ABI of the Delone mesh processing engine.
 *
 * C99, no C++ types. Every function returns a delone_status (or a plain value where it
 * cannot fail); none throws. On failure the message is readable with delone_last_error()
 * (thread-local, valid until the next failing call on the same thread).
 *
 * Ownership: whatever the engine allocates for a caller, the caller frees with the matching
 * delone_*_destroy() or delone_free(). Strings returned as `const char*` belong to the handle
 * they came from and stay valid until that handle is destroyed or mutated.
 *
 * Versioning: every struct a caller fills starts with `struct_size` (set it to sizeof, or
 * call its delone_*_init()), so structs can grow at the end without breaking old callers.
 * Published structs and function tables are only ever appended to. The engine accepts any
 * struct_size from the struct's 1.0 size (DELONE_*_SIZE_1_0) up: it reads only the fields a
 * caller's size holds (later ones take their defaults) and writes only those, so a host built
 * against an older or a newer header works with this engine. DELONE_ABI_MAJOR changes only
 * when that rule is broken.
 *
 * Thread safety: an engine may be shared by threads once plugins are loaded; runs on
 * different meshes may proceed concurrently. A mesh must not be mutated while another thread
 * reads it. delone_job_cancel() may be called from any thread, or a signal handler.
 */
#ifndef DELONE_H
#define DELONE_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32)
#define DELONE_API __declspec(dllimport)
#elif defined(__GNUC__)
#define DELONE_API __attribute__((visibility("default")))
#else
#define DELONE_API
#endif

/* ---- versions -------------------------------------------------------------------------- */

#define DELONE_ABI_MAJOR 1
#define DELONE_ABI_MINOR 1
#define DELONE_ABI_VERSION ((DELONE_ABI_MAJOR << 16) | DELONE_ABI_MINOR)

/* The ABI the loaded library implements, as (major << 16) | minor. A host compiled against
 * DELONE_ABI_MAJOR should refuse a library whose major differs. */
DELONE_API uint32_t delone_abi_version(void);

/* ---- status and errors ----------------------------------------------------------------- */

typedef enum delone_status {
  DELONE_OK = 0,
  DELONE_ERROR_INVALID_ARGUMENT = 1, /* a null handle, a bad size, a bad parameter value */
  DELONE_ERROR_BAD_INPUT = 2,        /* malformed file or mesh (NaN, out-of-range index, ...) */
  DELONE_ERROR_NOT_FOUND = 3,        /* unknown operation, attribute, file or plugin folder */
  DELONE_ERROR_UNSUPPORTED = 4,      /* a format feature or extension not supported */
  DELONE_ERROR_IO = 5,               /* reading or writing a file failed */
  DELONE_ERROR_ABI_MISMATCH = 6,     /* a plugin built for another ABI major */
  DELONE_ERROR_OPERATION_FAILED = 7, /* the operation ran and could not produce a result */
  DELONE_ERROR_CANCELLED = 8,        /* a progress callback or delone_job_cancel() stopped it */
  DELONE_ERROR_OUT_OF_MEMORY = 9,
  DELONE_ERROR_INTERNAL = 10 /* a bug: an exception escaped a plugin or the engine */
} delone_status;

/* Message of the last failure on this thread ("" if none). Valid until the next failing
 * call on this thread. */
DELONE_API const char* delone_last_error(void);

/* A static name for a status, e.g. "bad input". */
DELONE_API const char* delone_status_name(delone_status status);

/* Frees memory the engine allocated for the caller (strings from *_json functions). */
DELONE_API void delone_free(void* pointer);

/* ---- meshes ---------------------------------------------------------------------------- */

/* A mesh: double positions, uint32 triangles (none: a point set), and named per-vertex or
 * per-face attributes. glTF names are used for the usual ones: "NORMAL" (float x3),
 * "TEXCOORD_0" (float x2), "COLOR_0" (float x3 or x4), custom ones start with '_'. */
typedef struct delone_mesh_t* delone_mesh;

typedef enum delone_domain { DELONE_DOMAIN_VERTEX = 0, DELONE_DOMAIN_FACE = 1 } delone_domain;

typedef enum delone_scalar {
  DELONE_SCALAR_FLOAT32 = 0, /* 1 to 4 components */
  DELONE_SCALAR_UINT32 = 1   /* 1 to 4 components; region ids, labels */
} delone_scalar;

DELONE_API delone_status delone_mesh_create(delone_mesh* out);
DELONE_API void delone_mesh_destroy(delone_mesh mesh); /* null is a no-op */
DELONE_API delone_status delone_mesh_clone(delone_mesh mesh, delone_mesh* out);

DELONE_API size_t delone_mesh_vertex_count(delone_mesh mesh);
DELONE_API size_t delone_mesh_triangle_count(delone_mesh mesh);

/* Replaces the positions (3 doubles per vertex). Attributes on vertices whose count no
 * longer matches are dropped; triangles referring past the new count make it fail. NaN or
 * infinite coordinates are rejected with DELONE_ERROR_BAD_INPUT. */
DELONE_API delone_status delone_mesh_set_positions(delone_mesh mesh, const double* xyz, size_t vertex_count);
/* Copies positions into `xyz`, which holds `capacity` vertices (3 doubles each). */
DELONE_API delone_status delone_mesh_get_positions(delone_mesh mesh, double* xyz, size_t capacity);
/* Replaces the triangles (3 indices each); every index must be below the vertex count.
 * Zero triangles makes the mesh a point set. Face attributes are dropped. */
DELONE_API delone_status delone_mesh_set_triangles(delone_mesh mesh, const uint32_t* indices,
                                                   size_t triangle_count);
DELONE_API delone_status delone_mesh_get_triangles(delone_mesh mesh, uint32_t* indices, size_t capacity);

typedef struct delone_attribute_info {
  uint32_t struct_size; /* set by the caller to sizeof(delone_attribute_info) */
  const char* name;     /* owned by the mesh, valid until it is mutated */
  delone_domain domain;
  delone_scalar scalar;
  uint32_t components; /* 1..4 */
  size_t count;        /* elements (vertices or faces) */
} delone_attribute_info;
#define DELONE_ATTRIBUTE_INFO_SIZE_1_0                                                                       \
  (offsetof(delone_attribute_info, count) + sizeof(((delone_attribute_info*)0)->count))
static inline void delone_attribute_info_init(delone_attribute_info* s) {
  memset(s, 0, sizeof *s);
  s->struct_size = (uint32_t)sizeof(delone_attribute_info);
}

DELONE_API size_t delone_mesh_attribute_count(delone_mesh mesh);
DELONE_API delone_status delone_mesh_attribute_info(delone_mesh mesh, size_t index,
                                                    delone_attribute_info* info);
/* Finds an attribute by name and domain; DELONE_ERROR_NOT_FOUND if absent. */
DELONE_API delone_status delone_mesh_find_attribute(delone_mesh mesh, const char* name, delone_domain domain,
                                                    delone_attribute_info* info);
/* Sets (adds or replaces) an attribute. `count` must equal the vertex or face count. The
 * data (count * components scalars) is copied. */
DELONE_API delone_status delone_mesh_set_attribute(delone_mesh mesh, const char* name, delone_domain domain,
                                                   delone_scalar scalar, uint32_t components,
                                                   const void* data, size_t count);
/* Copies an attribute into `data`, which holds `capacity_bytes` bytes. */
DELONE_API delone_status delone_mesh_get_attribute(delone_mesh mesh, const char* name, delone_domain domain,
                                                   void* data, size_t capacity_bytes);
DELONE_API delone_status delone_mesh_remove_attribute(delone_mesh mesh, const char* name,
                                                      delone_domain domain);

/* ---- files ----------------------------------------------------------------------------- */

/* Formats by extension (case-insensitive): .gltf .glb .obj .ply .off .stl .xyz; `format`
 * overrides the extension with one of those names (without the dot). */
typedef struct delone_io_options {
  uint32_t struct_size; /* sizeof(delone_io_options) */
  const char* format;   /* null: from the extension */
  uint32_t flags;       /* DELONE_IO_* */
} delone_io_options;
#define DELONE_IO_OPTIONS_SIZE_1_0                                                                           \
  (offsetof(delone_io_options, flags) + sizeof(((delone_io_options*)0)->flags))
static inline void delone_io_options_init(delone_io_options* s) {
  memset(s, 0, sizeof *s);
  s->struct_size = (uint32_t)sizeof(delone_io_options);
}

#define DELONE_IO_KEEP_LOCAL 0x1u /* glTF read: do not apply node transforms */
#define DELONE_IO_ASCII 0x2u      /* PLY/STL write: ASCII instead of binary */
#define DELONE_IO_EMBED 0x4u      /* .gltf write: buffers as data URIs (default: a .bin file) */

/* Reads a mesh. glTF: every TRIANGLES primitive of every mesh in the default scene, in world
 * space; POINTS primitives are read as a point set when the file has no triangles. */
DELONE_API delone_status delone_mesh_read(const char* path, const delone_io_options* options,
                                          delone_mesh* out);
/* Writes a mesh atomically: to a temporary file in the same folder, then renamed, so `path`
 * is either the old file or the complete new one. */
DELONE_API delone_status delone_mesh_write(delone_mesh mesh, const char* path,
                                           const delone_io_options* options);

/* ---- engine, plugins, operations ------------------------------------------------------- */

typedef struct delone_engine_t* delone_engine;

typedef struct delone_engine_options {
  uint32_t struct_size;   /* sizeof(delone_engine_options) */
  uint32_t flags;         /* DELONE_ENGINE_* */
  const char* plugin_dir; /* extra folder searched first; may be null */
} delone_engine_options;
#define DELONE_ENGINE_OPTIONS_SIZE_1_0                                                                       \
  (offsetof(delone_engine_options, plugin_dir) + sizeof(((delone_engine_options*)0)->plugin_dir))
static inline void delone_engine_options_init(delone_engine_options* s) {
  memset(s, 0, sizeof *s);
  s->struct_size = (uint32_t)sizeof(delone_engine_options);
}

/* Do not load the plugins installed beside the library nor those in DELONE_PLUGIN_PATH. */
#define DELONE_ENGINE_NO_DEFAULT_PLUGINS 0x1u

/* Creates an engine and loads plugins from: options->plugin_dir, then the colon-separated
 * folders of DELONE_PLUGIN_PATH, then <libdir>/delone/plugins beside libdelone. A plugin that
 * fails to load is skipped and named in delone_engine_load_log(). `options` may be null. */
DELONE_API delone_status delone_engine_create(const delone_engine_options* options, delone_engine* out);
DELONE_API void delone_engine_destroy(delone_engine engine);

/* Loads one plugin file, or every lib*.so in a folder. Fails with DELONE_ERROR_NOT_FOUND for a
 * missing path and DELONE_ERROR_ABI_MISMATCH for a plugin of another ABI major (the message
 * names both versions). Not thread-safe with concurrent runs. */
DELONE_API delone_status delone_engine_load_plugins(delone_engine engine, const char* path);
/* What plugin loading did, one line per plugin tried (owned by the engine). */
DELONE_API const char* delone_engine_load_log(delone_engine engine);

#define DELONE_OP_CONCURRENT 0x1u      /* may run concurrently with itself */
#define DELONE_OP_NEEDS_TRIANGLES 0x2u /* the first input must have triangles */
#define DELONE_OP_PRODUCES_MESH 0x4u   /* writes an output mesh (else only a report) */

typedef struct delone_operation_info {
  uint32_t struct_size;    /* sizeof(delone_operation_info) */
  const char* id;          /* "remesh.enet" */
  const char* title;       /* "Epsilon-net remesh" */
  const char* description; /* one paragraph */
  const char* schema_json; /* JSON Schema of the parameters (an object schema) */
  const char* plugin;      /* name of the plugin that provides it */
  uint32_t flags;          /* DELONE_OP_* */
  uint32_t min_inputs;     /* meshes it takes */
  uint32_t max_inputs;
} delone_operation_info;
#define DELONE_OPERATION_INFO_SIZE_1_0                                                                       \
  (offsetof(delone_operation_info, max_inputs) + sizeof(((delone_operation_info*)0)->max_inputs))
static inline void delone_operation_info_init(delone_operation_info* s) {
  memset(s, 0, sizeof *s);
  s->struct_size = (uint32_t)sizeof(delone_operation_info);
}

DELONE_API size_t delone_engine_operation_count(delone_engine engine);
DELONE_API delone_status delone_engine_operation(delone_engine engine, size_t index,
                                                 delone_operation_info* info);
DELONE_API delone_status delone_engine_find_operation(delone_engine engine, const char* id,
                                                      delone_operation_info* info);

/* Validates `params_json` (an object, or null for {}) against the operation's schema and
 * returns, in *normalized (free with delone_free), the object with every default filled in.
 * A wrong type, a value out of range or not in the enum, a missing required key or an
 * unknown key fails with DELONE_ERROR_INVALID_ARGUMENT and a message naming the key. */
DELONE_API delone_status delone_validate_params(delone_engine engine, const char* op_id,
                                                const char* params_json, char** normalized);

/* ---- jobs and runs --------------------------------------------------------------------- */

/* A job carries a cancellation flag that any thread (or a signal handler) may set. */
typedef struct delone_job_t* delone_job;
DELONE_API delone_status delone_job_create(delone_job* out);
DELONE_API void delone_job_cancel(delone_job job); /* async-signal-safe */
DELONE_API int delone_job_cancelled(delone_job job);
DELONE_API void delone_job_destroy(delone_job job);

/* Called on the thread that called delone_run (the operation itself runs on another while a
 * host callback is set), at least every 100 ms until the run returns. Return non-zero to
 * cancel. `stage` names the stage. */
typedef int (*delone_progress_fn)(void* user, double fraction, const char* stage);

typedef enum delone_log_level {
  DELONE_LOG_DEBUG = 0,
  DELONE_LOG_INFO = 1,
  DELONE_LOG_WARNING = 2,
  DELONE_LOG_ERROR = 3
} delone_log_level;
/* Called on the thread that called delone_run too, in order with the progress calls. */
typedef void (*delone_log_fn)(void* user, delone_log_level level, const char* message);

typedef struct delone_run_options {
  uint32_t struct_size;        /* sizeof(delone_run_options) */
  delone_progress_fn progress; /* may be null */
  delone_log_fn log;           /* may be null */
  void* user;                  /* passed to both */
  delone_job job;              /* may be null; lets another thread cancel */
} delone_run_options;
#define DELONE_RUN_OPTIONS_SIZE_1_0                                                                          \
  (offsetof(delone_run_options, job) + sizeof(((delone_run_options*)0)->job))
static inline void delone_run_options_init(delone_run_options* s) {
  memset(s, 0, sizeof *s);
  s->struct_size = (uint32_t)sizeof(delone_run_options);
}

/* The result of a run: a JSON object with at least "operation", "status", "message",
 * "params" (normalized), "timings" (seconds per stage) and what the operation measured. */
typedef struct delone_report_t* delone_report;
DELONE_API const char* delone_report_json(delone_report report);
DELONE_API delone_status delone_report_status(delone_report report);
/* The run's message: "" on success, else why it failed (the same text as delone_last_error()
 * right after the run, but owned by the report and valid until it is destroyed). */
DELONE_API const char* delone_report_message(delone_report report);
DELONE_API void delone_report_destroy(delone_report report);

/* Runs an operation on `input_count` input meshes (see min_inputs/max_inputs). On success,
 * if the operation produces a mesh and `output` is not null, *output is a new mesh the caller
 * destroys. A report is returned in *report (if not null) whether the run succeeded or not;
 * the caller destroys it. Parameters are validated first. Inputs are not modified. */
DELONE_API delone_status delone_run(delone_engine engine, const char* op_id, const char* params_json,
                                    const delone_mesh* inputs, size_t input_count, delone_mesh* output,
                                    const delone_run_options* options, delone_report* report);

#ifdef __cplusplus
}
#endif

#endif /* DELONE_H */
