/* plugin.h - the plugin-facing C ABI of Delone.
 *
 * A plugin is a shared library exporting exactly one symbol, delone_plugin_entry. The engine
 * calls it once with its service table (engine functions the plugin may call: mesh access,
 * progress, logging, the surface oracle) and receives the plugin's operation table.
 *
 * Both tables are versioned: `struct_size` first, and fields are only ever appended
 * (SQLite's rule for sqlite3_api_routines). A plugin checks `services->struct_size` before
 * using a field added after the ABI minor it was built for. The engine refuses a plugin whose
 * `abi_major` differs from its own, naming both versions.
 *
 * No exception may leave a plugin function: catch everything and return a status with a
 * message set through services->set_error.
 */
#ifndef DELONE_PLUGIN_H
#define DELONE_PLUGIN_H

#include "delone.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Per-run context: progress, cancellation, log, report and error for one delone_run. */
typedef struct delone_context_t delone_context;

/* The surface oracle: an Embree scene over a triangle mesh, built once per mesh and shared.
 * Embree works in single precision: hit points and closest points are refined in double
 * precision on the triangle Embree reports, so a returned point lies on that triangle within
 * about 1e-12 of the bounding-box diagonal (see engine/README.md); the choice of triangle near edges and the
 * existence of grazing hits are only as exact as float (about 1e-6 relative). */
typedef struct delone_oracle_t delone_oracle;

typedef struct delone_hit {
  double t;          /* parameter along the segment/ray; segments in [0, 1] */
  double point[3];   /* hit point, refined in double */
  uint32_t triangle; /* triangle index in the mesh, UINT32_MAX for a miss */
  uint32_t reserved;
} delone_hit;

typedef struct delone_closest {
  double point[3];   /* closest point on the surface */
  double distance;   /* Euclidean distance to it */
  uint32_t triangle; /* triangle it lies on */
  uint32_t reserved;
} delone_closest;

typedef struct delone_services {
  uint32_t struct_size; /* sizeof(delone_services) of the engine */
  uint32_t abi_major;
  uint32_t abi_minor;

  /* meshes (the same contracts as in delone.h) */
  delone_status (*mesh_create)(delone_mesh* out);
  void (*mesh_destroy)(delone_mesh mesh);
  delone_status (*mesh_clone)(delone_mesh mesh, delone_mesh* out);
  size_t (*mesh_vertex_count)(delone_mesh mesh);
  size_t (*mesh_triangle_count)(delone_mesh mesh);
  delone_status (*mesh_set_positions)(delone_mesh mesh, const double* xyz, size_t n);
  delone_status (*mesh_get_positions)(delone_mesh mesh, double* xyz, size_t capacity);
  delone_status (*mesh_set_triangles)(delone_mesh mesh, const uint32_t* indices, size_t n);
  delone_status (*mesh_get_triangles)(delone_mesh mesh, uint32_t* indices, size_t capacity);
  size_t (*mesh_attribute_count)(delone_mesh mesh);
  delone_status (*mesh_attribute_info)(delone_mesh mesh, size_t index, delone_attribute_info* info);
  delone_status (*mesh_find_attribute)(delone_mesh mesh, const char* name, delone_domain domain,
                                       delone_attribute_info* info);
  delone_status (*mesh_set_attribute)(delone_mesh mesh, const char* name, delone_domain domain,
                                      delone_scalar scalar, uint32_t components, const void* data,
                                      size_t count);
  delone_status (*mesh_get_attribute)(delone_mesh mesh, const char* name, delone_domain domain, void* data,
                                      size_t capacity_bytes);
  delone_status (*mesh_read)(const char* path, const delone_io_options* options, delone_mesh* out);

  /* run context: progress returns non-zero when the run must stop (cancelled) */
  int (*progress)(delone_context* ctx, double fraction, const char* stage);
  int (*cancelled)(delone_context* ctx);
  void (*log)(delone_context* ctx, delone_log_level level, const char* message);
  /* Records the duration of a stage in the report's "timings". */
  void (*stage_time)(delone_context* ctx, const char* stage, double seconds);
  /* Merges a JSON object into the report (keys of the object become report keys). */
  delone_status (*report_merge)(delone_context* ctx, const char* json_object);
  /* Sets the message the run fails with; returns `status` for `return set_error(...)`. */
  delone_status (*set_error)(delone_context* ctx, delone_status status, const char* message);

  /* the surface oracle over a triangle mesh; acquire/release are reference counted and the
   * scene is cached on the mesh until it is mutated */
  delone_status (*oracle_acquire)(delone_context* ctx, delone_mesh mesh, delone_oracle** out);
  void (*oracle_release)(delone_oracle* oracle);
  /* First hit along each segment from[i] to to[i] (6 doubles per segment: from, to). */
  delone_status (*oracle_segments)(delone_oracle* oracle, const double* segments, size_t n, delone_hit* hits);
  /* First hit of each ray (origin, direction: 6 doubles) with t in [0, t_max]. */
  delone_status (*oracle_rays)(delone_oracle* oracle, const double* rays, size_t n, double t_max,
                               delone_hit* hits);
  /* Closest point on the surface to each of n points (3 doubles each). */
  delone_status (*oracle_closest)(delone_oracle* oracle, const double* points, size_t n, delone_closest* out);
  /* 1 inside, 0 outside, for a closed, consistently oriented mesh: a non-zero winding number
   * along three rays, the majority deciding (which copes with rays grazing edges). Where the
   * mesh's parts overlap, inside is their union. (Before 1.1's later builds: the parity of
   * crossings, the same answer for meshes that do not intersect themselves.) */
  delone_status (*oracle_inside)(delone_oracle* oracle, const double* points, size_t n, uint8_t* inside);

  /* ---- ABI 1.1 ---- appended: check struct_size >= DELONE_SERVICES_SIZE_1_1 before use */
  /* The message of the last failing service call on the calling thread ("" if none), so a
   * plugin's error can name the engine's cause. Valid until that thread's next failing call. */
  const char* (*last_error)(void);
} delone_services;

