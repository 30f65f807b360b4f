// delone_engine_*: creation, plugin loading, the operation registry, parameter validation.
#include "engine_handle.hpp"
#include "error_state.hpp"
#include "parameter_schema.hpp"
#include "versioned_struct.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <sstream>

namespace delone {
void load_plugin_file(delone_engine_t& engine, const std::string& path);
delone_status load_plugin_path(delone_engine_t& engine, const std::string& path, std::string* first_error);
std::string default_plugin_dir();

char* copy_string(const std::string& s) {
  char* p = static_cast<char*>(std::malloc(s.size() + 1));
  if (!p) throw std::bad_alloc();
  std::memcpy(p, s.c_str(), s.size() + 1);
  return p;
}

void fill_info(const Operation& op, delone_operation_info* info) {
  if (!info) fail(DELONE_ERROR_INVALID_ARGUMENT, "operation info is null");
  delone_operation_info i{};
  i.struct_size = sizeof(i);
  i.id = op.desc.id;
  i.title = op.desc.title ? op.desc.title : op.desc.id;
  i.description = op.desc.description ? op.desc.description : "";
  i.schema_json = op.desc.schema_json;
  i.plugin = op.plugin.c_str();
  i.flags = op.desc.flags;
  i.min_inputs = op.desc.min_inputs;
  i.max_inputs = op.desc.max_inputs;
  write_versioned(info, i, DELONE_OPERATION_INFO_SIZE_1_0, "delone_operation_info");
}

Operation& find_operation(const delone_engine_t& engine, const char* id) {
  if (!id) fail(DELONE_ERROR_INVALID_ARGUMENT, "operation id is null");
  Operation* op = engine.find(id);
  if (!op) {
    std::string known;
    for (const auto& o : engine.operations)
      known += (known.empty() ? "" : ", ") + std::string(o->desc.id);
    fail(DELONE_ERROR_NOT_FOUND, "unknown operation '" + std::string(id) + "' (available: " +
                                     (known.empty() ? "none; no plugin is loaded" : known) + ")");
  }
  return *op;
}

nlohmann::json parse_params(const char* params_json, const std::string& op_id) {
  if (!params_json || !*params_json) return nlohmann::json::object();
  try {
    return nlohmann::json::parse(params_json);
  } catch (const nlohmann::json::exception& e) { // parse_error, or out_of_range for 1e99999
    fail(DELONE_ERROR_INVALID_ARGUMENT, "parameters of '" + op_id + "' are not valid JSON: " + e.what());
  }
}

} // namespace delone

using namespace delone;

extern "C" {

DELONE_API delone_status delone_engine_create(const delone_engine_options* options, delone_engine* out) {
  return guarded([&] {
    if (!out) fail(DELONE_ERROR_INVALID_ARGUMENT, "output pointer is null");
    *out = nullptr;
    delone_engine_options defaults{};
    defaults.struct_size = sizeof(defaults);
    const delone_engine_options o =
        options ? read_versioned(*options, defaults, DELONE_ENGINE_OPTIONS_SIZE_1_0, "delone_engine_options")
                : defaults;
    options = &o;
    auto engine = std::make_unique<delone_engine_t>();
    engine->device = rtcNewDevice(nullptr);
    if (!engine->device)
      fail(DELONE_ERROR_INTERNAL,
           "cannot create the Embree device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    if (options && options->plugin_dir) {
      std::string err;
      if (load_plugin_path(*engine, options->plugin_dir, &err) == DELONE_ERROR_NOT_FOUND)
        fail(DELONE_ERROR_NOT_FOUND, err);
    }
    if (!(options && (options->flags & DELONE_ENGINE_NO_DEFAULT_PLUGINS))) {
      if (const char* env = std::getenv("DELONE_PLUGIN_PATH")) {
        std::stringstream ss(env);
        std::string dir;
        while (std::getline(ss, dir, ':'))
          if (!dir.empty()) load_plugin_path(*engine, dir, nullptr);
      }
      const std::string def = default_plugin_dir();
      if (!def.empty()) load_plugin_path(*engine, def, nullptr);
    }
    *out = engine.release();
  });
}

DELONE_API void delone_engine_destroy(delone_engine engine) {
  if (!engine) return;
  engine->operations.clear();
  // Plugins stay mapped: a mesh or report may still point at strings they own, and
  // unloading code that TBB worker threads have touched is not safe.
  if (engine->device) rtcReleaseDevice(engine->device);
  delete engine;
}

DELONE_API delone_status delone_engine_load_plugins(delone_engine engine, const char* path) {
  std::string err;
  if (!engine) return set_last_error(DELONE_ERROR_INVALID_ARGUMENT, "engine handle is null");
  if (!path) return set_last_error(DELONE_ERROR_INVALID_ARGUMENT, "plugin path is null");
  delone_status s = DELONE_OK;
  const delone_status g = guarded([&] { s = load_plugin_path(*engine, path, &err); });
  if (g != DELONE_OK) return g;
  if (s != DELONE_OK) return set_last_error(s, err);
  return DELONE_OK;
}

DELONE_API const char* delone_engine_load_log(delone_engine engine) {
  return engine ? engine->load_log.c_str() : "";
}

DELONE_API size_t delone_engine_operation_count(delone_engine engine) {
  return engine ? engine->operations.size() : 0;
}

DELONE_API delone_status delone_engine_operation(delone_engine engine, size_t index,
                                                 delone_operation_info* info) {
  return guarded([&] {
    if (!engine) fail(DELONE_ERROR_INVALID_ARGUMENT, "engine handle is null");
    if (index >= engine->operations.size())
      fail(DELONE_ERROR_INVALID_ARGUMENT, "operation index " + std::to_string(index) + " out of range (" +
                                              std::to_string(engine->operations.size()) + ")");
    fill_info(*engine->operations[index], info);
  });
}

DELONE_API delone_status delone_engine_find_operation(delone_engine engine, const char* id,
                                                      delone_operation_info* info) {
  return guarded([&] {
    if (!engine) fail(DELONE_ERROR_INVALID_ARGUMENT, "engine handle is null");
    Operation& op = find_operation(*engine, id);
    if (info) fill_info(op, info);
  });
}

DELONE_API delone_status delone_validate_params(delone_engine engine, const char* op_id,
                                                const char* params_json, char** normalized) {
  return guarded([&] {
    if (!engine) fail(DELONE_ERROR_INVALID_ARGUMENT, "engine handle is null");
    Operation& op = find_operation(*engine, op_id);
    const nlohmann::json out = validate_params(op.schema, parse_params(params_json, op_id), op_id);
    if (normalized) *normalized = copy_string(out.dump());
  });
}

} // extern "C"
