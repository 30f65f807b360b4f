// glTF 2.0 reader over tinygltf: every TRIANGLES (and strip/fan) primitive of the default
// scene in world space, POINTS primitives as a point set when there are no triangles.
#include <delone_formats/error.hpp>
#include <delone_formats/mesh_io.hpp>

#include "gltf_look.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

namespace delone {
namespace {

const std::set<std::string> kSupportedRequiredExtensions = {};

bool ignore_images(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
                   int, void*) {
  return true; // Delone never needs texture pixels; an unreadable image must not fail a mesh.
}

struct Reader {
  const tinygltf::Model& model;
  const std::string& path;
  std::vector<std::string>& warnings;

  [[noreturn]] void bad(const std::string& what) const {
    fail(DELONE_ERROR_BAD_INPUT, "glTF '" + path + "': " + what);
  }

  // Reads accessor `index` as doubles, `components` per element (checks type and bounds).
  std::vector<double> read_accessor(int index, int expected_components, bool allow_int,
                                    const std::string& what, int* components_out = nullptr,
                                    bool* integer_out = nullptr) const {
    if (index < 0 || index >= static_cast<int>(model.accessors.size()))
      bad(what + " refers to accessor " + std::to_string(index) + ", which does not exist");
    const tinygltf::Accessor& acc = model.accessors[index];
    if (acc.sparse.isSparse)
      fail(DELONE_ERROR_UNSUPPORTED,
           "glTF '" + path + "': sparse accessors are not supported (" + what + ")");
    const int components = tinygltf::GetNumComponentsInType(acc.type);
    if (components <= 0 || components > 4)
      bad(what + " has unsupported accessor type " + std::to_string(acc.type));
    if (expected_components > 0 && components != expected_components)
      bad(what + " has " + std::to_string(components) + " components, expected " +
          std::to_string(expected_components));
    const int csize = tinygltf::GetComponentSizeInBytes(acc.componentType);
    if (csize <= 0) bad(what + " has unknown component type " + std::to_string(acc.componentType));
    const bool is_float = acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (!is_float && !allow_int && !acc.normalized) bad(what + " must be float or normalized integers");
    if (components_out) *components_out = components;
    if (integer_out) *integer_out = !is_float && !acc.normalized;
    if (acc.bufferView < 0) {
      // All zeros, as the spec says; but a count no data backs must not claim the machine (a
      // 600-byte file declaring millions of zero positions, found by fuzz_glb). A real
      // file's other accessors have as many elements as its positions, which its buffers hold.
      size_t data_bytes = 4096;
      for (const tinygltf::Buffer& b : model.buffers)
        data_bytes += b.data.size();
      if (acc.count > data_bytes)
        bad(what + " declares " + std::to_string(acc.count) +
            " elements with no buffer view (all zeros), more " + "than its " +
            std::to_string(data_bytes - 4096) + " bytes of buffers could describe");
      return std::vector<double>(acc.count * components, 0.0);
    }
    if (acc.bufferView >= static_cast<int>(model.bufferViews.size()))
      bad(what + " refers to buffer view " + std::to_string(acc.bufferView) + ", which does not exist");
    const tinygltf::BufferView& view = model.bufferViews[acc.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
      bad("buffer view " + std::to_string(acc.bufferView) + " refers to a missing buffer");
    const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
    const size_t elem = static_cast<size_t>(csize) * components;
    const size_t stride = view.byteStride ? view.byteStride : elem;
    const size_t begin = view.byteOffset + acc.byteOffset;
    if (acc.count > 0) {
      const size_t end = begin + stride * (acc.count - 1) + elem;
      if (end > view.byteOffset + view.byteLength || end > data.size())
        bad(what + " reads past the end of its buffer (needs " + std::to_string(end) + " bytes, buffer has " +
            std::to_string(data.size()) + ")");
    }
    std::vector<double> out(acc.count * components, 0.0); // only once the buffer is known to hold it
    for (size_t i = 0; i < acc.count; ++i) {
      const unsigned char* p = data.data() + begin + i * stride;
      for (int c = 0; c < components; ++c) {
        const unsigned char* q = p + c * csize;
        double v = 0;
        switch (acc.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, q, 4);
          v = f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          v = acc.normalized ? *q / 255.0 : *q;
          break;
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
          int8_t s;
          std::memcpy(&s, q, 1);
          v = acc.normalized ? std::max(s / 127.0, -1.0) : s;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t s;
          std::memcpy(&s, q, 2);
          v = acc.normalized ? s / 65535.0 : s;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          int16_t s;
          std::memcpy(&s, q, 2);
          v = acc.normalized ? std::max(s / 32767.0, -1.0) : s;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          uint32_t s;
          std::memcpy(&s, q, 4);
          v = s;
          break;
        }
        default:
          bad(what + " has unsupported component type " + std::to_string(acc.componentType));
        }
        out[i * components + c] = v;
      }
    }
    return out;
  }

