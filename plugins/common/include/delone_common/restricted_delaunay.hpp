// Surface meshing by Delaunay refinement of the restricted Delaunay triangulation
// (Boissonnat and Oudot; paper 000, section 7.5, Algorithm 1, Theorem 7.2, Exercise 7.12):
// keep the facets of Del(P) whose dual Voronoi edge meets the surface and, while one is bad,
// insert the centre of its surface Delaunay ball. The surface is known only through a domain
// oracle.
#pragma once

#include <delone_common/feature_curves.hpp>
#include <delone_common/point_neighbors.hpp>
#include <delone_common/surface_mesh.hpp>

#include <cstdint>
#include <limits>
#include <vector>

namespace delone {

// What the refinement asks of a surface.
class SurfaceDomain {
public:
  virtual ~SurfaceDomain() = default;
  // A point where the segment a-b meets the surface, if it does (for implicit surfaces: the
  // bipolar test, an odd number of crossings, paper 000 Exercise 7.13).
  virtual bool intersect(const Vec3& a, const Vec3& b, Vec3& hit) const = 0;
  // Whether p is inside the closed surface (orients the output outward).
  virtual bool inside(const Vec3& p) const = 0;
  // Points on the surface, on every connected component (Theorem 7.2 needs them).
  virtual std::vector<Vec3> initial_points() const = 0;
  // A ball containing the surface (clips the unbounded dual rays of hull facets).
  virtual Vec3 centre() const = 0;
  virtual double radius() const = 0;
  // Many segments at once (2 ends each in `ends`): crosses[k] and hits[k] as intersect()
  // answers for segment k. Domains whose oracle is thread-safe answer in parallel.
  virtual void intersect_all(const std::vector<Vec3>& ends, std::vector<uint8_t>& crosses,
                             std::vector<Vec3>& hits) const {
    crosses.assign(ends.size() / 2, 0);
    hits.assign(ends.size() / 2, Vec3{0, 0, 0});
    for (size_t k = 0; k < crosses.size(); ++k)
      crosses[k] = intersect(ends[2 * k], ends[2 * k + 1], hits[k]);
  }
  virtual void inside_all(const std::vector<Vec3>& points, std::vector<uint8_t>& in) const {
    in.resize(points.size());
    for (size_t k = 0; k < points.size(); ++k)
      in[k] = inside(points[k]);
  }
  // Whether a dual edge counts as crossing only when its ends lie on opposite sides
  // (inside() differs), as the bipolar test of Exercise 7.13 and CGAL's Mesh_3 have it: the
  // restricted facets are then the boundary between the inside and outside Delaunay cells,
  // closed by construction, and a self-intersecting mesh is meshed as the boundary of the
  // solid it bounds, its inner sheets ignored. intersect() then only finds the first hit from
  // the outside end. Domains whose intersect() is bipolar already (implicit) say false.
  virtual bool two_sided() const { return false; }
  // For surfaces without an inside (open meshes): the surface's normal near p, which the output
  // is oriented by; false where the domain has an inside to orient by instead.
  virtual bool orientation_normal(const Vec3&, Vec3&) const { return false; }
  // A local bound on the surface Delaunay ball radius at a surface point (a sizing field),
  // combined with RefinementCriteria::size by taking the smaller.
  virtual double sizing(const Vec3&) const { return std::numeric_limits<double>::infinity(); }
};

struct RefinementCriteria {
  double angle_degrees = 30; // facets with a smaller angle are bad (at most 30: termination)
  double size = std::numeric_limits<double>::infinity();     // surface Delaunay ball radius bound
  double distance = std::numeric_limits<double>::infinity(); // ball centre to facet circumcentre
  size_t max_points = 2000000;                               // a safety stop; reported as not converged
  bool manifold = true; // also refine facets at boundary and non-manifold edges
  // Curves on the surface to protect (creases, corners): sampled at curve_spacing (0: size),
  // their segments kept as output edges.
  std::vector<FeatureCurve> curves;
  double curve_spacing = 0;
};

struct RefinementResult {
  SurfaceMesh mesh;  // the restricted facets, oriented outward
  size_t points = 0; // vertices of Del(P)
  size_t steps = 0;  // refinement insertions
  size_t manifold_steps = 0;
  bool converged = true; // no bad facet left (false: max_points reached)
  double min_angle = 0, max_radius = 0, max_distance = 0;
  double max_size_ratio = 0; // largest ball radius / the size bound at its centre (<= 1 when converged)
  size_t bad_facets = 0;     // output facets that miss a bound (then not converged)
  bool flat = false;         // the initial points lie in one plane (no 3D triangulation)
  size_t curve_samples = 0, curve_splits = 0; // protected curve samples (splits included)
  bool turned = false; // rerun in a generically rotated frame after the aligned run failed
};

RefinementResult refine_restricted_delaunay(const SurfaceDomain& domain, const RefinementCriteria& criteria,
                                            const ProgressFn& progress = {});

} // namespace delone
