#include <delone_common/edge_flips.hpp>
#include <delone_common/edge_table.hpp>
#include <delone_common/triangle_fans.hpp>
#include <delone_common/triangle_quality.hpp>

#include <algorithm>
#include <cmath>

namespace delone {
namespace {

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(sub(b, a), sub(c, a));
  const double l = norm(n);
  // Below a hundredth of the squared edge scale (an angle under about a degree) the triangle
  // is flat for the flips: its normal means nothing.
  const double scale2 = dot(sub(b, a), sub(b, a)) + dot(sub(c, a), sub(c, a));
  return l > 1e-2 * scale2 ? scale(1 / l, n) : Vec3{0, 0, 0};
}

// The flip of q's edge keeps both triangles near the surface's plane (all four normals
// within the limit of each other) and raises their smallest angle.
bool improves(const SurfaceMesh& mesh, const TriangleFans::Diamond& q, double cos_limit) {
  const Vec3 P = mesh.vertex(q.a), Q = mesh.vertex(q.b), C = mesh.vertex(q.c), D = mesh.vertex(q.d);
  Vec3 n0 = unit_normal(P, Q, C), n1 = unit_normal(Q, P, D);
  const Vec3 m0 = unit_normal(P, D, C), m1 = unit_normal(Q, C, D); // after: (a, d, c), (d, b, c)
  // A flat (zero-area) triangle has no normal: its neighbour's stands in, so it can be
  // flipped away.
  if (norm(n0) == 0) n0 = n1;
  if (norm(n1) == 0) n1 = n0;
  if (dot(n0, n1) < cos_limit || dot(m0, m1) < cos_limit) return false;
  if (dot(m0, n0) < cos_limit || dot(m1, n1) < cos_limit || dot(m0, n1) < cos_limit ||
      dot(m1, n0) < cos_limit)
    return false;
  const double before = std::min(smallest_angle(P, Q, C), smallest_angle(Q, P, D));
  const double after = std::min(smallest_angle(P, D, C), smallest_angle(Q, C, D));
  return after > before + 1e-9;
}

} // namespace

size_t improve_by_flips(SurfaceMesh& mesh, const std::vector<uint8_t>& keep, const FlipOptions& o) {
  const double cos_limit = std::cos(o.max_normal_angle * M_PI / 180);
  TriangleFans fans(mesh.triangles, mesh.vertex_count());
  size_t flips = 0;
  for (size_t pass = 0; pass < o.max_passes; ++pass) {
    size_t pass_flips = 0;
    // The edges at the pass's start, in key order (deterministic); one flipped away meanwhile
    // has no diamond any more.
    const EdgeTable edges(mesh.triangles, mesh.vertex_count());
    for (size_t e = 0; e < edges.edge_count(); ++e) {
      const uint32_t a = edges.low(e), b = edges.high(e);
      if (edges.uses(e) != 2 || (!keep.empty() && keep[a] && keep[b])) continue;
      const auto q = fans.diamond_of_edge(a, b);
      if (!q || !fans.can_flip(*q) || !improves(mesh, *q, cos_limit)) continue;
      fans.flip(*q);
      ++pass_flips;
    }
    flips += pass_flips;
    if (pass_flips == 0) break;
  }
  return flips;
}

} // namespace delone
