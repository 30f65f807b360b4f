// Principal curvatures and directions of a triangle mesh at its vertices, by fitting an
// osculating jet (a bivariate polynomial height function) to each vertex's neighbourhood.
#pragma once

#include <delone_common/point_neighbors.hpp>
#include <delone_common/surface_mesh.hpp>

#include <vector>

namespace delone {

// The shape operator at a point in its principal frame. k1 >= k2; curvature is positive where
// the surface bends away from `normal` (a sphere with outward normals has k1 = k2 = 1/r).
struct CurvatureFrame {
  Vec3 normal{0, 0, 1};
  Vec3 d1{1, 0, 0}, d2{0, 1, 0}; // principal directions of k1 and k2
  double k1 = 0, k2 = 0;
};

enum class CurvatureNeighborhood { Nearest, Rings };

struct CurvatureOptions {
  size_t neighbors = 24; // nearest vertices fitted, the vertex included
  CurvatureNeighborhood neighborhood = CurvatureNeighborhood::Nearest; // in space, or of the edge rings
  int degree = 2;           // jet degree, 2..4 (lowered where a neighbourhood is too small)
  double max_curvature = 0; // |k| is clamped to this when > 0 (noise, creases)
};

// `normals` (3 per vertex) orient each fit: neighbours facing away (dot < 0.2, the other side
// of a thin part) are left out. Follows Cazals and Pouget, "Estimating differential quantities
// using polynomial fitting of osculating jets" (2003), as CGAL's Monge_via_jet_fitting does:
// least squares in the frame of the vertex normal, then the shape operator I^-1 II of the jet
// at the vertex's projection.
std::vector<CurvatureFrame> estimate_curvature(const SurfaceMesh& mesh, const std::vector<double>& normals,
                                               const CurvatureOptions& options,
                                               const ProgressFn& progress = {});

// The shape operator of a parametric surface X(s, t) from its derivatives: I^-1 II with the
// normal Xs x Xt (the exact curvature of a limit surface, and of a fitted jet).
CurvatureFrame parametric_curvature(const Vec3& xs, const Vec3& xt, const Vec3& xss, const Vec3& xst,
                                    const Vec3& xtt);

// The shape operator of a height function z = f(x, y) over a tangent frame (t1, t2, n), from
// its first and second derivatives at the origin.
CurvatureFrame shape_operator(const Vec3& t1, const Vec3& t2, const Vec3& n, double fx, double fy, double fxx,
                              double fxy, double fyy);

} // namespace delone
