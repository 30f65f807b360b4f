// Max-min angle flips on two-triangle cases whose best diagonal is known.
#include "small_meshes.hpp"

#include <delone_common/edge_flips.hpp>

#include <gtest/gtest.h>

namespace delone {
namespace {

// A rhombus cut along its long diagonal: smallest angle atan(1/4) = 14.04 degrees; along the
// short one it is 2 atan(1/4) = 28.07 degrees.
SurfaceMesh rhombus() {
  return test::mesh_of({{0, 0, 0}, {2, -0.5, 0}, {4, 0, 0}, {2, 0.5, 0}}, {0, 1, 2, 0, 2, 3});
}

TEST(EdgeFlips, FlipsARhombusToItsShortDiagonal) {
  SurfaceMesh m = rhombus();
  EXPECT_NEAR(test::smallest_angle_of(m), 14.036, 1e-3);
  EXPECT_EQ(improve_by_flips(m, std::vector<uint8_t>(4, 0)), 1u);
  EXPECT_NEAR(test::smallest_angle_of(m), 28.072, 1e-3);
  ASSERT_EQ(m.triangle_count(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    EXPECT_GT(test::normal_z(m, t), 0) << "triangle " << t << " turned over";
    const auto c = m.triangle(t);
    EXPECT_TRUE(std::count(c.begin(), c.end(), 1u) && std::count(c.begin(), c.end(), 3u));
  }
}

TEST(EdgeFlips, KeepsAnEdgeBetweenKeptVerticesAndLeavesTiesAlone) {
  SurfaceMesh m = rhombus();
  EXPECT_EQ(improve_by_flips(m, {1, 0, 1, 0}), 0u); // 0-2 lies on a kept curve
  EXPECT_EQ(m.triangles, rhombus().triangles);
  // A square's two diagonals give the same angles: no flip.
  SurfaceMesh square = test::mesh_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {0, 1, 2, 0, 2, 3});
  EXPECT_EQ(improve_by_flips(square, std::vector<uint8_t>(4, 0)), 0u);
  // Two triangles folded by 90 degrees are not nearly coplanar: flipping would move the surface.
  SurfaceMesh fold = test::mesh_of({{0, 0, 0}, {2, -0.5, 0}, {4, 0, 0}, {2, 0, 0.5}}, {0, 1, 2, 0, 2, 3});
  EXPECT_EQ(improve_by_flips(fold, std::vector<uint8_t>(4, 0)), 0u);
}

} // namespace
} // namespace delone
