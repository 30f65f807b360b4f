// The mesh plugin: preparing real-world meshes (repair) for every other operation.
#include "operations.hpp"

namespace delone::mesh {
const delone_services* services = nullptr;
}

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  if (!s || s->abi_major != DELONE_ABI_MAJOR || s->struct_size < DELONE_SERVICES_SIZE_1_0) return nullptr;
  delone::mesh::services = s;
  static const delone_operation_desc operations[] = {delone::mesh::repair_operation};
  static const delone_plugin_desc desc = {
      sizeof(delone_plugin_desc), DELONE_ABI_MAJOR, DELONE_ABI_MINOR, "mesh", "0.1.0", 1, operations};
  return &desc;
}
