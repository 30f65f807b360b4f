// Analytic shapes as delone::Mesh (through the public ABI).
#pragma once

#include "analytic_shapes.hpp"

#include <delone/delone.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace delone::test {

inline Mesh to_mesh(const Shape& s, bool with_normals = false) {
  Mesh m;
  m.set_positions(s.positions);
  m.set_triangles(s.triangles);
  if (with_normals) m.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, s.normals);
  return m;
}

// Triangle f's normal scaled by twice its area (positions xyz per vertex, triangles by three).
inline std::array<double, 3> triangle_normal(const std::vector<double>& p, const std::vector<uint32_t>& t,
                                             size_t f) {
  const double* a = &p[3 * t[3 * f]];
  const double* b = &p[3 * t[3 * f + 1]];
  const double* c = &p[3 * t[3 * f + 2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

} // namespace delone::test
