// The surfaces surface.mesh can mesh, each behind the SurfaceDomain oracle.
#pragma once

#include <delone/plugin.h>
#include <delone_common/plugin_host.hpp>
#include <delone_common/restricted_delaunay.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace delone::surface {

extern const delone_services* services;
extern const delone_operation_desc mesh_operation;

// A closed triangle mesh, queried through the engine's Embree oracle. With a sizing attribute
// (one float per vertex, model units), sizing() interpolates it at the closest surface point.
// A sizing function, when given, bounds the ball radius too (the smaller applies).
// `surface` is `mesh` as read by the host.
std::unique_ptr<SurfaceDomain> make_mesh_domain(const Host& host, delone_mesh mesh,
                                                const SurfaceMesh& surface, size_t initial_per_component,
                                                const std::string& size_attribute,
                                                std::function<double(const Vec3&)> sizing = {});

// f(x, y, z) = 0 with f < 0 inside, inside a bounding ball: the bipolar oracle (signs at both
// ends of a segment, then a bracketing root search to 1e-12 of the ball's radius). f may be
// stateful (an expression parser, a grid accessor): it is called from one thread.
struct ImplicitFunction {
  std::function<double(const Vec3&)> f;
  Vec3 centre{0, 0, 0};
  double radius = 1;
  std::string what; // names the surface in messages and the report
  // Points inside (f < 0) near the surface: initial points are also searched along rays from
  // them in steps of seed_step, for thin shapes the grid search of the ball can step over.
  std::vector<Vec3> inside_seeds;
  double seed_step = 0;
  // f costs far more than a hash lookup (a neighbour search): the oracle memoises its values
  // at the points it is asked about again (circumcentres shared by four facets).
  bool costly = false;
};
// Named surfaces: sphere, torus, ellipsoid, genus3 (a thickened disk with three holes),
// trefoil (a tube around a trefoil knot).
ImplicitFunction named_implicit(const std::string& name);
// A user expression in x, y, z (muparser), negative inside, in the ball (centre, radius);
// parse errors name `parameter`.
ImplicitFunction expression_implicit(const std::string& expression, const Vec3& centre, double radius,
                                     const std::string& parameter = "expression");

// A 3D image and an iso value, trilinearly interpolated (paper 000, Figure 7.9). `inside` is
// "above" (values above the iso value are inside, as for CT densities), "below" (signed
// distances, OpenVDB level sets) or "auto" (below for OpenVDB level sets, above otherwise).
// Outside the grid counts as outside, so the surface is closed even where it meets the border.
struct ImageOptions {
  std::string path;
  std::string grid; // OpenVDB grid name (empty: the first float grid)
  double iso = 0;
  std::string inside = "auto";
};
ImplicitFunction image_implicit(const ImageOptions& options);

// An oriented point set (3 doubles per point and per normal): h(x) = sum_i lambda_i(x)
// (x - p_i) . n_i with an interpolating partition of unity over the k nearest points
// (paper 000, section 7.5.3).
ImplicitFunction point_set_implicit(std::vector<double> points, std::vector<double> normals, size_t k);
// The level set d_{mu,m0} = level of the distance to the empirical measure of a point set with
// m0 = k / n (paper 000, chapter 11): the boundary of a robust offset, outliers ignored.
ImplicitFunction distance_to_measure_implicit(std::vector<double> points, size_t k, double level);

std::unique_ptr<SurfaceDomain> make_implicit_domain(ImplicitFunction f,
                                                    std::function<double(const Vec3&)> sizing = {});

} // namespace delone::surface
