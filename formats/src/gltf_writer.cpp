// glTF 2.0 writer: one mesh, one node, one TRIANGLES (or POINTS) primitive, written so that
// the Khronos validator reports no errors and no warnings.
#include <delone_formats/error.hpp>
#include <delone_formats/mesh_io.hpp>

#include "gltf_look.hpp"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

namespace delone {
namespace {

struct Builder {
  tinygltf::Model model;
  std::vector<unsigned char>& bytes() { return model.buffers[0].data; }

  int add_view(const void* data, size_t size, int target, size_t stride = 0) {
    while (bytes().size() % 4)
      bytes().push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = bytes().size();
    view.byteLength = size;
    view.byteStride = stride;
    view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bytes().insert(bytes().end(), p, p + size);
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size() - 1);
  }

  int add_accessor(int view, int component_type, int type, size_t count, std::vector<double> min = {},
                   std::vector<double> max = {}) {
    tinygltf::Accessor acc;
    acc.bufferView = view;
    acc.byteOffset = 0;
    acc.componentType = component_type;
    acc.type = type;
    acc.count = count;
    acc.minValues = std::move(min);
    acc.maxValues = std::move(max);
    model.accessors.push_back(acc);
    return static_cast<int>(model.accessors.size() - 1);
  }
};

int vec_type(uint32_t components) {
  switch (components) {
  case 1:
    return TINYGLTF_TYPE_SCALAR;
  case 2:
    return TINYGLTF_TYPE_VEC2;
  case 3:
    return TINYGLTF_TYPE_VEC3;
  default:
    return TINYGLTF_TYPE_VEC4;
  }
}

// glTF forbids UNSIGNED_INT vertex attributes; ids that fit go out as UNSIGNED_SHORT, larger
// ones as FLOAT (exact below 2^24). Returns the component type used.
int pack_uint(const std::vector<uint32_t>& u, std::vector<unsigned char>& out) {
  uint32_t max = 0;
  for (uint32_t x : u)
    max = std::max(max, x);
  if (max <= 0xffff) {
    out.resize(u.size() * 2);
    for (size_t i = 0; i < u.size(); ++i) {
      const uint16_t s = static_cast<uint16_t>(u[i]);
      std::memcpy(out.data() + 2 * i, &s, 2);
    }
    return TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  }
  out.resize(u.size() * 4);
  for (size_t i = 0; i < u.size(); ++i) {
    const float f = static_cast<float>(u[i]);
    std::memcpy(out.data() + 4 * i, &f, 4);
  }
  return TINYGLTF_COMPONENT_TYPE_FLOAT;
}

tinygltf::Model build(const MeshData& mesh) {
  Builder b;
  b.model.asset.version = "2.0";
  b.model.asset.generator = "Delone";
  b.model.buffers.emplace_back();
  const size_t n = mesh.vertex_count();
  if (n == 0) fail(DELONE_ERROR_INVALID_ARGUMENT, "cannot write an empty mesh as glTF");

  tinygltf::Primitive prim;
  prim.mode = mesh.triangles.empty() ? TINYGLTF_MODE_POINTS : TINYGLTF_MODE_TRIANGLES;

  // POSITION: glTF stores float; doubles are rounded to nearest. A model float cannot hold
  // (beyond its range, or so small that it would flush to zero) is refused, not mangled.
  double largest = 0;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    if (std::abs(mesh.positions[i]) > std::numeric_limits<float>::max())
      fail(DELONE_ERROR_UNSUPPORTED,
           "vertex " + std::to_string(i / 3) + " has the coordinate " +
               nlohmann::json(mesh.positions[i]).dump() +
               ", beyond the range of glTF's 32-bit floats; write .ply, .obj or .off");
    largest = std::max(largest, std::abs(mesh.positions[i]));
  }
  if (largest > 0 && largest < 1e-30)
    fail(DELONE_ERROR_UNSUPPORTED, "the model's coordinates are at most " + nlohmann::json(largest).dump() +
                                       ", too small for glTF's 32-bit floats; write .ply, .obj or .off");
  std::vector<float> pos(mesh.positions.begin(), mesh.positions.end());
  std::vector<double> lo(3, std::numeric_limits<double>::infinity());
  std::vector<double> hi(3, -std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min<double>(lo[k], pos[3 * i + k]);
      hi[k] = std::max<double>(hi[k], pos[3 * i + k]);
    }
  prim.attributes["POSITION"] =
      b.add_accessor(b.add_view(pos.data(), pos.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                     TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n, lo, hi);

  nlohmann::json face_attributes = nlohmann::json::object();
  for (const Attribute& a : mesh.attributes) {
    if (a.domain == DELONE_DOMAIN_FACE) continue;
    std::string name = a.name;
    const bool known = name == "NORMAL" || name == "TEXCOORD_0" || name == "COLOR_0";
    if (!known && name[0] != '_') name = "_" + name; // glTF: custom semantics start with '_'
    if (name == "NORMAL" && (a.components != 3 || a.scalar != DELONE_SCALAR_FLOAT32)) continue;
    if (name == "TEXCOORD_0" && (a.components != 2 || a.scalar != DELONE_SCALAR_FLOAT32)) continue;
    if (name == "COLOR_0" && (a.components < 3 || a.scalar != DELONE_SCALAR_FLOAT32)) continue;
    if (a.scalar == DELONE_SCALAR_FLOAT32) {
      std::vector<float> v = a.f;
      if (name == "NORMAL") {
        // The validator requires unit normals; a degenerate one becomes +Z.
        for (size_t i = 0; i < n; ++i) {
          float* q = &v[3 * i];
          const double len = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2]);
          if (len > 1e-20 && std::isfinite(len)) {
            for (int k = 0; k < 3; ++k)
              q[k] = static_cast<float>(q[k] / len);
          } else {
            q[0] = 0, q[1] = 0, q[2] = 1;
          }
        }
      }
      if (name == "COLOR_0")
        for (float& x : v)
          x = std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f;
      for (float& x : v)
        if (!std::isfinite(x)) x = 0.0f;
      prim.attributes[name] = b.add_accessor(b.add_view(v.data(), v.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                                             TINYGLTF_COMPONENT_TYPE_FLOAT, vec_type(a.components), n);
    } else {
      std::vector<unsigned char> packed;
      const int ct = pack_uint(a.u, packed);
      // Vertex attribute elements must be 4-byte aligned: pad the stride.
      const size_t csize = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2 : 4;
      const size_t elem = csize * a.components;
      const size_t stride = (elem + 3) / 4 * 4;
      std::vector<unsigned char> strided(stride * n, 0);
      for (size_t i = 0; i < n; ++i)
        std::memcpy(strided.data() + i * stride, packed.data() + i * elem, elem);
      const int view = b.add_view(strided.data(), strided.size(), TINYGLTF_TARGET_ARRAY_BUFFER,
                                  stride != elem ? stride : 0);
      prim.attributes[name] = b.add_accessor(view, ct, vec_type(a.components), n);
      // Remember the original type so a Delone reader restores uint32.
      face_attributes["__vertex_uint"].push_back(name);
    }
  }

