// The Voronoi dual on a hand-labelled grid: four quadrant cells meeting at the centre give two
// triangles; an orphan piece, an island cell and the annulus around it are each named.
#include "small_meshes.hpp"

#include <delone_common/farthest_point_sampling.hpp>
#include <delone_common/voronoi_dual.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace delone {
namespace {

constexpr int n = 7; // 8 x 8 vertices on [0, 7]^2
uint32_t at(int i, int j) {
  return uint32_t(j * (n + 1) + i);
}

struct Labelled {
  SurfaceMesh fine = test::planar_grid(n, n, n, n);
  MetricGraph graph;
  std::vector<uint32_t> owner, sites{at(2, 2), at(5, 2), at(2, 5), at(5, 5)};
  std::vector<double> distance;
  Labelled() {
    const MetricTensor identity{1, 0, 0, 1, 0, 1};
    graph = build_metric_graph(fine, std::vector<MetricTensor>(fine.vertex_count(), identity), {});
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        owner.push_back(uint32_t((i >= 4) + 2 * (j >= 4)));
  }
  VoronoiDual dual() {
    distance.resize(fine.vertex_count());
    for (uint32_t v = 0; v < fine.vertex_count(); ++v)
      distance[v] = norm(sub(fine.vertex(v), fine.vertex(sites[owner[v]])));
    return voronoi_dual(fine, graph, owner, distance, sites);
  }
};

std::vector<std::array<uint32_t, 3>> triangles_of(const VoronoiDual& d) {
  std::vector<std::array<uint32_t, 3>> t;
  for (size_t i = 0; i < d.triangles.size(); i += 3)
    t.push_back({d.triangles[i], d.triangles[i + 1], d.triangles[i + 2]});
  std::sort(t.begin(), t.end());
  return t;
}

TEST(VoronoiDual, FourQuadrantsMeetInTwoTrianglesFacingLikeTheGrid) {
  Labelled l;
  const VoronoiDual d = l.dual();
  // The centre square's diagonal runs from cell 0 to cell 3, so its triangles are 0 1 3 and
  // 0 3 2 (each turned to start at its smallest site).
  EXPECT_EQ(triangles_of(d), (std::vector<std::array<uint32_t, 3>>{{0, 1, 3}, {0, 3, 2}}));
  EXPECT_TRUE(d.manifold());
  EXPECT_EQ(d.orphan_pieces, 0u);
  EXPECT_EQ(d.non_disk_cells, 0u);
  EXPECT_EQ(d.non_manifold_edges, 0u);
  EXPECT_EQ(d.non_manifold_vertices, 0u);
  EXPECT_EQ(d.lonely_sites, 0u);
  EXPECT_EQ(d.missing_dual_edges, 0u);
  EXPECT_EQ(d.thin_boundary_loops, 0u);
  SurfaceMesh out;
  for (uint32_t s : l.sites)
    for (int k = 0; k < 3; ++k)
      out.positions.push_back(l.fine.positions[3 * s + size_t(k)]);
  out.triangles = d.triangles;
  for (size_t t = 0; t < out.triangle_count(); ++t)
    EXPECT_GT(test::normal_z(out, t), 0) << "dual triangle " << t << " faces away from the grid";
}

TEST(VoronoiDual, AnOrphanPieceIsNamedAndItsVertexInsertedToRepairIt) {
  Labelled l;
  l.owner[at(0, 0)] = 3; // a piece of cell 3 in cell 0's corner, apart from its site
  const VoronoiDual d = l.dual();
  EXPECT_EQ(d.orphan_pieces, 1u);
  EXPECT_EQ(d.non_disk_cells, 0u); // cell 0 without its corner is still a disk
  EXPECT_FALSE(d.manifold());
  EXPECT_EQ(d.repairs, (std::vector<uint32_t>{at(0, 0)}));
}

TEST(VoronoiDual, AnIslandCellHasNoTriangleAndLeavesAnAnnulus) {
  Labelled l;
  l.sites.push_back(at(1, 1)); // a fifth site alone inside cell 0
  l.owner[at(1, 1)] = 4;
  const VoronoiDual d = l.dual();
  EXPECT_EQ(d.lonely_sites, 1u);
  EXPECT_EQ(d.non_disk_cells, 1u); // cell 0 around it: Euler characteristic 0
  EXPECT_EQ(d.orphan_pieces, 0u);
  EXPECT_FALSE(d.manifold());
  EXPECT_EQ(triangles_of(d).size(), 2u);
}

} // namespace
} // namespace delone