  std::vector<uint32_t> read_indices(int index, size_t vertex_count, const std::string& what) const {
    const tinygltf::Accessor& acc = model.accessors.at(index);
    if (acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      bad(what + " indices must be unsigned byte, short or int");
    if (acc.type != TINYGLTF_TYPE_SCALAR) bad(what + " indices must be scalars");
    const std::vector<double> raw = read_accessor(index, 1, true, what + " indices");
    std::vector<uint32_t> out(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] >= static_cast<double>(vertex_count))
        bad(what + " index " + std::to_string(static_cast<uint64_t>(raw[i])) + " at position " +
            std::to_string(i) + " is out of range (" + std::to_string(vertex_count) + " vertices)");
      out[i] = static_cast<uint32_t>(raw[i]);
    }
    return out;
  }
};

Eigen::Matrix4d node_matrix(const tinygltf::Node& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        m(r, c) = node.matrix[c * 4 + r];
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3)
    t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4)
    t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2])
                 .normalized());
  if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t.matrix();
}

struct Collected {
  MeshData tris;
  MeshData points;
  // Attributes are kept only if every primitive of the kind has them.
  bool first_tri = true, first_point = true;
  int material = -1;            // of the first triangle primitive that has one
  std::set<int> materials_used; // by triangle primitives
};

