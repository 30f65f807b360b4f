// SEG metrics and Voronoi cells on plain data (plugins/common): Theorem 1's triangle inequality,
// the scaling checks, the planar lemma (m = 2: no orphans), Labelle-Shewchuk against the
// Euclidean diagram after the affine map, and a constructed orphan found and repaired.
#include "analytic_shapes.hpp"

#include <delone_common/seg_metric.hpp>
#include <delone_common/voronoi_cells.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace delone {
namespace {

SurfaceMesh grid_mesh(int n, double lo = 0, double hi = 1) {
  const test::Shape g = test::grid(n);
  SurfaceMesh m{g.positions, g.triangles};
  for (size_t i = 0; i < m.vertex_count(); ++i)
    for (int k = 0; k < 2; ++k)
      m.positions[3 * i + k] = lo + (hi - lo) * m.positions[3 * i + k];
  return m;
}

// A closed-form diagram as voronoi.diagram computes it: labels at the vertices, boundaries
// refined three times, pieces narrower than the samples settled; then its pieces.
struct Pieces {
  CellPieces pieces;
  size_t settled = 0;
};
Pieces diagram_pieces(const SurfaceMesh& mesh, std::vector<double> data, size_t k, const CellQuery& query,
                      const std::vector<uint32_t>& sites) {
  SurfaceMesh refined = mesh;
  std::vector<CellLabel> labels(mesh.vertex_count());
  for (size_t v = 0; v < labels.size(); ++v)
    labels[v] = query(data.data() + k * v);
  refine_cell_boundaries(refined, data, k, labels, query, 3);
  auto length = [&](uint32_t a, uint32_t b) {
    double s = 0;
    for (size_t c = 0; c < k; ++c)
      s += (data[k * a + c] - data[k * b + c]) * (data[k * a + c] - data[k * b + c]);
    return std::sqrt(s);
  };
  Pieces out;
  out.settled = settle_unresolved_pieces(refined, labels, sites, length);
  std::vector<uint32_t> owner;
  std::vector<double> distance;
  for (const CellLabel& l : labels)
    owner.push_back(l.site), distance.push_back(l.distance);
  out.pieces = cell_pieces(refined, owner, sites, distance);
  return out;
}

CellQuery lifted_query(const LiftedSites& index) {
  return [&index](const double* x) {
    CellLabel l;
    index.two_nearest(x, l.site, l.distance, l.second, l.second_distance);
    return l;
  };
}

TEST(SegMetric, TriangleInequalityHoldsOnRandomTriplesForBothScalings) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Embedding e;
  e.dimension = 5;
  for (int i = 0; i < 3000 * 5; ++i)
    e.coordinates.push_back(u(rng) * (i % 5 == 4 ? 10 : 1)); // one long axis: distances of all scales
  SegScaling linear;
  linear.a = 2.5;
  SegScaling log;
  log.kind = SegScaling::Kind::Log;
  log.a = 0.7, log.b = 13;
  SegScaling table;
  table.kind = SegScaling::Kind::Table;
  table.table = {{0, 0}, {0.5, 1}, {2, 2.5}, {10, 4}}; // concave, increasing
  for (const SegScaling* s : {&linear, &log, &table}) {
    ASSERT_NO_THROW(check_scaling(*s));
    size_t violations = 0;
    double tightest = 1e300;
    std::uniform_int_distribution<size_t> pick(0, e.size() - 1);
    for (int t = 0; t < 100000; ++t) {
      const size_t a = pick(rng), b = pick(rng), c = pick(rng);
      const double ab = (*s)(e.distance(a, b)), bc = (*s)(e.distance(b, c)), ac = (*s)(e.distance(a, c));
      violations += ac > ab + bc + 1e-12;
      tightest = std::min(tightest, ab + bc - ac);
    }
    EXPECT_EQ(violations, 0u);
    EXPECT_GE(tightest, -1e-12);
  }
  // A convex scaling is no metric: d(r) = r^2 breaks the inequality, and the check says why.
  SegScaling square;
  square.kind = SegScaling::Kind::Table;
  square.table = {{0, 0}, {1, 1}, {2, 4}, {3, 9}};
  try {
    check_scaling(square);
    FAIL() << "r^2 accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_STREQ(ex.what(), "the SEG scaling must have d(r) / r non-increasing at sample 2 (r = 2)");
  }
  EXPECT_GT(square(2.0), square(1.0) + square(1.0)); // d(0..2) > d(0..1) + d(1..2) on a line
}

