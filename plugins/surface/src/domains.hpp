// The surfaces surface.mesh can mesh, each behind the SurfaceDomain oracle.
#pragma once

#include <delone/plugin.h>
#include <delone_common/plugin_host.hpp>
#include <delone_common/restricted_delaunay.hpp>

#include <functional>
#include <memory>
#include <string>

namespace delone::surface {

extern const delone_services* services;
extern const delone_operation_desc mesh_operation;

// A closed triangle mesh, queried through the engine's Embree oracle.
std::unique_ptr<SurfaceDomain> make_mesh_domain(const Host& host, delone_mesh mesh,
                                                size_t initial_per_component);

// f(x, y, z) = 0 with f < 0 inside, inside a bounding ball: the bipolar oracle (signs at both
// ends of a segment, then bisection to 1e-12 of the ball's radius).
struct ImplicitFunction {
  std::function<double(const Vec3&)> f;
  Vec3 centre{0, 0, 0};
  double radius = 1;
};
// Named surfaces: sphere, torus, ellipsoid, genus3 (a thickened disk with three holes).
ImplicitFunction named_implicit(const std::string& name);
std::unique_ptr<SurfaceDomain> make_implicit_domain(ImplicitFunction f);

} // namespace delone::surface
