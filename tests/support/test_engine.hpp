// One engine per ABI test process, on the build tree's plugins (no default plugin paths).
#pragma once

#include "test_paths.hpp"

#include <delone/delone.hpp>

namespace delone::test {

inline Engine& engine() {
  static Engine e(plugin_dir().c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  return e;
}

} // namespace delone::test
