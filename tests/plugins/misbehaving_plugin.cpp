// Operations that misbehave on purpose, to test the engine's guards: one throws, one never
// returns a mesh, one fails, one runs until cancelled, one echoes its parameters.
#include <delone/plugin.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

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

// Returns a copy of the input and puts the normalized parameters in the report.
delone_status run_echo(delone_context* ctx, const char* params, const delone_mesh* inputs, size_t,
                       delone_mesh* output) {
  services->log(ctx, DELONE_LOG_INFO, "echo running");
  services->progress(ctx, 0.5, "echo");
  const std::string report = std::string("{\"echo\": ") + params + "}";
  services->report_merge(ctx, report.c_str());
  return services->mesh_clone(inputs[0], output);
}

constexpr const char* kEmpty = R"({"type": "object", "properties": {}})";
constexpr const char* kSlow = R"({"type": "object", "properties": {
  "seconds": {"type": "number", "default": 10, "minimum": 0, "maximum": 60}}})";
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
    {sizeof(delone_operation_desc), "test.echo", "Echo", "Copies its input.", kEcho,
     DELONE_OP_PRODUCES_MESH | DELONE_OP_CONCURRENT, 1, 1, run_echo},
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
