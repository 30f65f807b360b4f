// A triangle mesh (or point set) as plain arrays, the currency of plugins/common.
#pragma once

#include <delone_geometry/vec3.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace delone {

struct SurfaceMesh {
  std::vector<double> positions;   // 3 per vertex
  std::vector<uint32_t> triangles; // 3 per triangle; empty for a point set

  size_t vertex_count() const { return positions.size() / 3; }
  size_t triangle_count() const { return triangles.size() / 3; }
  Vec3 vertex(size_t i) const { return {positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]}; }
  std::array<uint32_t, 3> triangle(size_t t) const {
    return {triangles[3 * t], triangles[3 * t + 1], triangles[3 * t + 2]};
  }
  // Length of the bounding box diagonal.
  double diagonal() const;
};

} // namespace delone