TEST(SegMetric, ScalingsBreakingTheoremOneAreRefusedWithTheReason) {
  auto message = [](SegScaling s) {
    try {
      check_scaling(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  SegScaling s;
  s.kind = SegScaling::Kind::Table;
  s.table = {{0, 0.1}, {1, 1}};
  EXPECT_EQ(message(s), "the SEG scaling must have d(0) = 0, not 0.100000");
  s.table = {{0, 0}, {1, 1}, {2, 0.8}};
  EXPECT_EQ(message(s), "the SEG scaling must not decrease (d' >= 0) at sample 2 (r = 2)");
  s.table = {{0, 0}, {2, 1}, {1, 1.5}};
  EXPECT_EQ(message(s), "the SEG scaling needs increasing r at sample 2 (r = 1)");
  s.table = {};
  EXPECT_EQ(message(s), "the SEG scaling table is empty");
  SegScaling l;
  l.kind = SegScaling::Kind::Log;
  l.b = 0;
  EXPECT_EQ(message(l), "the SEG scaling a ln(b r + 1) needs b > 0");
}

// Paper 002, lemma of section 5: with m = 2 (an injective map of the plane into R^2) the SEG
// Voronoi diagram is orphan-free, whatever the sites: its cells are the preimages of convex
// Euclidean cells. On a bounded domain that needs the domain's image convex (a cell crossing a
// curved edge of the image twice would be cut in two): the map here is the identity plus a
// perturbation vanishing on the unit square's sides (the square maps onto itself) with Lipschitz
// constant at most 0.09 pi sqrt(10) < 1 (injective), far from affine inside.
TEST(SegVoronoi, PlanarDiagramsHaveNoOrphans) {
  const SurfaceMesh plane = grid_mesh(160);
  Embedding e;
  e.dimension = 2;
  for (size_t i = 0; i < plane.vertex_count(); ++i) {
    const double u = plane.positions[3 * i], v = plane.positions[3 * i + 1];
    const double pi = std::numbers::pi;
    e.coordinates.push_back(u + 0.09 * std::sin(pi * u) * std::sin(2 * pi * v));
    e.coordinates.push_back(v + 0.09 * std::sin(pi * v) * std::sin(2 * pi * u));
  }
  std::mt19937_64 rng(3);
  size_t cells = 0, tips = 0;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<uint32_t> sites;
    const size_t n = 5 + 10 * size_t(trial);
    std::uniform_int_distribution<uint32_t> pick(0, uint32_t(plane.vertex_count() - 1));
    while (sites.size() < n) {
      const uint32_t s = pick(rng);
      if (std::find(sites.begin(), sites.end(), s) == sites.end()) sites.push_back(s);
    }
    const LiftedSites index(e, sites);
    const Pieces result = diagram_pieces(plane, e.coordinates, 2, lifted_query(index), sites);
    const CellPieces& pieces = result.pieces;
    tips += result.settled;
    EXPECT_EQ(pieces.orphan_cells(), 0u) << n << " sites";
    EXPECT_TRUE(pieces.orphan_pieces.empty());
    for (size_t s = 0; s < n; ++s)
      EXPECT_EQ(pieces.pieces_of_site[s], 1u);
    cells += n;
  }
  EXPECT_EQ(cells, 720u);
  EXPECT_LT(tips, 100u); // a few samples at cell corners, not whole pieces

  // Lifted into R^3 by a tall thin ridge along v (x3 = 3 exp(-(u - 0.5)^2 / 0.0005)), a site on
  // the ridge's crest, one at its foot on the left and one far on the right: the left site is
  // nearer in R^3 (straight through the ridge) to the foot on the right as well, so its cell is
  // in two pieces, and the same count finds the second one: the lemma is about m = 2, and the
  // test above can fail.
  Embedding ridge;
  ridge.dimension = 3;
  for (size_t i = 0; i < plane.vertex_count(); ++i) {
    const double u = plane.positions[3 * i], v = plane.positions[3 * i + 1];
    ridge.coordinates.insert(ridge.coordinates.end(), {u, v, 3 * std::exp(-(u - 0.5) * (u - 0.5) / 0.0005)});
  }
  auto vertex_near = [&](double u, double v) {
    return uint32_t(std::lround(u * 160) * 161 + std::lround(v * 160));
  };
  ASSERT_NEAR(plane.vertex(vertex_near(0.3, 0.5))[0], 0.3, 1e-12);
  const std::vector<uint32_t> three = {vertex_near(0.5, 0.5), vertex_near(0.3, 0.5), vertex_near(0.95, 0.5)};
  const LiftedSites index(ridge, three);
  const Pieces r = diagram_pieces(plane, ridge.coordinates, 3, lifted_query(index), three);
  const size_t split = r.pieces.orphan_cells();
  EXPECT_EQ(r.pieces.pieces_of_site[1], 2u);
  EXPECT_GT(split, 0u);
}

// With one constant tensor M = A^T A for every site, the Labelle-Shewchuk distance is
// |A (x - p)|: the diagram is the Euclidean one of the points mapped by A.
TEST(LabelleShewchuk, OneConstantTensorIsTheEuclideanDiagramAfterTheAffineMap) {
  const test::Shape s = test::ellipsoid(2, 1, 0.6, 4);
  const SurfaceMesh mesh{s.positions, s.triangles};
  const double a[3][3] = {{2.0, 0.3, 0.0}, {0.0, 0.7, 0.4}, {0.1, 0.0, 1.3}};
  MetricTensor m{}; // A^T A packed xx, xy, xz, yy, yz, zz
  const int pack[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      double v = 0;
      for (int k = 0; k < 3; ++k)
        v += a[k][i] * a[k][j];
      m[size_t(pack[i][j])] = v;
    }
  Embedding mapped;
  mapped.dimension = 3;
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    for (int r = 0; r < 3; ++r)
      mapped.coordinates.push_back(a[r][0] * mesh.positions[3 * i] + a[r][1] * mesh.positions[3 * i + 1] +
                                   a[r][2] * mesh.positions[3 * i + 2]);
  std::vector<uint32_t> sites;
  std::vector<Vec3> site_positions;
  for (uint32_t v = 0; v < mesh.vertex_count(); v += 97) {
    sites.push_back(v);
    site_positions.push_back(mesh.vertex(v));
  }
  const std::vector<MetricTensor> tensors(sites.size(), m);
  std::vector<double> d_ls, d_e;
  const std::vector<uint32_t> ls = labelle_shewchuk_cells(mesh, site_positions, tensors, &d_ls);
  const std::vector<uint32_t> euclid = nearest_sites(mapped, sites, &d_e);
  size_t same = 0;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    same += ls[v] == euclid[v];
    EXPECT_NEAR(d_ls[v], d_e[v], 1e-9);
  }
  EXPECT_EQ(same, mesh.vertex_count());
  EXPECT_GT(sites.size(), 20u);
}

// Labelle and Shewchuk's orphan: site A's tensor is long along x (diag(1, 100)), site B just
// to its right is round and smaller (4 I: distances twice the Euclidean): B's cell is a band
// across the square and A's cell comes back on B's far side. The orphan piece is found, and a site at its
// farthest point (with the field's tensor there) removes it.
TEST(LabelleShewchuk, AConstructedOrphanIsFoundAndRepaired) {
  const SurfaceMesh plane = grid_mesh(120, -1, 1);
  auto field = [](const Vec3& x) -> MetricTensor {
    return std::abs(x[0]) < 0.05 && std::abs(x[1]) < 0.05 ? MetricTensor{1, 0, 0, 100, 0, 1}
                                                          : MetricTensor{4, 0, 0, 4, 0, 4};
  };
  auto vertex_at = [&](double x, double y) {
    uint32_t best = 0;
    double d = 1e300;
    for (uint32_t v = 0; v < plane.vertex_count(); ++v) {
      const Vec3 p = plane.vertex(v);
      const double e = (p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y);
      if (e < d) d = e, best = v;
    }
    return best;
  };
  std::vector<uint32_t> sites = {vertex_at(0, 0), vertex_at(0.3, 0)};
  std::vector<Vec3> orphan_points;
  auto pieces_now = [&] {
    std::vector<Vec3> positions;
    std::vector<MetricTensor> tensors;
    for (uint32_t v : sites) {
      positions.push_back(plane.vertex(v));
      tensors.push_back(field(plane.vertex(v)));
    }
    const TensorSites index(positions, tensors);
    const CellQuery query = [&](const double* x) { return index.label({x[0], x[1], x[2]}); };
    SurfaceMesh refined = plane;
    std::vector<double> data = plane.positions;
    std::vector<CellLabel> labels(plane.vertex_count());
    for (size_t v = 0; v < labels.size(); ++v)
      labels[v] = query(data.data() + 3 * v);
    refine_cell_boundaries(refined, data, 3, labels, query, 3);
    // The largest stretch of a tensor here (sqrt 100) bounds how fast a distance changes.
    settle_unresolved_pieces(refined, labels, sites, [&](uint32_t a, uint32_t b) {
      return 10 * norm(sub(refined.vertex(a), refined.vertex(b)));
    });
    std::vector<uint32_t> owner;
    std::vector<double> distance;
    for (const CellLabel& l : labels)
      owner.push_back(l.site), distance.push_back(l.distance);
    const CellPieces p = cell_pieces(refined, owner, sites, distance);
    orphan_points.clear();
    for (uint32_t v : p.orphan_vertices)
      orphan_points.push_back(refined.vertex(v));
    return p;
  };
  CellPieces pieces = pieces_now();
  ASSERT_EQ(pieces.orphan_cells(), 1u);
  EXPECT_EQ(pieces.pieces_of_site[0], 2u); // A: its own piece and the one beyond B
  EXPECT_EQ(pieces.pieces_of_site[1], 1u);
  ASSERT_EQ(pieces.orphan_pieces.size(), 1u);
  EXPECT_GT(plane.vertex(pieces.orphan_vertices[0])[0], 0.4); // beyond B

  size_t rounds = 0;
  while (!pieces.orphan_pieces.empty() && rounds < 10) {
    ++rounds;
    // The new site at the base grid's vertex nearest the orphan's farthest point (that point
    // may be a midpoint of the boundaries' refinement).
    for (const Vec3& x : orphan_points)
      sites.push_back(vertex_at(x[0], x[1]));
    pieces = pieces_now();
  }
  EXPECT_EQ(pieces.orphan_cells(), 0u);
  EXPECT_LE(rounds, 6u);
  EXPECT_GT(sites.size(), 2u);
}

TEST(VoronoiCells, CuttingAlongCellsKeepsTheAreaAndGivesEachPieceItsCell) {
  const SurfaceMesh plane = grid_mesh(40);
  std::vector<uint32_t> owner(plane.vertex_count());
  for (uint32_t v = 0; v < plane.vertex_count(); ++v)
    owner[v] = plane.vertex(v)[0] + 0.37 * plane.vertex(v)[1] < 0.6 ? 0 : 1;
  // The boundary is the line x + 0.37 y = 0.6; crossings placed exactly on it.
  auto f = [&](uint32_t w) { return plane.vertex(w)[0] + 0.37 * plane.vertex(w)[1] - 0.6; };
  const CellMesh cut =
      cut_along_cells(plane, owner, [&](uint32_t u, uint32_t v) { return f(u) / (f(u) - f(v)); });
  double area[2] = {0, 0};
  for (size_t t = 0; t < cut.mesh.triangle_count(); ++t) {
    const auto v = cut.mesh.triangle(t);
    const Vec3 a = cut.mesh.vertex(v[0]), b = cut.mesh.vertex(v[1]), c = cut.mesh.vertex(v[2]);
    const double signed_area = 0.5 * cross(sub(b, a), sub(c, a))[2];
    EXPECT_GT(signed_area, 0); // windings kept (the grid faces +z)
    area[cut.region[t]] += signed_area;
    const Vec3 g = scale(1.0 / 3, add(add(a, b), c));
    EXPECT_EQ(cut.region[t], g[0] + 0.37 * g[1] < 0.6 ? 0u : 1u);
  }
  // Exact: the region x + 0.37 y < 0.6 of the unit square has area 0.6 - 0.37 / 2.
  // (within the cut points' clamp, 0.001 of an edge from its ends).
  EXPECT_NEAR(area[0], 0.6 - 0.185, 1e-6);
  EXPECT_NEAR(area[0] + area[1], 1.0, 1e-12);
}

} // namespace
} // namespace delone
