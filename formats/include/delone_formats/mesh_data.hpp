// The engine's in-memory mesh: double positions, uint32 triangles, named attributes.
#pragma once

#include <delone/delone.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace delone {

struct Attribute {
  std::string name;
  delone_domain domain = DELONE_DOMAIN_VERTEX;
  delone_scalar scalar = DELONE_SCALAR_FLOAT32;
  uint32_t components = 1;
  std::vector<float> f;    // when scalar is FLOAT32: count * components
  std::vector<uint32_t> u; // when scalar is UINT32

  size_t count() const { return (scalar == DELONE_SCALAR_FLOAT32 ? f.size() : u.size()) / components; }
};

// A glTF file's look (materials, textures, samplers, images) kept with a mesh read from it,
// so that a glTF written from that mesh, or from a result computed from it, still shows its
// texture. Opaque outside the glTF reader and writer.
struct GltfLook;

struct MeshData {
  std::vector<double> positions;   // 3 per vertex
  std::vector<uint32_t> triangles; // 3 per triangle
  std::vector<Attribute> attributes;
  std::shared_ptr<const GltfLook> look; // null unless read from a glTF with a material

  size_t vertex_count() const { return positions.size() / 3; }
  size_t triangle_count() const { return triangles.size() / 3; }

  const Attribute* find(const std::string& name, delone_domain domain) const;
  Attribute* find(const std::string& name, delone_domain domain);
  // Adds or replaces; checks the element count against the mesh.
  void set(Attribute attribute);
  bool remove(const std::string& name, delone_domain domain);

  // Throws delone::Error(BAD_INPUT) naming the first problem: a NaN or infinite coordinate,
  // a triangle index out of range, an attribute of the wrong size. `what` names the source.
  void validate(const std::string& what) const;
};

} // namespace delone
