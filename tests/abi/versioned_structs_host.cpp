// A host of the C ABI built twice (tests/CMakeLists.txt): against the grown copy of the headers
// with today's libdelone (a host newer than its engine), and against today's headers with an
// engine built from the grown ones (an engine newer than its host). Both load a plugin built
// against the grown plugin.h and one built against today's (misbehaving), list operations,
// read, inspect and write a mesh and run operations with progress; with grown structs the
// engine must leave the field it does not know untouched.
//   delone_versioned_host_* PLUGIN_DIR_GROWN PLUGIN_DIR_TODAY MESH.off SCRATCH_DIR
#include <delone/delone.h>

#include <cstdio>
#include <cstring>
#include <string>

namespace {

int failures = 0;
void expect(bool ok, const std::string& what) {
  if (!ok) {
    ++failures;
    std::fprintf(stderr, "FAILED: %s (last error: %s)\n", what.c_str(), delone_last_error());
  }
}

#ifdef DELONE_GROWN_HEADERS
constexpr uint64_t kSentinel = 0x5A5A5A5A5A5A5A5Aull;
template <class T> void mark(T& s) {
  s.grown_field = kSentinel;
}
template <class T> bool untouched(const T& s) {
  return s.grown_field == kSentinel;
}
#else
template <class T> void mark(T&) {}
template <class T> bool untouched(const T&) {
  return true;
}
#endif

int progress(void* user, double, const char*) {
  ++*static_cast<int*>(user);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s PLUGIN_DIR_GROWN PLUGIN_DIR_TODAY MESH.off SCRATCH_DIR\n", argv[0]);
    return 2;
  }
  delone_engine_options eo;
  delone_engine_options_init(&eo);
  mark(eo);
  eo.flags = DELONE_ENGINE_NO_DEFAULT_PLUGINS;
  eo.plugin_dir = argv[1];
  delone_engine engine = nullptr;
  expect(delone_engine_create(&eo, &engine) == DELONE_OK,
         "engine created with options of size " + std::to_string(sizeof(eo)));
  if (!engine) return 1;
  expect(delone_engine_load_plugins(engine, argv[2]) == DELONE_OK, "today's plugin loaded");

  bool copy = false, count = false, echo = false;
  for (size_t i = 0; i < delone_engine_operation_count(engine); ++i) {
    delone_operation_info info;
    delone_operation_info_init(&info);
    mark(info);
    expect(delone_engine_operation(engine, i, &info) == DELONE_OK, "operation info " + std::to_string(i));
    expect(untouched(info), "operation info's unknown field untouched");
    expect(info.struct_size == sizeof(info), "operation info keeps the caller's struct_size");
    const std::string id = info.id ? info.id : "";
    copy |= id == "grown.copy" && std::strcmp(info.plugin, "grown") == 0 && info.min_inputs == 1;
    count |= id == "grown.count" && info.flags == DELONE_OP_CONCURRENT;
    echo |= id == "test.echo";
  }
  expect(copy && count, "both operations of the grown plugin (its table's stride is its own)");
  expect(echo, "today's plugin's operations");

  delone_io_options io;
  delone_io_options_init(&io);
  mark(io);
  delone_mesh mesh = nullptr;
  expect(delone_mesh_read(argv[3], &io, &mesh) == DELONE_OK, "mesh read with io options");
  if (!mesh) return 1;
  const float q[1] = {1};
  const size_t nv = delone_mesh_vertex_count(mesh);
  std::string values(nv * sizeof(float), '\0');
  std::memcpy(values.data(), q, sizeof(float));
  expect(delone_mesh_set_attribute(mesh, "_q", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 1, values.data(),
                                   nv) == DELONE_OK,
         "attribute set");
  delone_attribute_info ai;
  delone_attribute_info_init(&ai);
  mark(ai);
  expect(delone_mesh_find_attribute(mesh, "_q", DELONE_DOMAIN_VERTEX, &ai) == DELONE_OK && ai.count == nv &&
             ai.components == 1,
         "attribute info");
  expect(untouched(ai), "attribute info's unknown field untouched");

  int calls = 0;
  delone_run_options ro;
  delone_run_options_init(&ro);
  mark(ro);
  ro.progress = progress;
  ro.user = &calls;
  for (const char* op : {"grown.copy", "test.echo"}) {
    delone_mesh out = nullptr;
    delone_report report = nullptr;
    const char* params = std::strcmp(op, "test.echo") == 0 ? R"({"mode": "fast"})" : "{}";
    expect(delone_run(engine, op, params, &mesh, 1, &out, &ro, &report) == DELONE_OK,
           std::string("run ") + op);
    expect(out && delone_mesh_vertex_count(out) == nv, std::string(op) + " copied the mesh");
    delone_report_destroy(report);
    if (out) {
      const std::string path = std::string(argv[4]) + "/versioned_" + (op + 5) + ".off";
      expect(delone_mesh_write(out, path.c_str(), &io) == DELONE_OK, "mesh written with io options");
      delone_mesh_destroy(out);
    }
  }
  delone_report report = nullptr;
  expect(delone_run(engine, "grown.count", "{}", &mesh, 1, nullptr, &ro, &report) == DELONE_OK,
         "run grown.count");
  expect(report &&
             std::strstr(delone_report_json(report), ("\"grown_vertices\": " + std::to_string(nv)).c_str()),
         "grown.count's report");
  delone_report_destroy(report);
  expect(calls > 0, "progress reached the host");
  expect(untouched(ro) && untouched(io) && untouched(eo), "input structs not written");

  delone_mesh_destroy(mesh);
  delone_engine_destroy(engine);
  if (failures == 0) std::printf("versioned structs: all checks passed (%zu-byte run options)\n", sizeof(ro));
  return failures == 0 ? 0 : 1;
}
