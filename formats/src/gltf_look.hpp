// The materials of a glTF file, carried from the file a mesh was read from to the files
// written from it (and from results computed from it).
#pragma once

#include <delone_formats/mesh_data.hpp>

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace delone {

struct GltfLook {
  std::vector<tinygltf::Material> materials;
  std::vector<tinygltf::Texture> textures;
  std::vector<tinygltf::Sampler> samplers;
  std::vector<tinygltf::Image> images;           // uri (data URIs only) or bytes below
  std::vector<std::vector<unsigned char>> bytes; // per image: encoded bytes, or empty
  std::vector<std::string> extensions_used;      // those the materials and textures use
  int material = 0;                              // the one the written primitive takes
};

// The look of `model` (read from `path`), or null without materials. Image bytes are copied
// out of buffer views and external files; `warnings` says what could not be kept.
std::shared_ptr<const GltfLook> read_gltf_look(const tinygltf::Model& model, const std::string& path,
                                               int material, size_t materials_used,
                                               std::vector<std::string>& warnings);

} // namespace delone
