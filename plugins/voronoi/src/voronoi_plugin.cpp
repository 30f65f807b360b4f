// The voronoi plugin: Voronoi diagrams on surfaces under geodesic, per-site tensor and SEG
// metrics, with their orphans.
#include "operations.hpp"

namespace delone::voronoi {
const delone_services* services = nullptr;
} // namespace delone::voronoi

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  if (!s || s->abi_major != DELONE_ABI_MAJOR || s->struct_size < DELONE_SERVICES_SIZE_1_0) return nullptr;
  delone::voronoi::services = s;
  static const delone_operation_desc operations[] = {delone::voronoi::diagram_operation,
                                                     delone::voronoi::fit_embedding_operation};
  static const delone_plugin_desc desc = {
      sizeof(delone_plugin_desc), DELONE_ABI_MAJOR, DELONE_ABI_MINOR, "voronoi", "0.1.0", 2, operations};
  return &desc;
}
