#include "test_paths.hpp"

#include <filesystem>
#include <unistd.h>

namespace delone::test {

std::string mesh_path(const std::string& name) {
  return std::string(DELONE_MESHES) + "/" + name;
}
std::string assimp_gltf(const std::string& relative) {
  return std::string(DELONE_ASSIMP_GLTF) + "/" + relative;
}
std::string plugin_dir() {
  return DELONE_PLUGIN_DIR;
}
std::string test_plugin_dir(const std::string& which) {
  return std::string(DELONE_TEST_PLUGIN_DIR) + "/" + which;
}

std::string scratch(const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("delone-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const auto p = dir / name;
  std::filesystem::remove(p);
  return p.string();
}

} // namespace delone::test
