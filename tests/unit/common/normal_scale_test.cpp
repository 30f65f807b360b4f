// The neighbourhood scale of normal estimation on surfaces whose noise and spacing are known:
// a noisy plane (the noise and spacing measured, the k the rule gives, the averaging past the
// bound), a noisy sphere (its curvature term against the analytic one) and a clean sphere (no
// noise seen: the smallest neighbourhood); averaging normals over a neighbourhood.
#include <delone_common/normal_estimation.hpp>
#include <delone_common/normal_scale.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace delone {
namespace {

// n points uniform on the unit square, moved across it by Gaussian noise of deviation sigma.
std::vector<double> noisy_plane(size_t n, double sigma) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, sigma);
  std::vector<double> xyz;
  for (size_t i = 0; i < n; ++i)
    xyz.insert(xyz.end(), {u(rng), u(rng), sigma > 0 ? g(rng) : 0.0});
  return xyz;
}

TEST(NormalScale, MeasuresTheNoiseAndSpacingOfANoisyPlane) {
  const size_t n = 40000;
  const double h = std::sqrt(1.0 / double(n)); // the spacing: one sample per h^2
  for (const double ratio : {0.2, 0.4, 0.8}) {
    SCOPED_TRACE(ratio);
    const std::vector<double> xyz = noisy_plane(n, ratio * h);
    const PointIndex index(xyz);
    const NormalScale s = choose_normal_scale(index, xyz);
    ASSERT_TRUE(s.measured);
    EXPECT_EQ(s.probes, 16384u);
    EXPECT_NEAR(s.spacing / h, 1.0, 0.03);
    // Within 5%, 10% at 0.4 (the 16 nearest, taken under half a spacing of noise, reach 6
    // deviations) and 12% at 0.8 (the 32 nearest reach 4: the tails are cut).
    const double tolerance = ratio < 0.4 ? 0.05 : ratio < 0.8 ? 0.1 : 0.12;
    EXPECT_NEAR(s.noise / (ratio * h), 1.0, tolerance);
    EXPECT_NEAR(s.noise_ratio / ratio, 1.0, tolerance);
    // A plane does not bend (the out-of-plane spread does not grow from 32 to 64 points), so
    // no neighbourhood is too large: the largest allowed.
    EXPECT_LT(s.curvature_ratio, 0.15);
    EXPECT_EQ(s.k, 64u);
    // The noise alone asks for 71.4 x the measured ratio (14, 28 and 51 here: 0.8 measures
    // 0.72), under 64: not averaged; with at most 16 neighbours it is over the bound by 1.8
    // and 3.2 times at 0.4 and 0.8: averaged 1 + floor(log2) = 1 and 2 times.
    EXPECT_EQ(s.averaging_passes, 0);
    NormalScaleOptions o;
    o.max_k = 16;
    const NormalScale capped = choose_normal_scale(index, xyz, o);
    EXPECT_EQ(capped.k, 16u);
    EXPECT_EQ(capped.averaging_passes, ratio < 0.4 ? 0 : ratio < 0.8 ? 1 : 2);
  }
}

// Averaging over the neighbourhood: a noisy plane's normals come closer to the plane's, a
// clean plane's stay exactly, opposite neighbours count with their sign turned, and a point
// without a normal stays without.
TEST(NormalScale, AveragingNormalsOverTheNeighbourhood) {
  const std::vector<double> xyz = noisy_plane(20000, 0.5 * std::sqrt(1.0 / 20000));
  const PointIndex index(xyz);
  const NeighborGraph graph = knn_graph(index, xyz, 11);
  const auto mean_angle = [](const std::vector<double>& n) {
    double sum = 0;
    for (size_t i = 0; i < n.size(); i += 3)
      sum += std::acos(std::min(1.0, std::abs(n[i + 2])));
    return sum / double(n.size() / 3);
  };
  std::vector<double> normals = pca_normals(xyz, graph);
  for (size_t i = 0; i < normals.size(); i += 6)
    for (int c = 0; c < 3; ++c)
      normals[i + size_t(c)] = -normals[i + size_t(c)]; // unoriented: every other one flipped
  const double before = mean_angle(normals);
  average_normals(normals, graph, 1);
  const double once = mean_angle(normals);
  average_normals(normals, graph, 1);
  EXPECT_LT(once, 0.6 * before);
  EXPECT_LT(mean_angle(normals), once);
  std::vector<double> flat(xyz.size(), 0.0);
  for (size_t i = 0; i < flat.size(); i += 3)
    flat[i + 2] = i % 2 ? 1 : -1;
  flat[0] = flat[1] = flat[2] = 0; // point 0: no normal
  average_normals(flat, graph, 2);
  EXPECT_EQ(flat[2], 0.0);
  for (size_t i = 3; i < flat.size(); i += 3)
    ASSERT_EQ(std::abs(flat[i + 2]), 1.0) << i / 3;
}

// n points uniform on the sphere of radius r, moved along the radius by noise of deviation sigma.
std::vector<double> noisy_sphere(size_t n, double r, double sigma) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> xyz;
  for (size_t i = 0; i < n; ++i) {
    const double p[3] = {g(rng), g(rng), g(rng)};
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), m = (r + sigma * g(rng)) / l;
    xyz.insert(xyz.end(), {m * p[0], m * p[1], m * p[2]});
  }
  return xyz;
}

// On a sphere of radius R, a cap of k samples (disk radius a, a^2 = k h^2 / pi) has heights
// a^2 / (2 R) at its rim: their variance about the best plane is a^4 / (48 R^2), so from 32 to
// 64 points it grows by (64^2 - 32^2) h^4 / (48 pi^2 R^2) = 6.48 h^4 / R^2.
TEST(NormalScale, MeasuresTheCurvatureOfANoisySphere) {
  const size_t n = 20000;
  const double radius = 2, h = std::sqrt(4 * M_PI * radius * radius / double(n)), sigma = 0.1 * h;
  const std::vector<double> xyz = noisy_sphere(n, radius, sigma);
  const PointIndex index(xyz);
  const NormalScale s = choose_normal_scale(index, xyz);
  ASSERT_TRUE(s.measured);
  EXPECT_NEAR(s.noise / sigma, 1.0, 0.1);
  EXPECT_NEAR(s.curvature_ratio / (6.48 * std::pow(h, 4) / (radius * radius * sigma * sigma)), 1.0, 0.1);
}

TEST(NormalScale, ACleanSphereGetsTheSmallestNeighbourhood) {
  const std::vector<double> xyz = noisy_sphere(20000, 1, 0);
  const PointIndex index(xyz);
  const NormalScale s = choose_normal_scale(index, xyz);
  ASSERT_TRUE(s.measured);
  EXPECT_LT(s.noise_ratio, 0.05);
  EXPECT_EQ(s.k, 6u);
  NormalScaleOptions o;
  o.min_k = 12;
  EXPECT_EQ(choose_normal_scale(index, xyz, o).k, 12u);
}

TEST(NormalScale, SetsTooSmallToMeasure) {
  const std::vector<double> xyz = noisy_plane(100, 0.01);
  const PointIndex index(xyz);
  const NormalScale s = choose_normal_scale(index, xyz);
  EXPECT_FALSE(s.measured);
  EXPECT_EQ(s.k, 6u);
  const std::vector<double> four = noisy_plane(4, 0.01);
  const PointIndex small(four);
  EXPECT_EQ(choose_normal_scale(small, four).k, 3u);
}

} // namespace
} // namespace delone