void append_primitive(const Reader& reader, const tinygltf::Primitive& prim, const Eigen::Matrix4d& transform,
                      const std::string& what, Collected& out) {
  const bool is_points = prim.mode == TINYGLTF_MODE_POINTS;
  const bool is_tris = prim.mode == TINYGLTF_MODE_TRIANGLES || prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
                       prim.mode == TINYGLTF_MODE_TRIANGLE_FAN;
  if (!is_points && !is_tris) {
    reader.warnings.push_back(what + ": line primitives (mode " + std::to_string(prim.mode) + ") skipped");
    return;
  }
  if (prim.extensions.count("KHR_draco_mesh_compression"))
    fail(DELONE_ERROR_UNSUPPORTED, "glTF '" + reader.path + "': " + what +
                                       " is Draco-compressed (KHR_draco_mesh_compression), "
                                       "which this build does not decode");
  auto pos_it = prim.attributes.find("POSITION");
  if (pos_it == prim.attributes.end()) reader.bad(what + " has no POSITION attribute");
  std::vector<double> pos = reader.read_accessor(pos_it->second, 3, false, what + " POSITION");
  const size_t n = pos.size() / 3;
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector4d p(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1.0);
    p = transform * p;
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k])) reader.bad(what + " POSITION " + std::to_string(i) + " is not finite");
      pos[3 * i + k] = p[k];
    }
  }
  std::vector<uint32_t> tri;
  if (is_tris) {
    std::vector<uint32_t> idx;
    if (prim.indices >= 0)
      idx = reader.read_indices(prim.indices, n, what);
    else {
      idx.resize(n);
      for (size_t i = 0; i < n; ++i)
        idx[i] = static_cast<uint32_t>(i);
    }
    if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
      if (idx.size() % 3)
        reader.bad(what + " has " + std::to_string(idx.size()) + " indices, not a multiple of 3");
      tri = std::move(idx);
    } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 2; i < idx.size(); ++i) {
        uint32_t a = idx[i - 2], b = idx[i - 1], c = idx[i];
        if (i % 2) std::swap(a, b);
        if (a != b && b != c && a != c) tri.insert(tri.end(), {a, b, c});
      }
    } else {
      for (size_t i = 2; i < idx.size(); ++i)
        if (idx[0] != idx[i - 1] && idx[i - 1] != idx[i] && idx[0] != idx[i])
          tri.insert(tri.end(), {idx[0], idx[i - 1], idx[i]});
    }
  }

  if (is_tris && prim.material >= 0) {
    if (out.material < 0) out.material = prim.material;
    out.materials_used.insert(prim.material);
  }
  MeshData& m = is_points ? out.points : out.tris;
  bool& first = is_points ? out.first_point : out.first_tri;
  const uint32_t base = static_cast<uint32_t>(m.vertex_count());

  // Attributes of this primitive.
  std::vector<Attribute> attrs;
  const Eigen::Matrix3d normal_matrix = transform.topLeftCorner<3, 3>().inverse().transpose();
  for (const auto& [name, accessor] : prim.attributes) {
    if (name == "POSITION") continue;
    const bool known = name == "NORMAL" || name == "TEXCOORD_0" || name == "COLOR_0";
    if (!known && (name.empty() || name[0] != '_')) continue; // tangents, joints, weights...
    int comps = 0;
    bool integer = false;
    std::vector<double> v = reader.read_accessor(accessor, 0, !known, what + " " + name, &comps, &integer);
    if (v.size() / comps != n)
      reader.bad(what + " attribute " + name + " has " + std::to_string(v.size() / comps) +
                 " elements, POSITION has " + std::to_string(n));
    Attribute a;
    a.name = name;
    a.components = comps;
    if (name == "NORMAL") {
      if (comps != 3) reader.bad(what + " NORMAL must be VEC3");
      for (size_t i = 0; i < n; ++i) {
        Eigen::Vector3d q(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        q = normal_matrix * q;
        const double len = q.norm();
        if (len > 0 && std::isfinite(len)) q /= len;
        for (int k = 0; k < 3; ++k)
          v[3 * i + k] = q[k];
      }
    }
    if (!integer && prim.extras.IsObject() && prim.extras.Has("delone_uint_attributes")) {
      const tinygltf::Value& names = prim.extras.Get("delone_uint_attributes");
      for (size_t k = 0; names.IsArray() && k < names.ArrayLen(); ++k)
        if (names.Get(static_cast<int>(k)).IsString() &&
            names.Get(static_cast<int>(k)).Get<std::string>() == name)
          integer = true;
    }
    if (integer) {
      a.scalar = DELONE_SCALAR_UINT32;
      a.u.reserve(v.size());
      for (double x : v)
        a.u.push_back(static_cast<uint32_t>(std::max(0.0, x)));
    } else {
      a.scalar = DELONE_SCALAR_FLOAT32;
      a.f.reserve(v.size());
      for (double x : v)
        a.f.push_back(static_cast<float>(x));
    }
    attrs.push_back(std::move(a));
  }

  // Keep the intersection of attribute sets across primitives.
  if (first) {
    for (Attribute& a : attrs)
      m.attributes.push_back(std::move(a));
  } else {
    for (auto it = m.attributes.begin(); it != m.attributes.end();) {
      auto match = std::find_if(attrs.begin(), attrs.end(), [&](const Attribute& a) {
        return a.name == it->name && a.components == it->components && a.scalar == it->scalar;
      });
      if (match == attrs.end()) {
        reader.warnings.push_back("attribute " + it->name + " dropped: not present on every primitive");
        it = m.attributes.erase(it);
      } else {
        it->f.insert(it->f.end(), match->f.begin(), match->f.end());
        it->u.insert(it->u.end(), match->u.begin(), match->u.end());
        ++it;
      }
    }
  }
  first = false;
  m.positions.insert(m.positions.end(), pos.begin(), pos.end());
  for (uint32_t i : tri)
    m.triangles.push_back(base + i);

  // Face attributes written by Delone (glTF has none): accessors named in extras.
  if (is_tris && prim.extras.IsObject() && prim.extras.Has("delone_face_attributes")) {
    const tinygltf::Value& fa = prim.extras.Get("delone_face_attributes");
    for (const std::string& key : fa.Keys()) {
      const int acc = fa.Get(key).GetNumberAsInt();
      int comps = 0;
      bool integer = false;
      std::vector<double> v =
          reader.read_accessor(acc, 0, true, what + " face attribute " + key, &comps, &integer);
      if (v.size() / comps != tri.size() / 3) {
        reader.warnings.push_back("face attribute " + key + " has the wrong count; skipped");
        continue;
      }
      Attribute a;
      a.name = key;
      a.domain = DELONE_DOMAIN_FACE;
      a.components = comps;
      a.scalar = integer ? DELONE_SCALAR_UINT32 : DELONE_SCALAR_FLOAT32;
      for (double x : v) {
        if (integer)
          a.u.push_back(static_cast<uint32_t>(x));
        else
          a.f.push_back(static_cast<float>(x));
      }
      Attribute* existing = m.find(key, DELONE_DOMAIN_FACE);
      if (existing) {
        existing->f.insert(existing->f.end(), a.f.begin(), a.f.end());
        existing->u.insert(existing->u.end(), a.u.begin(), a.u.end());
      } else if (base == 0) {
        m.attributes.push_back(std::move(a));
      }
    }
  }
}

