// Interior angles and area of a triangle in space.
#pragma once

#include <delone_geometry/vec3.hpp>

namespace delone {

// In degrees, at a, b and c; atan2 of |u x v| and u.v is accurate for small and near-straight
// angles alike (0 for a degenerate triangle's undefined angles).
inline std::array<double, 3> triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3* p[3] = {&a, &b, &c};
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = sub(*p[(i + 1) % 3], *p[i]), v = sub(*p[(i + 2) % 3], *p[i]);
    out[i] = std::atan2(norm(cross(u, v)), dot(u, v)) * 180.0 / M_PI;
  }
  return out;
}

// In degrees: the angle opposite the shortest edge (one atan2 instead of three); 0 for a
// degenerate triangle.
inline double smallest_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), bc = sub(c, b), ca = sub(a, c);
  const double lab = dot(ab, ab), lbc = dot(bc, bc), lca = dot(ca, ca);
  // The corner opposite the shortest edge, with its two edges pointing away from it.
  Vec3 u, v;
  if (lab <= lbc && lab <= lca)
    u = ca, v = bc; // opposite ab: corner c
  else if (lbc <= lca)
    u = ab, v = ca; // opposite bc: corner a
  else
    u = bc, v = ab; // opposite ca: corner b
  const double s = norm(cross(u, v)), d = -dot(u, v);
  return s > 0 ? std::atan2(s, d) * (180 / M_PI) : 0;
}

inline double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * norm(cross(sub(b, a), sub(c, a)));
}

} // namespace delone
