// What a delone_engine handle holds: the Embree device, the loaded plugins and their
// operations, and the service table handed to plugins.
#pragma once

#include <delone/plugin.h>

#include <embree3/rtcore.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace delone {

struct LoadedPlugin {
  void* handle = nullptr;
  std::string path;
  const delone_plugin_desc* desc = nullptr;
};

struct Operation {
  delone_operation_desc desc{};
  std::string plugin;
  nlohmann::json schema;
  std::mutex serial; // held while running an operation that is not DELONE_OP_CONCURRENT
};

// The service table plugins receive (services.cpp).
const delone_services& engine_services();
void trace_run_end(delone_context_t* ctx); // DELONE_TRACE_POLLS: the last stretch of a run

} // namespace delone

struct delone_engine_t {
  RTCDevice device = nullptr;
  std::vector<delone::LoadedPlugin> plugins;
  std::vector<std::unique_ptr<delone::Operation>> operations;
  std::string load_log;

  delone::Operation* find(const std::string& id) const {
    for (const auto& op : operations)
      if (id == op->desc.id) return op.get();
    return nullptr;
  }
};
