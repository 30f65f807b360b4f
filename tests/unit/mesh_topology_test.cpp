// plugins/common topology and quality on meshes with known invariants, without the engine.
#include "analytic_shapes.hpp"

#include <delone_common/edge_sort.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/metric_refinement.hpp>
#include <delone_common/surface_sampling.hpp>
#include <delone_common/triangle_quality.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace delone;

namespace {

SurfaceMesh from(const test::Shape& s) {
  return SurfaceMesh{s.positions, s.triangles};
}

TEST(EdgeSort, SameOrderAsAComparisonSort) {
  // A torus's half-edges (each edge twice) with payloads, shuffled, plus repeated pairs.
  const SurfaceMesh m = from(test::torus(1, 0.4, 40, 20));
  std::vector<std::pair<uint64_t, uint32_t>> pairs;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j)
      pairs.push_back({edge_key(m.triangles[3 * t + size_t(j)], m.triangles[3 * t + size_t(j + 1) % 3]),
                       uint32_t((7919 * t + size_t(j)) % 1000)});
  pairs.insert(pairs.end(), pairs.begin(), pairs.begin() + 100);
  std::shuffle(pairs.begin(), pairs.end(), std::mt19937(3));
  std::vector<std::pair<uint64_t, uint32_t>> expected = pairs;
  std::sort(expected.begin(), expected.end());
  sort_edge_pairs(pairs, m.vertex_count());
  EXPECT_EQ(pairs, expected);
  std::vector<std::pair<uint64_t, uint32_t>> none;
  sort_edge_pairs(none, 0);
  EXPECT_TRUE(none.empty());
}

TEST(Topology, EulerAndGenusOfSphereTorusAndDisk) {
  const Topology s = compute_topology(from(test::icosphere(1, 3)));
  EXPECT_EQ(s.euler, 2);
  EXPECT_EQ(s.genus, 0);
  EXPECT_TRUE(s.closed() && s.manifold() && s.orientable && s.consistently_oriented);
  const Topology t = compute_topology(from(test::torus(2, 1, 20, 10)));
  EXPECT_EQ(t.euler, 0);
  EXPECT_EQ(t.genus, 1);
  const Topology d = compute_topology(from(test::grid(5)));
  EXPECT_EQ(d.boundary_loops, 1u);
  EXPECT_EQ(d.genus, 0);
  EXPECT_EQ(d.euler, 1);
}

TEST(Topology, FlippedFaceIsInconsistentButOrientable) {
  auto s = from(test::icosphere(1, 1));
  std::swap(s.triangles[0], s.triangles[1]);
  const Topology t = compute_topology(s);
  EXPECT_FALSE(t.consistently_oriented);
  EXPECT_TRUE(t.orientable);
  EXPECT_EQ(t.genus, 0);
}

TEST(Topology, TwoComponentsAndDegenerateFaces) {
  auto a = from(test::icosphere(1, 1));
  const auto b = from(test::icosphere(1, 1));
  const uint32_t base = uint32_t(a.vertex_count());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (uint32_t i : b.triangles)
    a.triangles.push_back(i + base);
  a.triangles.insert(a.triangles.end(), {0, 0, 1});
  const Topology t = compute_topology(a);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.degenerate_faces, 1u);
  EXPECT_FALSE(t.manifold());
}

TEST(Quality, AnglesOfKnownTriangles) {
  const auto eq = triangle_angles({0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0});
  for (double a : eq)
    EXPECT_NEAR(a, 60.0, 1e-12);
  EXPECT_NEAR(triangle_aspect_ratio({0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}), 1.0, 1e-12);
  const auto right = triangle_angles({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_NEAR(right[0], 90.0, 1e-12);
  EXPECT_NEAR(right[1], 45.0, 1e-12);
}

TEST(Sampling, DeterministicAndOnTheSurface) {
  const auto s = from(test::icosphere(2, 4));
  const auto a = sample_surface(s, 1000, 5), b = sample_surface(s, 1000, 5), c = sample_surface(s, 1000, 6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  ASSERT_EQ(a.size(), s.positions.size() + 3000);
  for (size_t i = 0; i < a.size(); i += 3) {
    const double r = std::sqrt(a[i] * a[i] + a[i + 1] * a[i + 1] + a[i + 2] * a[i + 2]);
    EXPECT_LE(r, 2.0 + 1e-12);
    EXPECT_GE(r, 2.0 * 0.99);
  }
}

} // namespace
