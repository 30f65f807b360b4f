// The convex cell: the icosahedron it starts from, cuts that keep, remove or empty it, and
// the moments of the polytopes whose answers are known (a cube, half an icosahedron).
#include <delone_common/convex_cell.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace delone {
namespace {

using Vec = Eigen::Vector3d;

// A regular icosahedron of inradius 1: edge a = 12 / (3 sqrt 3 + sqrt 15), volume 5 (3 + sqrt 5) a^3 / 12.
double icosahedron_volume() {
  const double a = 12 / (3 * std::sqrt(3.0) + std::sqrt(15.0));
  return 5 * (3 + std::sqrt(5.0)) * a * a * a / 12;
}

TEST(ConvexCell, CutsABoxToTheIcosahedronOfTheGivenInradius) {
  ConvexCell cell;
  cell.reset_to_box(Vec(1, 2, 3), 2.0);
  cell.clip_to_icosahedron(Vec(1, 2, 3), 1.0);
  EXPECT_FALSE(cell.failed());
  EXPECT_GE(cell.vertex_count(), 12u); // 12 corners of five planes, as triangles of three
  double volume = 0;
  const Eigen::Matrix3d m = cell.covariance_about(Vec(1, 2, 3), &volume);
  EXPECT_NEAR(volume, icosahedron_volume(), 1e-12);
  // Icosahedral symmetry: the second moment is isotropic.
  EXPECT_NEAR(m(0, 0), m(1, 1), 1e-12);
  EXPECT_NEAR(m(1, 1), m(2, 2), 1e-12);
  EXPECT_NEAR(m(0, 1), 0, 1e-12);
  // The circumradius of an icosahedron is 1.2584 times its inradius.
  EXPECT_NEAR(cell.radius_about(Vec(1, 2, 3)), 1.2584, 1e-4);
}

TEST(ConvexCell, SixCutsInsideLeaveACubeWithItsMoments) {
  ConvexCell cell;
  cell.reset_to_box(Vec::Zero(), 2.0);
  cell.clip_to_icosahedron(Vec::Zero(), 1.0);
  for (int axis = 0; axis < 3; ++axis)
    for (double s : {1.0, -1.0})
      EXPECT_TRUE(cell.clip(s * Vec::Unit(axis), 0.5));
  double volume = 0;
  const Eigen::Matrix3d m = cell.covariance_about(Vec::Zero(), &volume);
  EXPECT_NEAR(volume, 1.0, 1e-12);
  EXPECT_TRUE(m.isApprox(Eigen::Matrix3d::Identity() / 12.0, 1e-12));
  EXPECT_EQ(cell.vertex_count(), 8u);
  EXPECT_NEAR(cell.radius_about(Vec::Zero()), std::sqrt(0.75), 1e-12);
  // About a corner: the parallel axis theorem, integral of (x - p)(x - p)^T = M + V p p^T.
  const Vec p(0.5, 0.5, 0.5);
  EXPECT_TRUE(
      cell.covariance_about(p).isApprox(Eigen::Matrix3d::Identity() / 12.0 + p * p.transpose(), 1e-12));
}

TEST(ConvexCell, ACutThroughTheCentreHalvesItAndOneOutsideChangesNothing) {
  ConvexCell cell;
  cell.reset_to_box(Vec::Zero(), 4.0);
  cell.clip_to_icosahedron(Vec::Zero(), 2.0);
  EXPECT_FALSE(cell.clip(Vec(0, 0, 1), 5.0)); // beyond the circumradius
  EXPECT_TRUE(cell.clip(Vec(1, 0, 0), 0.0));
  double volume = 0;
  cell.covariance_about(Vec::Zero(), &volume);
  EXPECT_NEAR(volume, 8 * icosahedron_volume() / 2, 1e-10);
  EXPECT_FALSE(cell.empty());
}

TEST(ConvexCell, ACutBeyondEveryVertexEmptiesIt) {
  ConvexCell cell;
  cell.reset_to_box(Vec::Zero(), 1.0);
  EXPECT_EQ(cell.vertex_count(), 8u);
  EXPECT_TRUE(cell.clip(Vec(0, 1, 0), -2.0));
  EXPECT_TRUE(cell.empty());
  EXPECT_FALSE(cell.failed());
  EXPECT_EQ(cell.radius_about(Vec::Zero()), 0.0);
  EXPECT_TRUE(cell.covariance_about(Vec::Zero()).isZero());
  cell.reset_to_box(Vec::Zero(), 1.0);
  cell.clip_to_icosahedron(Vec::Zero(), 0.0); // no ball
  EXPECT_TRUE(cell.empty());
}

// Many random cuts that keep a ball about the centre: the cell stays a valid polytope (no
// cut breaks its boundary), its volume falls at every cut and stays above the ball's.
TEST(ConvexCell, RandomCutsKeepAValidShrinkingPolytope) {
  ConvexCell cell;
  cell.reset_to_box(Vec::Zero(), 1.0);
  std::srand(3);
  double last = 1e9;
  for (int c = 0; c < 60; ++c) {
    const Vec n = Vec::Random().normalized();
    const double offset = 0.2 + 0.8 * double(std::rand()) / RAND_MAX;
    cell.clip(n, offset);
    ASSERT_FALSE(cell.empty());
    ASSERT_FALSE(cell.failed());
    double volume = 0;
    cell.covariance_about(Vec::Zero(), &volume);
    EXPECT_LE(volume, last + 1e-12);
    EXPECT_GT(volume, 0.0);
    last = volume;
  }
  // The ball of radius 0.2 lies inside every cut: the volume cannot be below it.
  EXPECT_GT(last, 4.0 / 3.0 * M_PI * 0.008);
}

} // namespace
} // namespace delone
