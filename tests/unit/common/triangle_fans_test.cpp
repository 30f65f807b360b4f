// The mutable connectivity: flip, split and collapse with their checks, and the journal, on
// cases of two to eight triangles.
#include "small_meshes.hpp"

#include <delone_common/triangle_fans.hpp>

#include <gtest/gtest.h>

namespace delone {
namespace {

// Every living triangle is in the fan of each of its corners, and nothing else is in a fan.
void expect_consistent(const TriangleFans& f) {
  size_t entries = 0, alive = 0;
  for (uint32_t v = 0; v < f.vertex_count(); ++v) {
    for (uint32_t t : f.fan(v)) {
      ASSERT_TRUE(f.alive(t)) << "removed triangle " << t << " in the fan of " << v;
      const auto c = f.corners(t);
      EXPECT_TRUE(std::count(c.begin(), c.end(), v)) << "triangle " << t << " is in the fan of " << v;
    }
    entries += f.fan(v).size();
  }
  for (uint32_t t = 0; t < f.triangle_count(); ++t)
    alive += f.alive(t);
  EXPECT_EQ(entries, 3 * alive);
}

std::vector<std::vector<uint32_t>> fans_of(const TriangleFans& f) {
  std::vector<std::vector<uint32_t>> all;
  for (uint32_t v = 0; v < f.vertex_count(); ++v)
    all.push_back(f.fan(v));
  return all;
}

// (0, 1, 2) and (0, 2, 3), the rhombus of the flip test: the edge 2 -> 0 is corner 2 of t0.
TEST(TriangleFans, FlipTurnsTheSharedEdgeAndKeepsTheWinding) {
  SurfaceMesh m = test::mesh_of({{0, 0, 0}, {2, -0.5, 0}, {4, 0, 0}, {2, 0.5, 0}}, {0, 1, 2, 0, 2, 3});
  TriangleFans f(m.triangles, 4);
  const auto q = f.diamond(0, 2);
  ASSERT_TRUE(q);
  EXPECT_EQ((std::array{q->t, q->u, q->a, q->b, q->c, q->d}), (std::array<uint32_t, 6>{0, 1, 2, 0, 1, 3}));
  ASSERT_TRUE(f.can_flip(*q));
  f.flip(*q);
  EXPECT_EQ(m.triangles, (std::vector<uint32_t>{2, 3, 1, 3, 0, 1}));
  EXPECT_FALSE(f.has_edge(0, 2));
  EXPECT_TRUE(f.has_edge(1, 3));
  EXPECT_EQ(f.edge_uses(1, 3), 2u);
  for (size_t t = 0; t < 2; ++t)
    EXPECT_GT(test::normal_z(m, t), 0) << "triangle " << t << " turned over";
  expect_consistent(f);
  EXPECT_EQ(f.ring(0), (std::vector<uint32_t>{1, 3}));
}

TEST(TriangleFans, NoDiamondOnABoundaryANonManifoldOrADisagreeingEdge) {
  std::vector<uint32_t> one{0, 1, 2};
  EXPECT_FALSE(TriangleFans(one, 3).diamond(0, 0));
  std::vector<uint32_t> three{0, 1, 2, 1, 0, 3, 0, 1, 4};
  EXPECT_FALSE(TriangleFans(three, 5).diamond(0, 0));
  std::vector<uint32_t> disagree{0, 1, 2, 0, 1, 3}; // both run 0 -> 1
  EXPECT_FALSE(TriangleFans(disagree, 4).diamond(0, 0));
  std::vector<uint32_t> agree{0, 1, 2, 1, 0, 3};
  EXPECT_TRUE(TriangleFans(agree, 4).diamond(0, 0));
}

// A tetrahedron: each edge's apexes are joined already, so no flip; and merging an edge's
// ends would leave two triangles on three vertices, so no collapse either.
TEST(TriangleFans, ATetrahedronCanNeitherFlipNorCollapse) {
  std::vector<uint32_t> tet{0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  TriangleFans f(tet, 4);
  for (uint32_t t = 0; t < 4; ++t)
    for (int j = 0; j < 3; ++j) {
      const auto q = f.diamond(t, j);
      ASSERT_TRUE(q);
      EXPECT_FALSE(f.can_flip(*q));
    }
  EXPECT_FALSE(f.collapse_candidate(0, 1));
}

TEST(TriangleFans, SplitMakesFourTrianglesAroundTheNewVertex) {
  SurfaceMesh m = test::mesh_of({{0, 0, 0}, {2, -0.5, 0}, {4, 0, 0}, {2, 0.5, 0}}, {0, 1, 2, 0, 2, 3});
  const std::vector<uint32_t> before = m.triangles;
  TriangleFans f(m.triangles, 4);
  f.begin();
  const uint32_t v = f.split(*f.diamond(0, 2));
  EXPECT_EQ(v, 4u);
  m.positions.insert(m.positions.end(), {2, 0, 0}); // the midpoint of 0-2
  EXPECT_EQ(f.triangle_count(), 4u);
  EXPECT_EQ(f.fan(4).size(), 4u);
  EXPECT_FALSE(f.has_edge(0, 2));
  for (uint32_t w = 0; w < 4; ++w)
    EXPECT_TRUE(f.has_edge(w, 4)) << w;
  for (size_t t = 0; t < 4; ++t)
    EXPECT_GT(test::normal_z(m, t), 0) << "triangle " << t << " turned over";
  expect_consistent(f);
  f.undo();
  EXPECT_EQ(m.triangles, before);
  EXPECT_EQ(f.vertex_count(), 4u);
  EXPECT_EQ(f.triangle_count(), 2u);
  expect_consistent(f);
}

// A 2 x 2 grid: vertex 4 is the middle, every square cut from (i, j) to (i + 1, j + 1).
TEST(TriangleFans, CollapseMergesAnInteriorEdgeAndUndoRestoresEveryFan) {
  SurfaceMesh m = test::planar_grid(2, 2, 2, 2);
  const std::vector<uint32_t> before = m.triangles;
  TriangleFans f(m.triangles, 9);
  const auto fans_before = fans_of(f);
  const auto q = f.collapse_candidate(4, 5); // the middle and the middle of the right side
  ASSERT_TRUE(q);
  EXPECT_EQ(q->shared.size(), 2u);
  EXPECT_EQ(q->apexes, (std::vector<uint32_t>{1, 8}));
  EXPECT_EQ(q->region, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 7, 8}));
  f.begin();
  f.collapse(*q);
  EXPECT_TRUE(f.fan(5).empty());
  EXPECT_EQ(f.fan(4), q->merged);
  size_t alive = 0;
  for (uint32_t t = 0; t < f.triangle_count(); ++t)
    alive += f.alive(t);
  EXPECT_EQ(alive, 6u);
  EXPECT_TRUE(f.has_edge(4, 2));
  expect_consistent(f);
  f.undo();
  EXPECT_EQ(m.triangles, before);
  EXPECT_EQ(fans_of(f), fans_before);
  expect_consistent(f);
}

// 0 and 1 share the neighbour 3 without a triangle on 0, 1, 3: merging them would pinch the
// surface, so the link condition refuses.
TEST(TriangleFans, TheLinkConditionRefusesAPinch) {
  std::vector<uint32_t> t{0, 1, 2, 0, 5, 3, 3, 6, 1};
  TriangleFans f(t, 7);
  EXPECT_FALSE(f.collapse_candidate(0, 1));
  // With the triangle (0, 3, 1) closing the gap, 0 and 1 share exactly their apexes 2 and 3;
  // merged, their fans (one more triangle at 0) leave three triangles.
  std::vector<uint32_t> closed{0, 1, 2, 0, 5, 3, 3, 6, 1, 0, 3, 1, 0, 2, 7};
  EXPECT_TRUE(TriangleFans(closed, 8).collapse_candidate(0, 1));
  closed.resize(12); // without (0, 2, 7): two triangles would be left on three vertices
  EXPECT_FALSE(TriangleFans(closed, 8).collapse_candidate(0, 1));
}

TEST(TriangleFans, FlipUndoIsExact) {
  SurfaceMesh m = test::mesh_of({{0, 0, 0}, {2, -0.5, 0}, {4, 0, 0}, {2, 0.5, 0}}, {1, 2, 0, 3, 0, 2});
  const std::vector<uint32_t> before = m.triangles;
  TriangleFans f(m.triangles, 4);
  const auto fans_before = fans_of(f);
  f.begin();
  f.flip(*f.diamond(0, 1));
  EXPECT_NE(m.triangles, before);
  f.undo();
  EXPECT_EQ(m.triangles, before);
  EXPECT_EQ(fans_of(f), fans_before);
  f.begin();
  f.flip(*f.diamond(0, 1));
  f.commit();
  f.undo(); // nothing recorded since the commit
  EXPECT_NE(m.triangles, before);
}

} // namespace
} // namespace delone
