// Polygons as the text formats store them, turned into the engine's triangles. No reader
// refuses a face for its shape (repeated vertices, non-manifold edges): that is mesh.repair's
// job, and refusing here would lose data the user can still repair.
#pragma once

#include <delone_formats/mesh_data.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace delone {

// A float attribute of `components` per element, from values laid out one element after another.
inline Attribute float_attribute(std::string name, delone_domain domain, uint32_t components,
                                 std::vector<float> values) {
  Attribute a;
  a.name = std::move(name);
  a.domain = domain;
  a.scalar = DELONE_SCALAR_FLOAT32;
  a.components = components;
  a.f = std::move(values);
  return a;
}

// The attributes a writer can store as named scalar properties (PLY): a float or uint32
// attribute of 1-4 components. Colours are 0..1 floats in the engine.
inline bool is_colour(const Attribute& a) {
  return a.name == "COLOR_0" && a.scalar == DELONE_SCALAR_FLOAT32 && (a.components == 3 || a.components == 4);
}
inline bool is_float_vector(const Attribute* a, uint32_t components) {
  return a && a->scalar == DELONE_SCALAR_FLOAT32 && a->components == components;
}

// The vertex attributes the text writers (OBJ, OFF) can store, null where absent or of
// another shape.
struct WritableChannels {
  const Attribute* colour = nullptr; // COLOR_0, 3 or 4 floats
  const Attribute* uv = nullptr;     // TEXCOORD_0, 2 floats
  const Attribute* normal = nullptr; // NORMAL, 3 floats
};

inline WritableChannels writable_channels(const MeshData& mesh) {
  WritableChannels c;
  c.colour = mesh.find("COLOR_0", DELONE_DOMAIN_VERTEX);
  if (c.colour && !is_colour(*c.colour)) c.colour = nullptr;
  c.uv = mesh.find("TEXCOORD_0", DELONE_DOMAIN_VERTEX);
  if (!is_float_vector(c.uv, 2)) c.uv = nullptr;
  c.normal = mesh.find("NORMAL", DELONE_DOMAIN_VERTEX);
  if (!is_float_vector(c.normal, 3)) c.normal = nullptr;
  return c;
}

} // namespace delone
