// Analytic shapes as delone::Mesh (through the public ABI).
#pragma once

#include "analytic_shapes.hpp"

#include <delone/delone.hpp>

namespace delone::test {

inline Mesh to_mesh(const Shape& s, bool with_normals = false) {
  Mesh m;
  m.set_positions(s.positions);
  m.set_triangles(s.triangles);
  if (with_normals) m.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, s.normals);
  return m;
}

} // namespace delone::test
