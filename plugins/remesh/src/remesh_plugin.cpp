// The remesh plugin: epsilon-net remeshing under curvature and other metrics.
#include "operations.hpp"

namespace delone::remesh {
const delone_services* services = nullptr;
} // namespace delone::remesh

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  if (!s || s->abi_major != DELONE_ABI_MAJOR || s->struct_size < DELONE_SERVICES_SIZE_1_0) return nullptr;
  delone::remesh::services = s;
  static const delone_operation_desc operations[] = {delone::remesh::enet_operation};
  static const delone_plugin_desc desc = {
      sizeof(delone_plugin_desc), DELONE_ABI_MAJOR, DELONE_ABI_MINOR, "remesh", "0.1.0", 1, operations};
  return &desc;
}
