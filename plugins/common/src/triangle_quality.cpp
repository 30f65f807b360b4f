#include <delone_common/triangle_quality.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace delone {

double triangle_aspect_ratio(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double l = std::max({norm(sub(b, a)), norm(sub(c, b)), norm(sub(a, c))});
  const double area = triangle_area(a, b, c);
  if (area <= 0) return std::numeric_limits<double>::infinity();
  const double height = 2 * area / l;
  return (l / height) * (std::sqrt(3.0) / 2.0);
}

QualitySummary summarize_quality(const SurfaceMesh& mesh) {
  QualitySummary q;
  const size_t nf = mesh.triangle_count();
  if (nf == 0) return q;
  q.min_angle = 180, q.max_angle = 0;
  q.min_aspect = std::numeric_limits<double>::infinity();
  size_t finite_aspects = 0;
  for (size_t f = 0; f < nf; ++f) {
    const auto t = mesh.triangle(f);
    const Vec3 a = mesh.vertex(t[0]), b = mesh.vertex(t[1]), c = mesh.vertex(t[2]);
    const double area = triangle_area(a, b, c);
    q.area += area;
    q.signed_volume += dot(a, cross(b, c)) / 6.0;
    if (area <= 0) {
      ++q.degenerate;
      q.min_angle = 0;
      q.angle_histogram[0]++;
      continue;
    }
    const auto ang = triangle_angles(a, b, c);
    const double lo = *std::min_element(ang.begin(), ang.end());
    const double hi = *std::max_element(ang.begin(), ang.end());
    q.min_angle = std::min(q.min_angle, lo);
    q.max_angle = std::max(q.max_angle, hi);
    q.mean_min_angle += lo;
    q.angle_histogram[std::min<size_t>(17, size_t(lo / 10.0))]++;
    const double ar = triangle_aspect_ratio(a, b, c);
    q.min_aspect = std::min(q.min_aspect, ar);
    q.max_aspect = std::max(q.max_aspect, ar);
    q.mean_aspect += ar;
    ++finite_aspects;
  }
  q.mean_min_angle /= std::max<size_t>(1, nf - q.degenerate);
  if (finite_aspects) q.mean_aspect /= finite_aspects;
  if (q.degenerate) q.max_aspect = std::numeric_limits<double>::infinity();
  return q;
}

} // namespace delone
