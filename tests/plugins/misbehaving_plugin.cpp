// Operations that misbehave on purpose, to test the engine's guards: one throws, one never
// returns a mesh, one fails, one runs until cancelled, one works without a word, one echoes its
// parameters.
#include <delone/plugin.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

const delone_services* services = nullptr;

delone_status run_throw(delone_context*, const char*, const delone_mesh*, size_t, delone_mesh*) {
  throw std::runtime_error("boom");
}

delone_status run_no_mesh(delone_context*, const char*, const delone_mesh*, size_t, delone_mesh*) {
  return DELONE_OK;
}

delone_status run_fail(delone_context* ctx, const char*, const delone_mesh*, size_t, delone_mesh*) {
  return services->set_error(ctx, DELONE_ERROR_OPERATION_FAILED, "test.fail could not do it");
}

// Spins for at most `seconds`, reporting progress every millisecond, until cancelled.
delone_status run_slow(delone_context* ctx, const char* params, const delone_mesh*, size_t, delone_mesh*) {
  double seconds = 10;
  if (const char* p = std::strstr(params, "\"seconds\":")) seconds = std::atof(p + 10);
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (t >= seconds) break;
    if (services->progress(ctx, t / seconds, t < seconds / 2 ? "first half" : "second half"))
      return DELONE_ERROR_CANCELLED;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  services->report_merge(ctx, "{\"spun\": true}");
  return DELONE_OK;
}

// Reports once from a thread of its own (as plugins do from TBB workers), logs from it, then
// works `seconds` without a word or a poll: the host still hears from the run.
delone_status run_silent(delone_context* ctx, const char* params, const delone_mesh*, size_t, delone_mesh*) {
  double seconds = 0.6;
  if (const char* p = std::strstr(params, "\"seconds\":")) seconds = std::atof(p + 10);
  std::thread worker([&] {
    services->progress(ctx, 0.25, "from a worker");
    services->log(ctx, DELONE_LOG_INFO, "logged from a worker");
  });
  worker.join();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  return DELONE_OK;
}

// Returns a copy of the input and puts the normalized parameters in the report.
delone_status run_echo(delone_context* ctx, const char* params, const delone_mesh* inputs, size_t,
                       delone_mesh* output) {
  services->log(ctx, DELONE_LOG_INFO, "echo running");
  services->progress(ctx, 0.5, "echo");
  const std::string report = std::string("{\"echo\": ") + params + "}";
  services->report_merge(ctx, report.c_str());
  return services->mesh_clone(inputs[0], output);
}

// Copies the input and adds a float vertex attribute (_EPSILON) and a uint face attribute
// (_REGION), as remeshing and Voronoi operations will: hosts must carry both.
delone_status run_attributes(delone_context*, const char*, const delone_mesh* inputs, size_t,
                             delone_mesh* output) {
  delone_status s = services->mesh_clone(inputs[0], output);
  if (s != DELONE_OK) return s;
  const size_t nv = services->mesh_vertex_count(*output), nf = services->mesh_triangle_count(*output);
  std::vector<float> eps(nv);
  for (size_t i = 0; i < nv; ++i)
    eps[i] = 0.5f * float(i);
  std::vector<uint32_t> region(nf);
  for (size_t i = 0; i < nf; ++i)
    region[i] = uint32_t(i % 7);
  s = services->mesh_set_attribute(*output, "_EPSILON", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 1,
                                   eps.data(), nv);
  if (s == DELONE_OK && nf)
    s = services->mesh_set_attribute(*output, "_REGION", DELONE_DOMAIN_FACE, DELONE_SCALAR_UINT32, 1,
                                     region.data(), nf);
  return s;
}

constexpr const char* kEmpty = R"({"type": "object", "properties": {}})";
constexpr const char* kSlow = R"({"type": "object", "properties": {
  "seconds": {"type": "number", "default": 10, "minimum": 0, "maximum": 60}}})";
constexpr const char* kSilent = R"({"type": "object", "properties": {
  "seconds": {"type": "number", "default": 0.6, "minimum": 0, "maximum": 60}}})";
constexpr const char* kEcho = R"({"type": "object", "required": ["mode"], "properties": {
  "count": {"type": "integer", "default": 5, "minimum": 1, "maximum": 100},
  "ratio": {"type": "number", "default": 0.5, "exclusiveMinimum": 0, "maximum": 1},
  "flag": {"type": "boolean", "default": false},
  "mode": {"type": "string", "enum": ["fast", "exact"]},
  "weights": {"type": "array", "items": {"type": "number"}, "default": [1, 2]}}})";

const delone_operation_desc operations[] = {
    {sizeof(delone_operation_desc), "test.throw", "Throws", "Throws std::runtime_error.", kEmpty, 0, 1, 1,
     run_throw},
    {sizeof(delone_operation_desc), "test.no_mesh", "No mesh", "Claims a mesh, returns none.", kEmpty,
     DELONE_OP_PRODUCES_MESH, 1, 1, run_no_mesh},
    {sizeof(delone_operation_desc), "test.fail", "Fails", "Fails with a message.", kEmpty, 0, 1, 1, run_fail},
    {sizeof(delone_operation_desc), "test.slow", "Slow", "Runs until cancelled.", kSlow, DELONE_OP_CONCURRENT,
     1, 1, run_slow},
    {sizeof(delone_operation_desc), "test.silent", "Silent", "Works without reporting or polling.", kSilent,
     DELONE_OP_CONCURRENT, 1, 1, run_silent},
    {sizeof(delone_operation_desc), "test.echo", "Echo", "Copies its input.", kEcho,
     DELONE_OP_PRODUCES_MESH | DELONE_OP_CONCURRENT, 1, 1, run_echo},
    {sizeof(delone_operation_desc), "test.attributes", "Attributes",
     "Copies its input with _EPSILON and _REGION.", kEmpty, DELONE_OP_PRODUCES_MESH | DELONE_OP_CONCURRENT, 1,
     1, run_attributes},
};

} // namespace

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  services = s;
  static const delone_plugin_desc desc = {sizeof(delone_plugin_desc),
                                          DELONE_ABI_MAJOR,
                                          DELONE_ABI_MINOR,
                                          "misbehaving",
                                          "0.0.1",
                                          sizeof(operations) / sizeof(operations[0]),
                                          operations};
  return &desc;
}
