// plugins/common's repair on small hand-made cases whose answer is known, and on analytic
// shapes cut into soups: each pass's count, and the result checked by compute_topology.
#include "analytic_shapes.hpp"

#include <delone_common/mesh_repair.hpp>
#include <delone_common/mesh_topology.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace delone;

namespace {

SurfaceMesh from(const test::Shape& s) {
  return SurfaceMesh{s.positions, s.triangles};
}

// Every triangle with its own three corners, as STL and glTF with hard edges store meshes.
SurfaceMesh soup(const SurfaceMesh& m) {
  SurfaceMesh s;
  for (uint32_t v : m.triangles) {
    s.triangles.push_back(static_cast<uint32_t>(s.vertex_count()));
    for (int k = 0; k < 3; ++k)
      s.positions.push_back(m.positions[3 * v + k]);
  }
  return s;
}

double signed_volume(const SurfaceMesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto f = m.triangle(t);
    v += dot(m.vertex(f[0]), cross(m.vertex(f[1]), m.vertex(f[2]))) / 6;
  }
  return v;
}

TEST(MeshRepair, WeldsASoupBackIntoTheClosedSphereItCameFrom) {
  const SurfaceMesh sphere = from(test::icosphere(1, 3));
  const RepairedMesh r = repair_mesh(soup(sphere), {});
  EXPECT_EQ(r.mesh.vertex_count(), sphere.vertex_count());
  EXPECT_EQ(r.counts.welded_vertices, 3 * sphere.triangle_count() - sphere.vertex_count());
  const Topology t = compute_topology(r.mesh);
  EXPECT_TRUE(t.closed() && t.manifold() && t.consistently_oriented);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.genus, 0);
  EXPECT_GT(signed_volume(r.mesh), 0);
  EXPECT_FALSE(r.counts.flipped_faces);
  // Each corner remembers the soup vertex it was.
  for (size_t c = 0; c < r.corner_source.size(); ++c)
    EXPECT_EQ(r.corner_source[c], c);
}

TEST(MeshRepair, WeldsWithinATolerance) {
  SurfaceMesh s = soup(from(test::torus(1, 0.4, 24, 12)));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1e-7, 1e-7);
  for (double& x : s.positions)
    x += jitter(rng);
  EXPECT_FALSE(compute_topology(repair_mesh(s, {}).mesh).closed()); // exact weld: nothing joins
  RepairOptions o;
  o.weld_tolerance = 1e-5;
  const Topology t = compute_topology(repair_mesh(s, o).mesh);
  EXPECT_TRUE(t.closed() && t.manifold());
  EXPECT_EQ(t.genus, 1);
}

TEST(MeshRepair, RemovesRepeatedVertexAndDuplicateFaces) {
  SurfaceMesh m = from(test::icosphere(1, 1));
  const size_t n = m.triangle_count();
  m.triangles.insert(m.triangles.end(), {0, 0, 1, 2, 3, 3}); // two repeated-vertex faces
  m.triangles.insert(m.triangles.end(), {m.triangles[3], m.triangles[5], m.triangles[4]}); // face 1 reversed
  const RepairedMesh r = repair_mesh(m, {});
  EXPECT_EQ(r.counts.repeated_vertex_faces, 2u);
  EXPECT_EQ(r.counts.duplicate_faces, 1u);
  EXPECT_EQ(r.mesh.triangle_count(), n);
  EXPECT_TRUE(compute_topology(r.mesh).closed());
}

TEST(MeshRepair, AZeroAreaCapIsRemovedBySplittingTheTriangleAcrossItsLongEdge) {
  // A tetrahedron-like closed surface whose edge 0-1 has a vertex 4 on its midpoint, with the
  // sliver (0, 4, 1) filling the gap on one side: a T-junction closed by a zero-area triangle.
  SurfaceMesh m;
  m.positions = {0, 0, 0, 2, 0, 0, 1, 2, 0, 1, 1, 2, 1, 0, 0};
  m.triangles = {0, 2, 1, /* bottom, split below */ 0,
                 4, 3, 4, 1,
                 3, /* front, split at 4 */
                 1, 2, 3, 2,
                 0, 3};
  // Bottom triangle (0, 2, 1) uses edge 1-0; the front uses 0-4-1: the sliver (0, 1, 4) joins them.
  m.triangles.insert(m.triangles.end(), {0, 1, 4});
  const RepairedMesh r = repair_mesh(m, {});
  EXPECT_EQ(r.counts.zero_area_faces, 1u);
  const Topology t = compute_topology(r.mesh);
  EXPECT_TRUE(t.closed() && t.manifold() && t.consistently_oriented);
  EXPECT_EQ(r.mesh.triangle_count(), 6u); // the bottom split in two, the sliver gone
  EXPECT_NEAR(signed_volume(r.mesh), 4.0 / 3.0, 1e-12);
}

