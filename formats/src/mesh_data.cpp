#include <delone_formats/error.hpp>
#include <delone_formats/mesh_data.hpp>

#include <cmath>

namespace delone {

const Attribute* MeshData::find(const std::string& name, delone_domain domain) const {
  for (const Attribute& a : attributes)
    if (a.domain == domain && a.name == name) return &a;
  return nullptr;
}

Attribute* MeshData::find(const std::string& name, delone_domain domain) {
  for (Attribute& a : attributes)
    if (a.domain == domain && a.name == name) return &a;
  return nullptr;
}

void MeshData::set(Attribute attribute) {
  if (attribute.name.empty()) fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute name is empty");
  if (attribute.components < 1 || attribute.components > 4)
    fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute '" + attribute.name + "' has " +
                                            std::to_string(attribute.components) +
                                            " components; 1 to 4 are allowed");
  const size_t expected = attribute.domain == DELONE_DOMAIN_VERTEX ? vertex_count() : triangle_count();
  const size_t stored = attribute.scalar == DELONE_SCALAR_FLOAT32 ? attribute.f.size() : attribute.u.size();
  if (stored != expected * attribute.components)
    fail(DELONE_ERROR_INVALID_ARGUMENT,
         "attribute '" + attribute.name + "' has " + std::to_string(stored / attribute.components) +
             " elements, the mesh has " + std::to_string(expected) +
             (attribute.domain == DELONE_DOMAIN_VERTEX ? " vertices" : " faces"));
  if (Attribute* existing = find(attribute.name, attribute.domain))
    *existing = std::move(attribute);
  else
    attributes.push_back(std::move(attribute));
}

bool MeshData::remove(const std::string& name, delone_domain domain) {
  for (auto it = attributes.begin(); it != attributes.end(); ++it)
    if (it->domain == domain && it->name == name) {
      attributes.erase(it);
      return true;
    }
  return false;
}

void MeshData::validate(const std::string& what) const {
  if (positions.size() % 3 != 0) fail(DELONE_ERROR_BAD_INPUT, what + ": positions not in triples");
  for (size_t i = 0; i < positions.size(); ++i)
    if (!std::isfinite(positions[i]))
      fail(DELONE_ERROR_BAD_INPUT, what + ": vertex " + std::to_string(i / 3) +
                                       " has a non-finite coordinate (" + std::to_string(positions[i]) + ")");
  const size_t n = vertex_count();
  for (size_t i = 0; i < triangles.size(); ++i)
    if (triangles[i] >= n)
      fail(DELONE_ERROR_BAD_INPUT, what + ": triangle " + std::to_string(i / 3) + " refers to vertex " +
                                       std::to_string(triangles[i]) + " but there are " + std::to_string(n) +
                                       " vertices");
  for (const Attribute& a : attributes) {
    const size_t expected = a.domain == DELONE_DOMAIN_VERTEX ? n : triangle_count();
    if (a.count() != expected)
      fail(DELONE_ERROR_BAD_INPUT, what + ": attribute '" + a.name + "' has " + std::to_string(a.count()) +
                                       " elements, expected " + std::to_string(expected));
  }
}

} // namespace delone
