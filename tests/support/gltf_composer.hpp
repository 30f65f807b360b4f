// Writes small hand-made .gltf files (data-URI buffer) to test the reader on exactly the
// features a case needs: index types, primitive modes, node hierarchies.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace delone::test {

inline std::string base64(const std::vector<uint8_t>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += t[v & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t v = in[i] << 16;
    out += t[v >> 18], out += t[(v >> 12) & 63], out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t v = (in[i] << 16) | (in[i + 1] << 8);
    out += t[v >> 18], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += '=';
  }
  return out;
}

struct GltfCase {
  std::vector<float> positions;
  std::vector<uint32_t> indices; // empty: non-indexed
  int index_component = 5125;    // 5121 u8, 5123 u16, 5125 u32
  int mode = 4;
  nlohmann::json nodes = nlohmann::json::array({{{"mesh", 0}}});
  nlohmann::json scene_nodes = nlohmann::json::array({0});
};

inline void write_gltf_case(const GltfCase& c, const std::string& path) {
  std::vector<uint8_t> bytes(c.positions.size() * 4);
  std::memcpy(bytes.data(), c.positions.data(), bytes.size());
  const size_t pos_len = bytes.size();
  size_t idx_len = 0;
  if (!c.indices.empty()) {
    const size_t cs = c.index_component == 5121 ? 1 : c.index_component == 5123 ? 2 : 4;
    for (uint32_t i : c.indices)
      for (size_t k = 0; k < cs; ++k)
        bytes.push_back(uint8_t(i >> (8 * k)));
    idx_len = c.indices.size() * cs;
    while (bytes.size() % 4)
      bytes.push_back(0);
  }
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (size_t i = 0; i < c.positions.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], c.positions[i]), hi[i % 3] = std::max(hi[i % 3], c.positions[i]);
  nlohmann::json j;
  j["asset"] = {{"version", "2.0"}};
  j["buffers"] = {
      {{"byteLength", bytes.size()}, {"uri", "data:application/octet-stream;base64," + base64(bytes)}}};
  j["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", pos_len}}};
  j["accessors"] = {{{"bufferView", 0},
                     {"componentType", 5126},
                     {"count", c.positions.size() / 3},
                     {"type", "VEC3"},
                     {"min", {lo[0], lo[1], lo[2]}},
                     {"max", {hi[0], hi[1], hi[2]}}}};
  nlohmann::json prim = {{"attributes", {{"POSITION", 0}}}, {"mode", c.mode}};
  if (!c.indices.empty()) {
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", pos_len}, {"byteLength", idx_len}});
    j["accessors"].push_back({{"bufferView", 1},
                              {"componentType", c.index_component},
                              {"count", c.indices.size()},
                              {"type", "SCALAR"}});
    prim["indices"] = 1;
  }
  j["meshes"] = {{{"primitives", {prim}}}};
  j["nodes"] = c.nodes;
  j["scenes"] = {{{"nodes", c.scene_nodes}}};
  j["scene"] = 0;
  std::ofstream(path) << j.dump(1);
}

} // namespace delone::test
