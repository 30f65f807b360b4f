/* A C99 host: includes only delone.h and drives the ABI end to end. Exits non-zero with a
 * message on the first failed check. */
#include <delone/delone.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;
#define CHECK(cond)                                                                                          \
  do {                                                                                                       \
    if (!(cond)) {                                                                                           \
      fprintf(stderr, "%s:%d: check failed: %s (last error: %s)\n", __FILE__, __LINE__, #cond,               \
              delone_last_error());                                                                          \
      ++failures;                                                                                            \
    }                                                                                                        \
  } while (0)

static int progress_calls = 0;
static int on_progress(void* user, double fraction, const char* stage) {
  (void)user;
  (void)stage;
  CHECK(fraction >= 0.0 && fraction <= 1.0);
  ++progress_calls;
  return 0;
}

int main(int argc, char** argv) {
  delone_engine engine = NULL;
  delone_mesh mesh = NULL, tetra = NULL;
  delone_report report = NULL;
  delone_operation_info info;
  delone_run_options options;
  size_t i, n;
  char* normalized = NULL;
  const double positions[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint32_t triangles[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  double back[12];

  if (argc < 2) {
    fprintf(stderr, "usage: %s MESH\n", argv[0]);
    return 2;
  }
  CHECK((delone_abi_version() >> 16) == DELONE_ABI_MAJOR);
  CHECK(delone_engine_create(NULL, &engine) == DELONE_OK);
  n = delone_engine_operation_count(engine);
  CHECK(n >= 2);
  for (i = 0; i < n; ++i) {
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    CHECK(delone_engine_operation(engine, i, &info) == DELONE_OK);
    CHECK(info.id != NULL && info.schema_json != NULL && info.schema_json[0] == '{');
  }
  info.struct_size = 4; /* too small: refused, not overrun */
  CHECK(delone_engine_operation(engine, 0, &info) == DELONE_ERROR_INVALID_ARGUMENT);

  /* A tetrahedron built by hand, measured. */
  CHECK(delone_mesh_create(&tetra) == DELONE_OK);
  CHECK(delone_mesh_set_positions(tetra, positions, 4) == DELONE_OK);
  CHECK(delone_mesh_set_triangles(tetra, triangles, 4) == DELONE_OK);
  CHECK(delone_mesh_get_positions(tetra, back, 4) == DELONE_OK);
  CHECK(memcmp(back, positions, sizeof back) == 0);
  memset(&options, 0, sizeof options);
  options.struct_size = sizeof options;
  options.progress = on_progress;
  CHECK(delone_run(engine, "measure.quality", "{}", &tetra, 1, NULL, &options, &report) == DELONE_OK);
  CHECK(report != NULL && strstr(delone_report_json(report), "\"genus\": 0") != NULL);
  CHECK(strstr(delone_report_json(report), "\"euler_characteristic\": 2") != NULL);
  CHECK(progress_calls > 0);
  delone_report_destroy(report);

  /* A real mesh from a file, Hausdorff to itself. */
  CHECK(delone_mesh_read(argv[1], NULL, &mesh) == DELONE_OK);
  CHECK(delone_mesh_triangle_count(mesh) > 1000);
  {
    delone_mesh pair[2];
    pair[0] = mesh;
    pair[1] = mesh;
    CHECK(delone_run(engine, "measure.hausdorff", "{\"samples\": 1000}", pair, 2, NULL, NULL, &report) ==
          DELONE_OK);
    CHECK(strstr(delone_report_json(report), "\"hausdorff\"") != NULL);
    delone_report_destroy(report);
  }

  /* Errors come back as statuses with messages, and a report still describes the failure. */
  CHECK(delone_run(engine, "measure.quality", "{\"bogus\": 1}", &tetra, 1, NULL, NULL, &report) ==
        DELONE_ERROR_INVALID_ARGUMENT);
  CHECK(strcmp(delone_last_error(), "unknown parameter 'bogus' for 'measure.quality' (known: none)") == 0);
  CHECK(delone_report_status(report) == DELONE_ERROR_INVALID_ARGUMENT);
  CHECK(strcmp(delone_report_message(report), delone_last_error()) == 0);
  delone_report_destroy(report);
  CHECK(delone_validate_params(engine, "measure.hausdorff", "{\"samples\": 10}", &normalized) == DELONE_OK);
  CHECK(strstr(normalized, "\"seed\":1") != NULL);
  delone_free(normalized);
  CHECK(delone_run(engine, "no.such", "{}", &tetra, 1, NULL, NULL, NULL) == DELONE_ERROR_NOT_FOUND);
  CHECK(delone_mesh_read("/nonexistent.off", NULL, &mesh) == DELONE_ERROR_NOT_FOUND);
  CHECK(mesh != NULL); /* the failed read left the earlier handle alone */

  delone_mesh_destroy(mesh);
  delone_mesh_destroy(tetra);
  delone_engine_destroy(engine);
  if (failures)
    fprintf(stderr, "%d check(s) failed\n", failures);
  else
    printf("abi.c99: all checks passed\n");
  return failures ? 1 : 0;
}
