// The surface plugin: surface meshing by restricted Delaunay refinement.
#include "domains.hpp"

namespace delone::surface {
const delone_services* services = nullptr;
} // namespace delone::surface

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  if (!s || s->abi_major != DELONE_ABI_MAJOR || s->struct_size < DELONE_SERVICES_SIZE_1_0) return nullptr;
  delone::surface::services = s;
  static const delone_operation_desc operations[] = {delone::surface::mesh_operation};
  static const delone_plugin_desc desc = {
      sizeof(delone_plugin_desc), DELONE_ABI_MAJOR, DELONE_ABI_MINOR, "surface", "0.1.0", 1, operations};
  return &desc;
}
