// Feature edges on shapes whose creases, boundaries and corners are known.
#include "small_meshes.hpp"

#include <delone_common/feature_edges.hpp>

#include <gtest/gtest.h>

namespace delone {
namespace {

SurfaceMesh cube() {
  return test::mesh_of(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
       1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7});
}

TEST(FeatureEdges, ACubeHasTwelveCreasesAndEightCorners) {
  const FeatureEdges f = feature_edges(cube(), 30, true);
  EXPECT_EQ(f.crease_edges, 12u); // the face diagonals join coplanar triangles
  EXPECT_EQ(f.boundary_edges, 0u);
  EXPECT_EQ(f.edges.size(), 12u);
  EXPECT_EQ(f.corners, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_TRUE(std::is_sorted(f.edges.begin(), f.edges.end()));
  // The normals of adjacent faces differ by 90 degrees: a larger feature angle sees none.
  EXPECT_TRUE(feature_edges(cube(), 100, true).edges.empty());
  EXPECT_TRUE(feature_edges(cube(), 0, true).edges.empty());
}

TEST(FeatureEdges, ATriangleIsAllBoundaryAndTurnsAtEveryCorner) {
  const SurfaceMesh t = test::mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2});
  const FeatureEdges boundary_only = feature_edges(t, 0, true);
  EXPECT_EQ(boundary_only.boundary_edges, 3u);
  EXPECT_TRUE(boundary_only.corners.empty()); // a loop: two feature edges at each vertex
  // With creases on, the loop turning by 90 and 135 degrees makes each vertex a corner.
  EXPECT_EQ(feature_edges(t, 30, true).corners, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_TRUE(feature_edges(t, 30, false).edges.empty());
}

TEST(FeatureEdges, AFoldedStripKeepsItsCreaseAndItsEnds) {
  // A 6 x 2 grid folded by 90 degrees along y = 1: six crease edges meeting the boundary at
  // their two ends, which are corners (three feature edges each).
  SurfaceMesh m = test::planar_grid(6, 2, 6, 2);
  for (size_t v = 0; v < m.vertex_count(); ++v)
    if (m.positions[3 * v + 1] > 1)
      m.positions[3 * v + 2] = m.positions[3 * v + 1] - 1, m.positions[3 * v + 1] = 1;
  const FeatureEdges f = feature_edges(m, 45, true);
  EXPECT_EQ(f.crease_edges, 6u);
  EXPECT_EQ(f.boundary_edges, 16u);
  EXPECT_EQ(f.corners, (std::vector<uint32_t>{0, 6, 7, 13, 14, 20}));
  const FeatureEdges creases = feature_edges(m, 45, false);
  EXPECT_EQ(creases.edges.size(), 6u);
  EXPECT_EQ(creases.corners, (std::vector<uint32_t>{7, 13})); // a crease's two free ends
}

} // namespace
} // namespace delone
