// The point-set normals against CGAL 5.5's on the same points and the same k: the same
// neighbourhoods (each point and its k nearest others, CGAL's count) give the same fits.
#include <delone_common/normal_estimation.hpp>
#include <delone_common/voronoi_covariance.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>
#include <CGAL/vcm_estimate_normals.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

namespace delone {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Item = std::pair<K::Point_3, K::Vector_3>;

// 3000 points of an ellipsoid (semi-axes 1, 0.7, 0.4), moved along the normal by Gaussian
// noise of 0.3% of its size: curved, anisotropic, noisy.
std::vector<double> noisy_ellipsoid() {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<double> xyz;
  for (int i = 0; i < 3000; ++i) {
    double d[3] = {gauss(rng), gauss(rng), gauss(rng)};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double p[3] = {d[0] / l, 0.7 * d[1] / l, 0.4 * d[2] / l};
    const double g[3] = {p[0], p[1] / 0.49, p[2] / 0.16}; // gradient direction
    const double lg = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    const double t = 0.003 * gauss(rng);
    for (int c = 0; c < 3; ++c)
      xyz.push_back(p[c] + t * g[c] / lg);
  }
  return xyz;
}

// The largest angle, in degrees, between Delone's and CGAL's unoriented normals.
double largest_difference(const std::vector<double>& ours, const std::vector<Item>& theirs) {
  double worst = 0;
  for (size_t i = 0; i < theirs.size(); ++i) {
    const K::Vector_3 n = theirs[i].second;
    const double l = std::sqrt(n.squared_length());
    const double c = std::abs(ours[3 * i] * n.x() + ours[3 * i + 1] * n.y() + ours[3 * i + 2] * n.z()) / l;
    worst = std::max(worst, std::acos(std::min(1.0, c)) * 180 / M_PI);
  }
  return worst;
}

std::vector<Item> items(const std::vector<double>& xyz) {
  std::vector<Item> points;
  for (size_t i = 0; i < xyz.size(); i += 3)
    points.push_back({K::Point_3(xyz[i], xyz[i + 1], xyz[i + 2]), K::Vector_3(0, 0, 0)});
  return points;
}

const auto kParams = CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Item>())
                         .normal_map(CGAL::Second_of_pair_property_map<Item>());

TEST(NormalsAgainstCgal, JetEqualsJetEstimateNormalsAtEqualKAndDegree) {
  const std::vector<double> xyz = noisy_ellipsoid();
  const PointIndex index(xyz);
  for (const unsigned k : {10u, 18u, 30u}) {
    const std::vector<double> ours = jet_normals(xyz, normal_neighbourhoods(index, xyz, k), 2);
    std::vector<Item> theirs = items(xyz);
    CGAL::jet_estimate_normals<CGAL::Sequential_tag>(theirs, k, kParams.degree_fitting(2));
    EXPECT_LT(largest_difference(ours, theirs), 1e-4) << "k = " << k;
  }
}

TEST(NormalsAgainstCgal, PcaEqualsPcaEstimateNormalsAtEqualK) {
  const std::vector<double> xyz = noisy_ellipsoid();
  const PointIndex index(xyz);
  const std::vector<double> ours = pca_normals(xyz, normal_neighbourhoods(index, xyz, 18));
  std::vector<Item> theirs = items(xyz);
  CGAL::pca_estimate_normals<CGAL::Sequential_tag>(theirs, 18, kParams);
  EXPECT_LT(largest_difference(ours, theirs), 1e-4);
}

// The Voronoi covariance measure: the same cells (CGAL's icosahedron cut by the Delaunay
// neighbours' bisectors), the same convolution and the same principal axis at the same radii.
TEST(NormalsAgainstCgal, VcmEqualsVcmEstimateNormalsAtEqualRadii) {
  const std::vector<double> xyz = noisy_ellipsoid();
  const PointIndex index(xyz);
  std::vector<Item> theirs = items(xyz);
  const double spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(theirs, 6, kParams);
  EXPECT_NEAR(average_spacing(xyz, index, 6), spacing, 1e-12 * spacing);
  for (const auto& [offset, convolution] : {std::pair{3.0, 2.0}, std::pair{8.0, 0.0}, std::pair{1.5, 4.0}}) {
    std::vector<Item> cgal = items(xyz);
    CGAL::vcm_estimate_normals(cgal, offset * spacing, convolution * spacing, kParams);
    const VcmNormals ours = vcm_normals(xyz, {offset * spacing, convolution * spacing, 0, false});
    EXPECT_EQ(ours.failed_cells, 0u);
    EXPECT_LT(largest_difference(ours.normals, cgal), 1e-4)
        << "offset " << offset << ", convolution " << convolution;
  }
}

// The neighbourhoods count the point and k others, and stop at the whole set.
TEST(NormalsAgainstCgal, NeighbourhoodsHoldThePointAndKOthers) {
  const std::vector<double> xyz = noisy_ellipsoid();
  const PointIndex index(xyz);
  const NeighborGraph g = normal_neighbourhoods(index, xyz, 18);
  EXPECT_EQ(g.k, 19u);
  EXPECT_EQ(g.row(5)[0], 5u);
  const std::vector<double> four(xyz.begin(), xyz.begin() + 12);
  EXPECT_EQ(normal_neighbourhoods(PointIndex(four), four, 18).k, 4u);
}

} // namespace
} // namespace delone
