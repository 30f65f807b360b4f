// The measure plugin: Hausdorff distance and mesh quality, the checks behind every other
// plugin's reported guarantees.
#include "operations.hpp"

namespace delone::measure {
const delone_services* services = nullptr;
}

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services* s) {
  if (!s || s->abi_major != DELONE_ABI_MAJOR || s->struct_size < DELONE_SERVICES_SIZE_1_0) return nullptr;
  delone::measure::services = s;
  static const delone_operation_desc operations[] = {delone::measure::hausdorff_operation,
                                                     delone::measure::quality_operation};
  static const delone_plugin_desc desc = {
      sizeof(delone_plugin_desc), DELONE_ABI_MAJOR, DELONE_ABI_MINOR, "measure", "0.1.0", 2, operations};
  return &desc;
}
