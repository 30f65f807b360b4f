#include "gltf_look.hpp"

#include <delone_formats/error.hpp>

#include <filesystem>
#include <fstream>
#include <set>

namespace delone {
namespace {

std::string uri_decoded(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size()) {
      out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

std::string mime_of(const std::string& uri) {
  std::string ext = std::filesystem::path(uri).extension().string();
  for (char& c : ext)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png" ? "image/png" : (ext == ".jpg" || ext == ".jpeg") ? "image/jpeg" : "";
}

void collect_extensions(const tinygltf::ExtensionMap& extensions, std::set<std::string>& out) {
  for (const auto& [name, value] : extensions)
    out.insert(name);
}

} // namespace

std::shared_ptr<const GltfLook> read_gltf_look(const tinygltf::Model& model, const std::string& path,
                                               int material, size_t materials_used,
                                               std::vector<std::string>& warnings) {
  if (material < 0 || material >= static_cast<int>(model.materials.size())) return nullptr;
  auto look = std::make_shared<GltfLook>();
  look->materials = model.materials;
  look->textures = model.textures;
  look->samplers = model.samplers;
  look->material = material;
  if (materials_used > 1)
    warnings.push_back(
        "the file's triangles use " + std::to_string(materials_used) +
        " materials; results written as glTF take the first (per-face materials are not carried)");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (const tinygltf::Image& source : model.images) {
    tinygltf::Image image;
    image.name = source.name;
    image.mimeType = source.mimeType;
    std::vector<unsigned char> bytes;
    if (source.bufferView >= 0 && source.bufferView < static_cast<int>(model.bufferViews.size())) {
      const tinygltf::BufferView& view = model.bufferViews[source.bufferView];
      if (view.buffer >= 0 && view.buffer < static_cast<int>(model.buffers.size())) {
        const auto& data = model.buffers[view.buffer].data;
        if (view.byteOffset + view.byteLength <= data.size())
          bytes.assign(data.begin() + static_cast<long>(view.byteOffset),
                       data.begin() + static_cast<long>(view.byteOffset + view.byteLength));
      }
    } else if (source.uri.rfind("data:", 0) == 0) {
      image.uri = source.uri;
    } else if (!source.uri.empty()) {
      std::ifstream in(folder / uri_decoded(source.uri), std::ios::binary);
      if (in) bytes.assign(std::istreambuf_iterator<char>(in), {});
      if (image.mimeType.empty()) image.mimeType = mime_of(source.uri);
      if (!in)
        warnings.push_back("image '" + source.uri + "' cannot be read; results written as glTF lack it");
    }
    look->images.push_back(std::move(image));
    look->bytes.push_back(std::move(bytes));
  }
  std::set<std::string> used;
  for (const tinygltf::Material& m : model.materials) {
    collect_extensions(m.extensions, used);
    for (const tinygltf::ExtensionMap* e :
         {&m.pbrMetallicRoughness.baseColorTexture.extensions,
          &m.pbrMetallicRoughness.metallicRoughnessTexture.extensions, &m.normalTexture.extensions,
          &m.occlusionTexture.extensions, &m.emissiveTexture.extensions})
      collect_extensions(*e, used);
  }
  for (const tinygltf::Texture& t : model.textures)
    collect_extensions(t.extensions, used);
  look->extensions_used.assign(used.begin(), used.end());
  return look;
}

} // namespace delone