/* The size of delone_services as each ABI minor published it: a plugin requires the size of
 * the minor whose entries it uses, so it keeps working with every later engine. */
#define DELONE_SERVICES_SIZE_1_0 offsetof(delone_services, last_error)
#define DELONE_SERVICES_SIZE_1_1 (offsetof(delone_services, last_error) + sizeof(void*))

/* Runs one operation. `params_json` has been validated and normalized (defaults filled).
 * On success with DELONE_OP_PRODUCES_MESH, *output is a mesh made with services->mesh_create. */
typedef delone_status (*delone_operation_fn)(delone_context* ctx, const char* params_json,
                                             const delone_mesh* inputs, size_t input_count,
                                             delone_mesh* output);

typedef struct delone_operation_desc {
  uint32_t struct_size; /* sizeof(delone_operation_desc) */
  const char* id;
  const char* title;
  const char* description;
  const char* schema_json;
  uint32_t flags; /* DELONE_OP_* */
  uint32_t min_inputs;
  uint32_t max_inputs;
  delone_operation_fn run;
} delone_operation_desc;
#define DELONE_OPERATION_DESC_SIZE_1_0                                                                       \
  (offsetof(delone_operation_desc, run) + sizeof(((delone_operation_desc*)0)->run))

typedef struct delone_plugin_desc {
  uint32_t struct_size; /* sizeof(delone_plugin_desc) */
  uint32_t abi_major;   /* DELONE_ABI_MAJOR the plugin was built with */
  uint32_t abi_minor;
  const char* name;    /* "measure" */
  const char* version; /* "0.1.0" */
  size_t operation_count;
  const delone_operation_desc* operations;
} delone_plugin_desc;
/* The 1.0 sizes, the least the engine accepts. `operations` is an array of elements of
 * operations[0].struct_size bytes each (the plugin's sizeof(delone_operation_desc)). */
#define DELONE_PLUGIN_DESC_SIZE_1_0                                                                          \
  (offsetof(delone_plugin_desc, operations) + sizeof(((delone_plugin_desc*)0)->operations))

#if defined(__GNUC__)
#define DELONE_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define DELONE_PLUGIN_EXPORT
#endif

#define DELONE_PLUGIN_ENTRY_NAME "delone_plugin_entry"
typedef const delone_plugin_desc* (*delone_plugin_entry_fn)(const delone_services* services);

/* Every plugin defines this (and exports nothing else). Returns null if it cannot work with
 * these services; the engine then reports the plugin as refused. */
DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* services);

#ifdef __cplusplus
}
#endif

#endif /* DELONE_PLUGIN_H */
