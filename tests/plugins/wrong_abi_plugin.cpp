// A plugin built for the next ABI major: the engine must refuse it, naming both versions.
#include <delone/plugin.h>

extern "C" DELONE_PLUGIN_EXPORT const delone_plugin_desc* delone_plugin_entry(const delone_services*) {
  static const delone_plugin_desc desc = {
      sizeof(delone_plugin_desc), DELONE_ABI_MAJOR + 1, 3, "future", "9.0", 0, nullptr};
  return &desc;
}
