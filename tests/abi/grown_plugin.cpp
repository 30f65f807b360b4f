// A plugin built against the grown copy of plugin.h (tests/abi/grow_headers.cmake): its
// descriptors are larger than this engine's, and its operation table's stride too.
#include <delone/plugin.h>

#include <string>

namespace {

const delone_services* services = nullptr;

delone_status run_copy(delone_context* ctx, const char*, const delone_mesh* inputs, size_t,
                       delone_mesh* output) {
  if (services->progress(ctx, 0.5, "copying")) return DELONE_ERROR_CANCELLED;
  return services->mesh_clone(inputs[0], output);
}

delone_status run_count(delone_context* ctx, const char*, const delone_mesh* inputs, size_t, delone_mesh*) {
  const std::string report =
      "{\"grown_vertices\": " + std::to_string(services->mesh_vertex_count(inputs[0])) + "}";
  return services->report_merge(ctx, report.c_str());
}

constexpr const char* kEmpty = R"({"type": "object", "properties": {}})";

const delone_operation_desc operations[] = {
    {sizeof(delone_operation_desc), "grown.copy", "Copy", "Copies its input.", kEmpty,
     DELONE_OP_PRODUCES_MESH | DELONE_OP_CONCURRENT, 1, 1, run_copy, 0xA1A1A1A1u},
    {sizeof(delone_operation_desc), "grown.count", "Count", "Reports the vertex count.", kEmpty,
     DELONE_OP_CONCURRENT, 1, 1, run_count, 0xA2A2A2A2u},
};

} // namespace

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  if (s->struct_size < DELONE_SERVICES_SIZE_1_0) return nullptr;
  services = s;
  static const delone_plugin_desc desc = {sizeof(delone_plugin_desc),
                                          DELONE_ABI_MAJOR,
                                          DELONE_ABI_MINOR,
                                          "grown",
                                          "0.0.1",
                                          sizeof(operations) / sizeof(operations[0]),
                                          operations,
                                          0xA3A3A3A3u};
  return &desc;
}
