// Closest points on segments and triangles (Ericson, Real-Time Collision Detection, 5.1.2 and
// 5.1.5: Voronoi regions of the corners and edges, then the face).
#pragma once

#include <delone_geometry/vec3.hpp>

namespace delone {

// A zero-length segment is its point.
inline Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = sub(b, a);
  const double l2 = dot(ab, ab);
  if (!(l2 > 0)) return a;
  const double t = dot(sub(p, a), ab) / l2;
  return t <= 0 ? a : t >= 1 ? b : add(a, scale(t, ab));
}

// A degenerate triangle (two corners equal, or all three on a line) is the union of its
// edges: the regions' divisions would be 0 / 0 there.
inline Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const Vec3 n = cross(ab, ac);
  if (n[0] == 0 && n[1] == 0 && n[2] == 0) {
    Vec3 best = closest_point_on_segment(p, a, b);
    for (const Vec3& q : {closest_point_on_segment(p, b, c), closest_point_on_segment(p, c, a)})
      if (dot(sub(p, q), sub(p, q)) < dot(sub(p, best), sub(p, best))) best = q;
    return best;
  }
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return add(a, scale(d1 / (d1 - d3), ab));
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return add(a, scale(d2 / (d2 - d6), ac));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return add(b, scale((d4 - d3) / ((d4 - d3) + (d5 - d6)), sub(c, b)));
  const double denom = va + vb + vc;
  if (!(denom > 0)) return a; // cancellation on a triangle a hair from degenerate
  const double v = vb / denom, w = vc / denom;
  return add(a, add(scale(v, ab), scale(w, ac)));
}

inline double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return norm(sub(p, closest_point_on_triangle(p, a, b, c)));
}

} // namespace delone
