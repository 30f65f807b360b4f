// The shared edge table on two- and three-triangle cases whose edges are counted by hand.
#include "small_meshes.hpp"

#include <delone_common/edge_table.hpp>

#include <gtest/gtest.h>

namespace delone {
namespace {

std::vector<uint32_t> corners_of(const EdgeTable& t, size_t e) {
  return {t.corners(e).begin(), t.corners(e).end()};
}

// (0, 1, 2) and (0, 2, 3): corners 0..2 run 0->1, 1->2, 2->0; corners 3..5 run 0->2, 2->3, 3->0.
TEST(EdgeTable, TwoTrianglesHaveFiveEdgesOneOfThemShared) {
  const std::vector<uint32_t> triangles{0, 1, 2, 0, 2, 3};
  EdgeTableOptions o;
  o.corner_edges = true;
  const EdgeTable t(triangles, 4, o);
  ASSERT_EQ(t.edge_count(), 5u);
  const std::vector<uint64_t> keys{edge_key(0, 1), edge_key(0, 2), edge_key(0, 3), edge_key(1, 2),
                                   edge_key(2, 3)};
  EXPECT_EQ(t.keys(), keys);
  EXPECT_EQ(t.low(1), 0u);
  EXPECT_EQ(t.high(1), 2u);
  EXPECT_EQ(t.uses(1), 2u);
  EXPECT_EQ(corners_of(t, 1), (std::vector<uint32_t>{2, 3}));
  for (size_t e : {0, 2, 3, 4})
    EXPECT_EQ(t.uses(e), 1u) << "edge " << e << " is on the boundary";
  EXPECT_EQ(t.edge_of(2), 1u);
  EXPECT_EQ(t.edge_of(3), 1u);
  EXPECT_EQ(t.edge_of(4), 4u);
  EXPECT_EQ(t.find(2, 0), 1u);
  EXPECT_EQ(t.find(1, 3), kNoEdge);
}

TEST(EdgeTable, ThreeTrianglesOnOneEdgeAreAllListed) {
  const std::vector<uint32_t> triangles{0, 1, 2, 1, 0, 3, 0, 1, 4};
  const EdgeTable t(triangles, 5);
  const uint32_t e = t.find(0, 1);
  ASSERT_NE(e, kNoEdge);
  EXPECT_EQ(corners_of(t, e), (std::vector<uint32_t>{0, 3, 6}));
  EXPECT_EQ(t.edge_count(), 7u);
}

TEST(EdgeTable, DegenerateTrianglesAreLeftOutOnRequest) {
  const std::vector<uint32_t> triangles{0, 0, 1, 0, 1, 2};
  EXPECT_EQ(EdgeTable(triangles, 3).uses(EdgeTable(triangles, 3).find(0, 1)), 3u);
  EdgeTableOptions o;
  o.skip_degenerate = true, o.corner_edges = true;
  const EdgeTable t(triangles, 3, o);
  EXPECT_EQ(t.edge_count(), 3u);
  EXPECT_EQ(t.uses(t.find(0, 1)), 1u);
  for (uint32_t c = 0; c < 3; ++c)
    EXPECT_EQ(t.edge_of(c), kNoEdge);
  EXPECT_EQ(t.find(0, 0), kNoEdge);
}

TEST(EdgeTable, RebuildingReusesTheTableAndEmptyMeshesHaveNoEdges) {
  EdgeTable t(std::vector<uint32_t>{0, 1, 2}, 3);
  EXPECT_EQ(t.edge_count(), 3u);
  t.build({}, 0);
  EXPECT_EQ(t.edge_count(), 0u);
  t.build(test::planar_grid(2, 2, 1, 1).triangles, 9);
  EXPECT_EQ(t.edge_count(), 16u); // 12 grid edges and 4 diagonals
}

TEST(EdgeTable, OppositeCornersOnlyAcrossManifoldEdges) {
  const std::vector<uint32_t> two{0, 1, 2, 0, 2, 3};
  EXPECT_EQ(EdgeTable(two, 4).manifold_opposites(6),
            (std::vector<uint32_t>{kNoEdge, kNoEdge, 3, 2, kNoEdge, kNoEdge}));
  const std::vector<uint32_t> three{0, 1, 2, 1, 0, 3, 0, 1, 4};
  const std::vector<uint32_t> o = EdgeTable(three, 5).manifold_opposites(9);
  EXPECT_EQ(o[0], kNoEdge) << "the edge 0-1 has three triangles";
  EXPECT_EQ(o[3], kNoEdge);
}

TEST(EdgeTable, CornersStepWithinTheirTriangle) {
  EXPECT_EQ(next_corner(0), 1u);
  EXPECT_EQ(next_corner(2), 0u);
  EXPECT_EQ(next_corner(5), 3u);
  EXPECT_EQ(prev_corner(3), 5u);
  EXPECT_EQ(prev_corner(4), 3u);
}

} // namespace
} // namespace delone
