// Operations that fail the way real plugins do in the field, for the batch converter's tests:
// one crashes the process, one hangs without looking at cancellation, one eats memory until
// an allocation fails, and one copies its input slowly (so a batch can be killed mid-way).
#include <delone/plugin.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

const delone_services* services = nullptr;

double number_param(const char* params, const char* key, double fallback) {
  const std::string k = std::string("\"") + key + "\":";
  const char* p = std::strstr(params, k.c_str());
  return p ? std::atof(p + k.size()) : fallback;
}

delone_status run_crash(delone_context* ctx, const char*, const delone_mesh*, size_t, delone_mesh*) {
  services->progress(ctx, 0.3, "about to crash");
  std::raise(SIGSEGV);
  return DELONE_OK;
}

delone_status run_hang(delone_context* ctx, const char*, const delone_mesh*, size_t, delone_mesh*) {
  services->progress(ctx, 0.1, "hanging");
  for (;;) // never asks whether it was cancelled
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

// Touches every page so the memory is really used, up to `gigabytes` (a bound for machines
// where no limit is set).
delone_status run_hog(delone_context* ctx, const char* params, const delone_mesh* inputs, size_t,
                      delone_mesh* output) {
  const double cap = number_param(params, "gigabytes", 64) * 1024 * 1024 * 1024;
  std::vector<std::unique_ptr<char[]>> blocks;
  constexpr size_t block = size_t(64) << 20;
  for (double used = 0; used < cap; used += block) {
    blocks.emplace_back(new char[block]); // std::bad_alloc at the limit: the engine's to handle
    std::memset(blocks.back().get(), 1, block);
    services->progress(ctx, used / cap, "allocating");
  }
  return services->mesh_clone(inputs[0], output);
}

delone_status run_slow_copy(delone_context* ctx, const char* params, const delone_mesh* inputs, size_t,
                            delone_mesh* output) {
  const double seconds = number_param(params, "seconds", 1);
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (t >= seconds) break;
    if (services->progress(ctx, t / seconds, "copying slowly")) return DELONE_ERROR_CANCELLED;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return services->mesh_clone(inputs[0], output);
}

constexpr const char* kEmpty = R"({"type": "object", "properties": {}})";
constexpr const char* kHog = R"({"type": "object", "properties": {
  "gigabytes": {"type": "number", "default": 64, "minimum": 0, "maximum": 1024}}})";
constexpr const char* kSlow = R"({"type": "object", "properties": {
  "seconds": {"type": "number", "default": 1, "minimum": 0, "maximum": 600}}})";

const delone_operation_desc operations[] = {
    {sizeof(delone_operation_desc), "faulty.crash", "Crash", "Raises SIGSEGV.", kEmpty, DELONE_OP_PRODUCES_MESH, 1,
     1, run_crash},
    {sizeof(delone_operation_desc), "faulty.hang", "Hang", "Sleeps forever, ignoring cancellation.", kEmpty,
     DELONE_OP_PRODUCES_MESH, 1, 1, run_hang},
    {sizeof(delone_operation_desc), "faulty.hog", "Hog", "Allocates memory until it fails.", kHog,
     DELONE_OP_PRODUCES_MESH, 1, 1, run_hog},
    {sizeof(delone_operation_desc), "faulty.slow_copy", "Slow copy", "Copies its input after `seconds`.", kSlow,
     DELONE_OP_PRODUCES_MESH | DELONE_OP_CONCURRENT, 1, 1, run_slow_copy},
};

} // namespace

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  services = s;
  static const delone_plugin_desc desc = {sizeof(delone_plugin_desc),
                                          DELONE_ABI_MAJOR,
                                          DELONE_ABI_MINOR,
                                          "faulty",
                                          "0.0.1",
                                          sizeof(operations) / sizeof(operations[0]),
                                          operations};
  return &desc;
}
