// A surface domain seen in a frame turned by a fixed generic rotation, where the refinement
// reruns when it failed on an input aligned with the axes: on CGAL's tet-shuffled (faces x = 0,
// z = 0 and x = y) the manifold phase gave up with 11,587 boundary edges along the 45-degree
// wedge of the x = 0 and x = y faces, while the same tetrahedron turned by a hundredth of a
// degree converged in 0.3 s. The exact alignment defeats the floating-point constructions
// (circumcentres, the oracle's float traversal), not the exact predicates. Every query is
// mapped to the domain's own frame and every answer back.
#pragma once

#include <delone_common/restricted_delaunay.hpp>

#include <delone_geometry/vec3.hpp>

namespace delone {

class RotatedDomain : public SurfaceDomain {
public:
  explicit RotatedDomain(const SurfaceDomain& inner) : inner_(inner) {}

  // The rotation R (rows), from the unit quaternion (0.8, 0.3, -0.4, 0.35) normalised: no
  // axis or angle of a common symmetry.
  static Vec3 to_frame(const Vec3& x) { return {dot(row(0), x), dot(row(1), x), dot(row(2), x)}; }
  static Vec3 from_frame(const Vec3& y) {
    return add(add(scale(y[0], row(0)), scale(y[1], row(1))), scale(y[2], row(2)));
  }

  bool intersect(const Vec3& a, const Vec3& b, Vec3& hit) const override {
    Vec3 h;
    if (!inner_.intersect(from_frame(a), from_frame(b), h)) return false;
    hit = to_frame(h);
    return true;
  }
  bool inside(const Vec3& p) const override { return inner_.inside(from_frame(p)); }
  std::vector<Vec3> initial_points() const override {
    std::vector<Vec3> points = inner_.initial_points();
    for (Vec3& x : points)
      x = to_frame(x);
    return points;
  }
  Vec3 centre() const override { return to_frame(inner_.centre()); }
  double radius() const override { return inner_.radius(); }
  void intersect_all(const std::vector<Vec3>& ends, std::vector<uint8_t>& crosses,
                     std::vector<Vec3>& hits) const override {
    std::vector<Vec3> model(ends.size());
    for (size_t i = 0; i < ends.size(); ++i)
      model[i] = from_frame(ends[i]);
    inner_.intersect_all(model, crosses, hits);
    for (size_t k = 0; k < hits.size(); ++k)
      if (crosses[k]) hits[k] = to_frame(hits[k]);
  }
  void inside_all(const std::vector<Vec3>& points, std::vector<uint8_t>& in) const override {
    std::vector<Vec3> model(points.size());
    for (size_t i = 0; i < points.size(); ++i)
      model[i] = from_frame(points[i]);
    inner_.inside_all(model, in);
  }
  bool two_sided() const override { return inner_.two_sided(); }
  bool orientation_normal(const Vec3& p, Vec3& n) const override {
    Vec3 m;
    if (!inner_.orientation_normal(from_frame(p), m)) return false;
    n = to_frame(m);
    return true;
  }
  double sizing(const Vec3& p) const override { return inner_.sizing(from_frame(p)); }

private:
  static Vec3 row(int i) {
    static const std::array<Vec3, 3> r = [] {
      double w = 0.8, x = 0.3, y = -0.4, z = 0.35;
      const double n = std::sqrt(w * w + x * x + y * y + z * z);
      w /= n, x /= n, y /= n, z /= n;
      return std::array<Vec3, 3>{Vec3{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                                 Vec3{2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                                 Vec3{2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    }();
    return r[size_t(i)];
  }
  const SurfaceDomain& inner_;
};

} // namespace delone