  if (!mesh.triangles.empty()) {
    prim.indices = b.add_accessor(
        b.add_view(mesh.triangles.data(), mesh.triangles.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
        TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, mesh.triangles.size());
    // glTF has no per-face attributes: they travel as accessors named in the primitive's
    // extras, which other readers ignore and Delone's reader restores.
    for (const Attribute& a : mesh.attributes) {
      if (a.domain != DELONE_DOMAIN_FACE) continue;
      int acc;
      if (a.scalar == DELONE_SCALAR_FLOAT32)
        acc = b.add_accessor(b.add_view(a.f.data(), a.f.size() * 4, 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                             vec_type(a.components), a.count());
      else
        acc = b.add_accessor(b.add_view(a.u.data(), a.u.size() * 4, 0), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                             vec_type(a.components), a.count());
      face_attributes[a.name] = acc;
    }
  }
  nlohmann::json vertex_uint =
      face_attributes.contains("__vertex_uint") ? face_attributes["__vertex_uint"] : nlohmann::json();
  face_attributes.erase("__vertex_uint");
  if (!face_attributes.empty() || !vertex_uint.is_null()) {
    tinygltf::Value::Object extras;
    if (!face_attributes.empty()) {
      tinygltf::Value::Object fa;
      for (auto& [k, v] : face_attributes.items())
        fa[k] = tinygltf::Value(v.get<int>());
      extras["delone_face_attributes"] = tinygltf::Value(fa);
    }
    if (!vertex_uint.is_null()) {
      tinygltf::Value::Array names;
      for (auto& v : vertex_uint)
        names.push_back(tinygltf::Value(v.get<std::string>()));
      extras["delone_uint_attributes"] = tinygltf::Value(names);
    }
    prim.extras = tinygltf::Value(extras);
  }

  if (mesh.look) {
    // The look of the glTF the mesh came from: its materials, textures, samplers and images
    // (bytes into this file's buffer), the primitive on the first triangle material.
    // Textures need texture coordinates: only TEXCOORD_0 travels, so every texture reads it;
    // without it the materials keep their factors and lose their textures.
    const GltfLook& look = *mesh.look;
    const bool uvs = prim.attributes.count("TEXCOORD_0") > 0;
    b.model.materials = look.materials;
    for (tinygltf::Material& material : b.model.materials) {
      tinygltf::PbrMetallicRoughness& pbr = material.pbrMetallicRoughness;
      for (auto* info : {&pbr.baseColorTexture, &pbr.metallicRoughnessTexture, &material.emissiveTexture})
        uvs ? void(info->texCoord = 0) : void(*info = tinygltf::TextureInfo());
      uvs ? void(material.normalTexture.texCoord = 0)
          : void(material.normalTexture = tinygltf::NormalTextureInfo());
      uvs ? void(material.occlusionTexture.texCoord = 0)
          : void(material.occlusionTexture = tinygltf::OcclusionTextureInfo());
      if (!uvs) material.extensions.clear(); // their textures too
    }
    if (uvs) {
      b.model.textures = look.textures;
      b.model.samplers = look.samplers;
      for (size_t i = 0; i < look.images.size(); ++i) {
        tinygltf::Image image = look.images[i];
        if (!look.bytes[i].empty())
          image.bufferView = b.add_view(look.bytes[i].data(), look.bytes[i].size(), 0);
        b.model.images.push_back(std::move(image));
      }
      b.model.extensionsUsed = look.extensions_used;
    }
    prim.material = look.material;
  }
  tinygltf::Mesh m;
  m.primitives.push_back(prim);
  b.model.meshes.push_back(m);
  tinygltf::Node node;
  node.mesh = 0;
  b.model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  b.model.scenes.push_back(scene);
  b.model.defaultScene = 0;
  while (b.bytes().size() % 4)
    b.bytes().push_back(0);
  return std::move(b.model);
}

} // namespace

void write_gltf(const MeshData& mesh, const std::string& path, bool binary, bool embed) {
  tinygltf::Model model;
  try {
    model = build(mesh);
  } catch (const Error& e) {
    fail(e.status(), "cannot write '" + path + "': " + e.what());
  }
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (binary) {
    if (!writer.WriteGltfSceneToStream(&model, out, false, true))
      fail(DELONE_ERROR_IO, "cannot serialize glTF for '" + path + "'");
    write_file_atomically(path, out.str());
    return;
  }
  if (embed) {
    if (!writer.WriteGltfSceneToStream(&model, out, true, false))
      fail(DELONE_ERROR_IO, "cannot serialize glTF for '" + path + "'");
    write_file_atomically(path, out.str());
    return;
  }
  // External buffer: tinygltf's stream writer would embed it as base64, so serialize without
  // the bytes and point the JSON at a .bin written beside it.
  std::vector<unsigned char> data;
  data.swap(model.buffers[0].data);
  if (!writer.WriteGltfSceneToStream(&model, out, true, false))
    fail(DELONE_ERROR_IO, "cannot serialize glTF for '" + path + "'");
  nlohmann::json doc = nlohmann::json::parse(out.str());
  const std::filesystem::path p(path);
  const std::string bin_name = p.stem().string() + ".bin";
  doc["buffers"][0] = {{"byteLength", data.size()}, {"uri", bin_name}};
  write_file_atomically((p.parent_path() / bin_name).string(), std::string(data.begin(), data.end()));
  write_file_atomically(path, doc.dump(2));
}

} // namespace delone
