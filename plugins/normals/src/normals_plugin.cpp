// The normals plugin: normal estimation for point sets and meshes.
#include "operations.hpp"

namespace delone::normals {
const delone_services* services = nullptr;
}

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  if (!s || s->abi_major != DELONE_ABI_MAJOR || s->struct_size < DELONE_SERVICES_SIZE_1_0) return nullptr;
  delone::normals::services = s;
  static const delone_operation_desc operations[] = {delone::normals::estimate_operation};
  static const delone_plugin_desc desc = {
      sizeof(delone_plugin_desc), DELONE_ABI_MAJOR, DELONE_ABI_MINOR, "normals", "0.1.0", 1, operations};
  return &desc;
}
