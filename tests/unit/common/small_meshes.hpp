// Hand-built meshes of a few triangles for the unit tier, each small enough that its answer
// is worked out in the test's comments.
#pragma once

#include <delone_common/surface_mesh.hpp>
#include <delone_common/triangle_quality.hpp>

#include <algorithm>

#include <initializer_list>

namespace delone::test {

inline SurfaceMesh mesh_of(std::initializer_list<Vec3> points, std::initializer_list<uint32_t> triangles) {
  SurfaceMesh m;
  for (const Vec3& p : points)
    m.positions.insert(m.positions.end(), p.begin(), p.end());
  m.triangles.assign(triangles);
  return m;
}

// (nx + 1) x (ny + 1) vertices on [0, sx] x [0, sy] in the plane z = 0, vertex (i, j) at index
// j (nx + 1) + i, each square cut along the same diagonal, facing +z.
inline SurfaceMesh planar_grid(int nx, int ny, double sx, double sy) {
  SurfaceMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.positions.insert(m.positions.end(), {sx * i / nx, sy * j / ny, 0.0});
  const auto at = [&](int i, int j) { return uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      m.triangles.insert(m.triangles.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j),
                                             at(i + 1, j + 1), at(i, j + 1)});
  return m;
}

// The smallest interior angle of all its triangles, in degrees.
inline double smallest_angle_of(const SurfaceMesh& m) {
  double smallest = 180;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto c = m.triangle(t);
    const auto a = triangle_angles(m.vertex(c[0]), m.vertex(c[1]), m.vertex(c[2]));
    smallest = std::min({smallest, a[0], a[1], a[2]});
  }
  return smallest;
}

// z of the normal of triangle t (its sign says which way it faces).
inline double normal_z(const SurfaceMesh& m, size_t t) {
  const auto c = m.triangle(t);
  return cross(sub(m.vertex(c[1]), m.vertex(c[0])), sub(m.vertex(c[2]), m.vertex(c[0])))[2];
}

} // namespace delone::test
