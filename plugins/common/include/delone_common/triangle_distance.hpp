// Closest point of a triangle to a point (Ericson, Real-Time Collision Detection, 5.1.5).
#pragma once

#include <delone_common/surface_mesh.hpp>

namespace delone {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

inline double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return norm(sub(p, closest_point_on_triangle(p, a, b, c)));
}

} // namespace delone
