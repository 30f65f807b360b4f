// The angle repair's moves on a mesh of two triangles over a fine planar sampling: a flip
// where the long diagonal leaves a small angle, nothing where every angle is already good.
#include "small_meshes.hpp"

#include <angle_repair.hpp>
#include <delone_common/farthest_point_sampling.hpp>

#include <gtest/gtest.h>

namespace delone::remesh {
namespace {

constexpr int nx = 40, ny = 10; // fine vertices every 0.1 on [0, 4] x [-0.5, 0.5]
uint32_t at(int i, int j) {
  return uint32_t(j * (nx + 1) + i);
}

struct TwoTriangles {
  SurfaceMesh fine = test::planar_grid(nx, ny, 4, 1);
  MetricGraph graph;
  SurfaceMesh out;
  std::vector<uint32_t> sites, owner;
  explicit TwoTriangles(std::vector<uint32_t> s, std::vector<uint32_t> triangles) : sites(std::move(s)) {
    for (size_t v = 0; v < fine.vertex_count(); ++v)
      fine.positions[3 * v + 1] -= 0.5;
    const MetricTensor identity{1, 0, 0, 1, 0, 1};
    graph = build_metric_graph(fine, std::vector<MetricTensor>(fine.vertex_count(), identity), {});
    for (uint32_t s : sites)
      for (int k = 0; k < 3; ++k)
        out.positions.push_back(fine.positions[3 * s + size_t(k)]);
    out.triangles = std::move(triangles);
    for (uint32_t v = 0; v < fine.vertex_count(); ++v) { // each fine vertex in its nearest cell
      uint32_t best = 0;
      for (uint32_t s = 1; s < sites.size(); ++s)
        if (norm(sub(fine.vertex(v), fine.vertex(sites[s]))) <
            norm(sub(fine.vertex(v), fine.vertex(sites[best]))))
          best = s;
      owner.push_back(best);
    }
  }
  AngleRepairStats repair() {
    return repair_small_angles(out, sites, owner, fine, graph, std::vector<uint8_t>(sites.size(), 0), {});
  }
};

TEST(AngleRepair, FlipsTheLongDiagonalOfARhombus) {
  // (0, 0), (2, -0.5), (4, 0), (2, 0.5) cut along 0-2: 14 degrees; along 1-3: 28 degrees.
  TwoTriangles m({at(0, 5), at(20, 0), at(40, 5), at(20, 10)}, {0, 1, 2, 0, 2, 3});
  ASSERT_LT(test::smallest_angle_of(m.out), 20);
  const AngleRepairStats stats = m.repair();
  EXPECT_EQ(stats.flips, 1u);
  EXPECT_EQ(stats.remaining, 0u);
  EXPECT_FALSE(stats.reverted);
  ASSERT_EQ(m.out.triangle_count(), 2u);
  ASSERT_EQ(m.sites.size(), 4u);
  EXPECT_GE(test::smallest_angle_of(m.out), 20);
  for (size_t t = 0; t < 2; ++t)
    EXPECT_GT(test::normal_z(m.out, t), 0) << "triangle " << t << " turned over";
}

TEST(AngleRepair, LeavesAMeshWithoutSmallAnglesAsItIs) {
  // (0, -0.5), (2, -0.5), (2, 0.5), (0, 0.5): two right triangles, 26.6 degrees at least.
  TwoTriangles m({at(0, 0), at(20, 0), at(20, 10), at(0, 10)}, {0, 1, 2, 0, 2, 3});
  const SurfaceMesh before = m.out;
  const AngleRepairStats stats = m.repair();
  EXPECT_EQ(stats.flips + stats.moves + stats.collapses + stats.splits, 0u);
  EXPECT_EQ(m.out.triangles, before.triangles);
  EXPECT_EQ(m.out.positions, before.positions);
}

} // namespace
} // namespace delone::remesh