void visit(const Reader& reader, int node_index, const Eigen::Matrix4d& parent, std::vector<int>& stack,
           bool keep_local, Collected& out) {
  const auto& nodes = reader.model.nodes;
  if (node_index < 0 || node_index >= static_cast<int>(nodes.size()))
    reader.bad("node " + std::to_string(node_index) + " does not exist");
  if (std::find(stack.begin(), stack.end(), node_index) != stack.end())
    reader.bad("node " + std::to_string(node_index) + " is its own ancestor (a cycle)");
  if (stack.size() > 1000) reader.bad("node hierarchy deeper than 1000");
  stack.push_back(node_index);
  const tinygltf::Node& node = nodes[node_index];
  const Eigen::Matrix4d m = keep_local ? parent : Eigen::Matrix4d(parent * node_matrix(node));
  if (node.mesh >= 0) {
    if (node.mesh >= static_cast<int>(reader.model.meshes.size()))
      reader.bad("node " + std::to_string(node_index) + " refers to missing mesh " +
                 std::to_string(node.mesh));
    const tinygltf::Mesh& mesh = reader.model.meshes[node.mesh];
    for (size_t p = 0; p < mesh.primitives.size(); ++p)
      append_primitive(reader, mesh.primitives[p], m,
                       "mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p), out);
  }
  for (int child : node.children)
    visit(reader, child, m, stack, keep_local, out);
  stack.pop_back();
}

// Reads the JSON part of a .gltf or .glb before tinygltf does, so that a truncated file, bad
// JSON and required extensions we cannot decode (Draco, meshopt) get a message that says so
// rather than the first symptom tinygltf trips over.
void prescan(const std::string& path, bool binary) {
  size_t file_bytes_for_check = 0;
  std::ifstream in(path, std::ios::binary);
  std::string bytes, json_text;
  if (binary) {
    // Only the header and the JSON chunk: the binary chunk can be large.
    in.seekg(0, std::ios::end);
    const size_t file_size = static_cast<size_t>(in.tellg());
    in.seekg(0);
    bytes.resize(std::min<size_t>(file_size, 20));
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    uint32_t json_len = 0;
    if (bytes.size() == 20) std::memcpy(&json_len, bytes.data() + 12, 4);
    if (bytes.size() == 20 && 20ull + json_len <= file_size) {
      bytes.resize(20 + json_len);
      in.read(bytes.data() + 20, json_len);
    }
    file_bytes_for_check = file_size; // the header's total length is checked against it
  } else {
    bytes.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  if (binary) {
    auto u32 = [&](size_t at) {
      uint32_t v;
      std::memcpy(&v, bytes.data() + at, 4);
      return v;
    };
    const size_t magic = std::min<size_t>(bytes.size(), 4);
    if (bytes.compare(0, magic, std::string("glTF", magic)) != 0 || bytes.empty())
      fail(DELONE_ERROR_BAD_INPUT, "glTF '" + path + "' is not a binary glTF (no 'glTF' header)");
    if (bytes.size() < 20)
      fail(DELONE_ERROR_BAD_INPUT, "glTF '" + path + "' is truncated: " + std::to_string(bytes.size()) +
                                       " bytes, shorter than a GLB header and its first chunk header (20)");
    if (u32(4) != 2)
      fail(DELONE_ERROR_UNSUPPORTED, "glTF '" + path + "' is binary glTF version " + std::to_string(u32(4)) +
                                         "; only version 2 is supported");
    if (u32(8) > file_bytes_for_check)
      fail(DELONE_ERROR_BAD_INPUT, "glTF '" + path + "' is truncated: the header says " +
                                       std::to_string(u32(8)) + " bytes, the file has " +
                                       std::to_string(file_bytes_for_check));
    const uint32_t json_len = u32(12);
    if (u32(16) != 0x4E4F534Au || 20ull + json_len > bytes.size())
      fail(DELONE_ERROR_BAD_INPUT, "glTF '" + path + "' has a malformed or truncated JSON chunk");
    json_text = bytes.substr(20, json_len);
  } else {
    json_text = std::move(bytes);
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) { // parse_error, or out_of_range for 1e99999
    // nlohmann's own prefix ("[json.exception.parse_error.101] parse error at ...") is for
    // programmers; the user reads where and what.
    std::string what = e.what();
    if (const size_t at = what.find("] "); what.rfind("[json.exception.", 0) == 0 && at != std::string::npos)
      what.erase(0, at + 2);
    fail(DELONE_ERROR_BAD_INPUT, "glTF '" + path + "' is not valid JSON: " + what);
  }
  if (!doc.is_object())
    fail(DELONE_ERROR_BAD_INPUT, "glTF '" + path + "': the top level is not a JSON object");
  if (doc.contains("extensionsRequired") && doc["extensionsRequired"].is_array())
    for (const auto& ext : doc["extensionsRequired"])
      if (ext.is_string() && !kSupportedRequiredExtensions.count(ext.get<std::string>()))
        fail(DELONE_ERROR_UNSUPPORTED, "glTF '" + path + "' requires extension " + ext.get<std::string>() +
                                           ", which Delone does not support");
  // glTF 1.0 files may hold the version as a number, and some have no asset at all.
  const auto asset = doc.find("asset");
  const bool v2 = asset != doc.end() && asset->is_object() && asset->contains("version") &&
                  (*asset)["version"].is_string() && (*asset)["version"].get<std::string>() == "2.0";
  if (!v2)
    fail(DELONE_ERROR_UNSUPPORTED, "glTF '" + path + "' is not glTF 2.0 (asset.version must be \"2.0\")");
}

} // namespace

MeshData read_gltf(const std::string& path, bool binary, const ReadOptions& options,
                   std::vector<std::string>& warnings) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail(DELONE_ERROR_NOT_FOUND, "cannot open '" + path + "'");
    probe.seekg(0, std::ios::end);
    if (probe.tellg() == 0) fail(DELONE_ERROR_BAD_INPUT, "glTF '" + path + "' is empty");
  }
  prescan(path, binary);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(ignore_images, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' '))
      err.pop_back();
    fail(DELONE_ERROR_BAD_INPUT,
         "glTF '" + path + "' cannot be parsed: " + (err.empty() ? std::string("unknown error") : err));
  }
  for (const std::string& ext : model.extensionsRequired)
    if (!kSupportedRequiredExtensions.count(ext))
      fail(DELONE_ERROR_UNSUPPORTED,
           "glTF '" + path + "' requires extension " + ext + ", which Delone does not support");
  if (!warn.empty()) warnings.push_back(warn);

  Reader reader{model, path, warnings};
  Collected out;
  std::vector<int> stack;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (s >= static_cast<int>(model.scenes.size()))
      reader.bad("default scene " + std::to_string(s) + " does not exist");
    for (int root : model.scenes[s].nodes)
      visit(reader, root, Eigen::Matrix4d::Identity(), stack, options.keep_local, out);
  } else {
    // No scene: every mesh as it is (the spec allows such libraries of meshes).
    for (size_t mi = 0; mi < model.meshes.size(); ++mi)
      for (size_t p = 0; p < model.meshes[mi].primitives.size(); ++p)
        append_primitive(reader, model.meshes[mi].primitives[p], Eigen::Matrix4d::Identity(),
                         "mesh " + std::to_string(mi) + " primitive " + std::to_string(p), out);
  }
  for (auto it = out.tris.attributes.begin(); it != out.tris.attributes.end();) {
    if (it->domain == DELONE_DOMAIN_FACE && it->count() != out.tris.triangle_count()) {
      warnings.push_back("face attribute " + it->name + " dropped: not on every primitive");
      it = out.tris.attributes.erase(it);
    } else {
      ++it;
    }
  }
  if (!out.tris.triangles.empty()) {
    if (out.points.vertex_count())
      warnings.push_back("POINTS primitives skipped: the file also has triangles");
    out.tris.look = read_gltf_look(model, path, out.material, out.materials_used.size(), warnings);
    return std::move(out.tris);
  }
  if (out.points.vertex_count()) return std::move(out.points);
  if (out.tris.vertex_count()) reader.bad("its triangle primitives have no triangles");
  if (!model.scenes.empty() && !model.meshes.empty() && out.first_tri && out.first_point) {
    // Meshes that no scene node instantiates: read them as they are rather than lose them.
    Collected loose;
    for (size_t mi = 0; mi < model.meshes.size(); ++mi)
      for (size_t p = 0; p < model.meshes[mi].primitives.size(); ++p)
        append_primitive(reader, model.meshes[mi].primitives[p], Eigen::Matrix4d::Identity(),
                         "mesh " + std::to_string(mi) + " primitive " + std::to_string(p), loose);
    if (!loose.tris.triangles.empty() || loose.points.vertex_count()) {
      warnings.push_back("no scene node instantiates a mesh; read every mesh without transforms");
      return loose.tris.triangles.empty() ? std::move(loose.points) : std::move(loose.tris);
    }
  }
  for (const std::string& w : warnings)
    if (w.find("line primitives") != std::string::npos)
      fail(DELONE_ERROR_UNSUPPORTED,
           "glTF '" + path + "' has only line primitives (" + w + "); Delone reads triangles and points");
  if (model.meshes.empty()) reader.bad("the file has no meshes");
  reader.bad("no triangle or point primitives in the scene");
}

} // namespace delone