TEST(MeshRepair, ANonManifoldFinIsCutAndABowTieSplit) {
  // Three triangles on edge 0-1: the pair running opposite ways stays joined.
  SurfaceMesh fin;
  fin.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
  fin.triangles = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  RepairedMesh r = repair_mesh(fin, {});
  EXPECT_EQ(r.counts.non_manifold_edges, 1u);
  EXPECT_EQ(r.counts.split_vertices, 2u);
  Topology t = compute_topology(r.mesh);
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.components, 2u);
  // Two triangles touching at one vertex.
  SurfaceMesh bowtie;
  bowtie.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0};
  bowtie.triangles = {0, 1, 2, 0, 3, 4};
  ASSERT_EQ(compute_topology(bowtie).non_manifold_vertices, 1u);
  r = repair_mesh(bowtie, {});
  EXPECT_EQ(r.counts.split_vertices, 1u);
  EXPECT_EQ(r.mesh.vertex_count(), 6u);
  EXPECT_EQ(compute_topology(r.mesh).non_manifold_vertices, 0u);
}

TEST(MeshRepair, OrientsFlippedFacesAndTurnsAnInsideOutSphereOutward) {
  SurfaceMesh m = from(test::icosphere(1, 2));
  for (size_t t = 0; t < m.triangle_count(); t += 7)
    std::swap(m.triangles[3 * t + 1], m.triangles[3 * t + 2]);
  RepairedMesh r = repair_mesh(m, {});
  EXPECT_EQ(r.counts.flipped_faces, (m.triangle_count() + 6) / 7);
  EXPECT_TRUE(compute_topology(r.mesh).consistently_oriented);
  EXPECT_GT(signed_volume(r.mesh), 0);
  for (size_t t = 0; t < m.triangle_count(); ++t)
    std::swap(m.triangles[3 * t + 1], m.triangles[3 * t + 2]);
  r = repair_mesh(m, {});
  EXPECT_GT(signed_volume(r.mesh), 0);
  EXPECT_EQ(r.counts.flipped_faces, m.triangle_count() - (m.triangle_count() + 6) / 7);
}

TEST(MeshRepair, AMoebiusBandIsCutWhereNoOrientationCrosses) {
  SurfaceMesh m;
  const int n = 24;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    for (int s = -1; s <= 1; s += 2) {
      const double w = 0.3 * s;
      m.positions.insert(m.positions.end(), {(1 + w * std::cos(a / 2)) * std::cos(a),
                                             (1 + w * std::cos(a / 2)) * std::sin(a), w * std::sin(a / 2)});
    }
  }
  for (int i = 0; i < n; ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1;
    // The last strip joins the first with its sides swapped: the half twist.
    const uint32_t c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    m.triangles.insert(m.triangles.end(), {a, c, b, b, c, d});
  }
  ASSERT_FALSE(compute_topology(m).orientable);
  const RepairedMesh r = repair_mesh(m, {});
  EXPECT_GE(r.counts.non_orientable_cuts, 1u);
  const Topology t = compute_topology(r.mesh);
  EXPECT_TRUE(t.manifold() && t.orientable && t.consistently_oriented);
}

TEST(MeshRepair, FillsAHoleUpToTheSizeAskedAndCountsTheRest) {
  SurfaceMesh m = from(test::icosphere(1, 3));
  // Remove the triangles around vertex 0: one hole of 5 or 6 edges.
  SurfaceMesh holed = m;
  holed.triangles.clear();
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto f = m.triangle(t);
    if (f[0] != 0 && f[1] != 0 && f[2] != 0)
      holed.triangles.insert(holed.triangles.end(), f.begin(), f.end());
  }
  RepairOptions o;
  RepairedMesh r = repair_mesh(holed, o);
  EXPECT_EQ(r.counts.unused_vertices, 1u);
  EXPECT_EQ(compute_topology(r.mesh).boundary_loops, 1u);
  o.fill_holes = 3;
  r = repair_mesh(holed, o);
  EXPECT_EQ(r.counts.holes_filled, 0u);
  EXPECT_EQ(r.counts.holes_left, 1u);
  o.fill_holes = 100;
  r = repair_mesh(holed, o);
  EXPECT_EQ(r.counts.holes_filled, 1u);
  const Topology t = compute_topology(r.mesh);
  EXPECT_TRUE(t.closed() && t.manifold() && t.consistently_oriented);
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(r.face_source.back(), kNoSource);
  // The fill lies near the sphere it closes (faired, not a flat cap far inside).
  for (size_t v = holed.vertex_count() - 1; v < r.mesh.vertex_count(); ++v)
    EXPECT_NEAR(norm(r.mesh.vertex(v)), 1.0, 0.05);
}

TEST(MeshRepair, RefusesANegativeTolerance) {
  RepairOptions o;
  o.weld_tolerance = -1;
  EXPECT_THROW(repair_mesh(from(test::icosphere(1, 1)), o), std::invalid_argument);
}

} // namespace
