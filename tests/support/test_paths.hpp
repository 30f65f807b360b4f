// Where the tests find their data, plugins and scratch space.
#pragma once

#include <string>

namespace delone::test {

std::string mesh_path(const std::string& name); // a libcgal-demo mesh, e.g. "armadillo.off"
std::string assimp_gltf(const std::string& relative);
std::string plugin_dir();                              // the build tree's plugins (measure, ...)
std::string test_plugin_dir(const std::string& which); // wrong_abi, misbehaving, not_a_plugin
std::string scratch(const std::string& name);          // a fresh path in a per-process temp folder

} // namespace delone::test
