#include "crease_angles.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace delone::test {
namespace {

Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double angle_between(const Vec3& a, const Vec3& b) {
  const double c = dot(a, b) / std::sqrt(dot(a, a) * dot(b, b));
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI;
}

} // namespace

std::array<double, 3> triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c) {
  return {angle_between(sub(b, a), sub(c, a)), angle_between(sub(a, b), sub(c, b)),
          angle_between(sub(a, c), sub(b, c))};
}

double smallest_crease_angle_at(const Mesh& input, const Vec3& p, double feature_angle) {
  const std::vector<double> x = input.positions();
  const std::vector<uint32_t> t = input.triangles();
  auto at = [&](uint32_t v) { return Vec3{x[3 * v], x[3 * v + 1], x[3 * v + 2]}; };
  uint32_t corner = uint32_t(-1);
  for (uint32_t v = 0; v < x.size() / 3; ++v)
    if (at(v) == p) corner = v;
  if (corner == uint32_t(-1)) return 180;
  // The normals of the triangles on each edge leaving the corner.
  std::map<uint32_t, std::vector<Vec3>> edges;
  for (size_t f = 0; f < t.size(); f += 3)
    for (int j = 0; j < 3; ++j)
      if (t[f + size_t(j)] == corner) {
        const Vec3 n = cross(sub(at(t[f + 1]), at(t[f])), sub(at(t[f + 2]), at(t[f])));
        edges[t[f + size_t(j + 1) % 3]].push_back(n);
        edges[t[f + size_t(j + 2) % 3]].push_back(n);
      }
  std::vector<Vec3> creases;
  for (const auto& [w, normals] : edges)
    if (normals.size() == 2 && angle_between(normals[0], normals[1]) > feature_angle)
      creases.push_back(sub(at(w), p));
  double smallest = 180;
  for (size_t i = 0; i < creases.size(); ++i)
    for (size_t j = i + 1; j < creases.size(); ++j)
      smallest = std::min(smallest, angle_between(creases[i], creases[j]));
  return smallest;
}

} // namespace delone::test
