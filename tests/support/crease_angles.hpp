// Independent angle measurements for the tests: a triangle's angles, and the angle at which
// an input mesh's creases meet at a vertex (what no remeshing that keeps the creases can open).
#pragma once

#include <delone/delone.hpp>

#include <array>
#include <vector>

namespace delone::test {

using Vec3 = std::array<double, 3>;

// Interior angles in degrees, at a, b and c.
std::array<double, 3> triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c);

// The smallest angle between two crease edges (dihedral angle above feature_angle degrees)
// leaving the input vertex at position p; 180 when p is no input vertex or has fewer than
// two crease edges.
double smallest_crease_angle_at(const Mesh& input, const Vec3& p, double feature_angle);

} // namespace delone::test
