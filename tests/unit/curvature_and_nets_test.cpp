// plugins/common's pieces of remesh.enet on plain data: jet-fitted curvature against the
// analytic values, the greedy net's covering and packing radii against independent Dijkstra
// runs, the refinement's and the flips' invariants, the dual's manifold checks.
#include "analytic_shapes.hpp"
#include "enet_remesher.hpp"
#include "test_paths.hpp"

#include <delone_formats/mesh_io.hpp>

#include <delone_common/curvature.hpp>
#include <delone_common/edge_flips.hpp>
#include <delone_common/limit_surface.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/metric_refinement.hpp>
#include <delone_common/surface_metric.hpp>
#include <delone_common/triangle_quality.hpp>
#include <delone_common/vertex_normals.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>

using namespace delone;

namespace {

SurfaceMesh to_surface(const test::Shape& s) {
  SurfaceMesh m;
  m.positions = s.positions;
  m.triangles = s.triangles;
  return m;
}

std::vector<CurvatureFrame> curvature_of(const SurfaceMesh& m) {
  const std::vector<double> n = vertex_normals(m, NormalWeighting::Angle, 0).normals;
  return estimate_curvature(m, n, CurvatureOptions{});
}

// Plain multi-source Dijkstra over the metric graph with the same constraint rule.
// label (optional): the index in sources of each vertex's nearest source.
std::vector<double> dijkstra(const MetricGraph& g, const std::vector<uint32_t>& sources,
                             std::vector<uint32_t>* label = nullptr) {
  std::vector<double> d(g.vertex_count(), std::numeric_limits<double>::infinity());
  std::vector<uint32_t> from(g.vertex_count(), 0xffffffffu);
  using E = std::pair<double, uint32_t>;
  std::priority_queue<E, std::vector<E>, std::greater<>> q;
  for (uint32_t s = 0; s < sources.size(); ++s)
    d[sources[s]] = 0, from[sources[s]] = s, q.push({0, sources[s]});
  while (!q.empty()) {
    const auto [du, u] = q.top();
    q.pop();
    if (du > d[u]) continue;
    for (uint32_t e = g.offset[u]; e < g.offset[u + 1]; ++e) {
      const uint32_t v = g.target[e];
      if (g.vertex_constrained[v] && !g.edge_constrained[e]) continue;
      if (du + g.weight[e] < d[v]) d[v] = du + g.weight[e], from[v] = from[u], q.push({d[v], v});
    }
  }
  if (label) *label = std::move(from);
  return d;
}

void no_stage(const char*, double) {}

// The fine surface of one of libcgal-demo's meshes, and its estimated epsilon.
FineSurface demo_fine_surface(const char* name, const remesh::EnetOptions& o, double* eps) {
  const MeshData data = read_mesh(test::mesh_path(name), {});
  SurfaceMesh input;
  input.positions = data.positions;
  input.triangles = data.triangles;
  return mesh_fine_surface(input, o, no_stage, eps);
}
} // namespace

TEST(Curvature, SphereHasBothPrincipalCurvaturesOneOverR) {
  const double r = 2.5;
  const auto k = curvature_of(to_surface(test::icosphere(r, 5)));
  for (const auto& c : k) {
    EXPECT_NEAR(c.k1, 1 / r, 0.02 / r);
    EXPECT_NEAR(c.k2, 1 / r, 0.02 / r);
  }
}

TEST(Curvature, CylinderHasOneOverRAndZeroAlongTheAxis) {
  const double r = 1.5;
  const test::Shape s = test::cylinder(r, 6, 240, 300);
  const auto k = curvature_of(to_surface(s));
  size_t checked = 0;
  for (size_t i = 0; i < k.size(); ++i) {
    const double z = s.positions[3 * i + 2];
    if (z < 1 || z > 5) continue; // away from the boundary loops, where the fit is one-sided
    EXPECT_NEAR(k[i].k1, 1 / r, 0.02 / r);
    EXPECT_NEAR(k[i].k2, 0, 0.02 / r);
    EXPECT_GT(std::abs(k[i].d2[2]), 0.99) << "the zero-curvature direction is the axis";
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

TEST(Curvature, TorusMatchesTheFormulas) {
  // Principal curvatures of the torus: 1/r around the tube and cos(v) / (R + r cos(v)) along it.
  const double R = 3, r = 1;
  const int n = 400, m = 160;
  const test::Shape s = test::torus(R, r, n, m);
  const auto k = curvature_of(to_surface(s));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double v = 2 * M_PI * j / m;
      const double ka = 1 / r, kb = std::cos(v) / (R + r * std::cos(v));
      const auto& c = k[size_t(i * m + j)];
      EXPECT_NEAR(c.k1, std::max(ka, kb), 0.02 * ka);
      EXPECT_NEAR(c.k2, std::min(ka, kb), 0.02 * ka);
    }
}

TEST(MetricTensor, CurvatureMetricIsAbsoluteCurvaturePlusDeltaWithAnisotropyBound) {
  CurvatureFrame c;
  c.k1 = 4, c.k2 = -0.5; // a saddle: |H| + delta
  MetricOptions o;
  o.kind = MetricKind::Curvature;
  o.delta = 0.5;
  o.max_anisotropy = 100;
  const MetricTensor m = metric_tensor(c, o);
  EXPECT_NEAR(metric_length(m, m, c.d1), std::sqrt(4.5), 1e-12);
  EXPECT_NEAR(metric_length(m, m, c.d2), std::sqrt(1.0), 1e-12);
  o.max_anisotropy = 1.5; // the smaller eigenvalue is raised to 4.5 / 1.5^2 = 2
  const MetricTensor b = metric_tensor(c, o);
  EXPECT_NEAR(metric_length(b, b, c.d2), std::sqrt(2.0), 1e-12);
  o.kind = MetricKind::Isophotic;
  o.isophotic_scale = 0.5;
  o.max_anisotropy = 100;
  const MetricTensor iso = metric_tensor(c, o);
  EXPECT_NEAR(metric_length(iso, iso, c.d1), std::sqrt(1 + 0.25 * 16), 1e-12);
}

TEST(MetricRefinement, EdgesEndShorterThanTheBoundAndTopologyAndConstraintsSurvive) {
  SurfaceMesh m = to_surface(test::grid(6));
  std::vector<MetricTensor> metric(m.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  const Topology before = compute_topology(m);
  std::vector<uint64_t> constrained;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      const uint32_t a = m.triangles[3 * t + j], b = m.triangles[3 * t + (j + 1) % 3];
      if (m.vertex(a)[1] == 0 && m.vertex(b)[1] == 0) constrained.push_back(edge_key(a, b));
    }
  std::sort(constrained.begin(), constrained.end());
  const MetricRefinement r = refine_to_metric(m, metric, constrained, 0.02, 1000000);
  EXPECT_FALSE(r.limited);
  EXPECT_LE(r.longest, 0.02);
  const Topology after = compute_topology(m);
  EXPECT_TRUE(after.manifold());
  EXPECT_TRUE(after.consistently_oriented);
  EXPECT_EQ(after.boundary_loops, before.boundary_loops);
  // The constrained side y = 0 is now split into pieces of at most 0.02, total length 1.
  double length = 0;
  for (uint64_t e : constrained) {
    const Vec3 a = m.vertex(e >> 32), b = m.vertex(e & 0xffffffffu);
    EXPECT_EQ(a[1], 0.0);
    EXPECT_EQ(b[1], 0.0);
    length += norm(sub(a, b));
  }
  EXPECT_NEAR(length, 1.0, 1e-12);
  for (const auto& t : metric) // averaged tensors of identical ones stay the identity
    EXPECT_DOUBLE_EQ(t[0], 1.0);
}

TEST(MetricRefinement, ANonManifoldFinIsRefinedWithoutHangingVertices) {
  // Three triangles on one spine edge (a book of three pages) and a fourth on a page's far
  // edge: every edge ends at most the bound, the spine stays an edge of three triangles along
  // its whole length, and the boundary keeps its length (a hanging vertex, where one side split
  // an edge and the other did not, would leave both sides' pieces on the boundary).
  SurfaceMesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -0.6, 0.8, 0.5, -0.6, -0.8, 1.2, 1.1, 0.3};
  m.triangles = {0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 5, 2};
  std::vector<MetricTensor> metric(m.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  auto uses = [](const SurfaceMesh& mesh) {
    std::map<uint64_t, int> count;
    for (size_t c = 0; c < mesh.triangles.size(); ++c)
      ++count[edge_key(mesh.triangles[c], mesh.triangles[next_corner(uint32_t(c))])];
    return count;
  };
  auto length_used = [&](const SurfaceMesh& mesh, int times) {
    double sum = 0;
    for (const auto& [key, n] : uses(mesh))
      if (n == times) sum += norm(sub(mesh.vertex(key_low(key)), mesh.vertex(key_high(key))));
    return sum;
  };
  const double boundary = length_used(m, 1);
  double area = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    area += triangle_area(m.vertex(m.triangles[3 * t]), m.vertex(m.triangles[3 * t + 1]),
                          m.vertex(m.triangles[3 * t + 2]));
  std::vector<uint64_t> none;
  const MetricRefinement r = refine_to_metric(m, metric, none, 0.05, 1000000);
  EXPECT_FALSE(r.limited);
  EXPECT_LE(r.longest, 0.05);
  EXPECT_GT(r.longest, 0.025);
  EXPECT_GT(m.vertex_count(), 1000u);
  EXPECT_NEAR(length_used(m, 3), 1.0, 1e-12); // the spine
  EXPECT_NEAR(length_used(m, 1), boundary, 1e-9);
  for (const auto& [key, n] : uses(m))
    EXPECT_TRUE(n == 1 || n == 2 || n == 3) << n;
  double refined = 0, longest = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto v = m.triangle(t);
    refined += triangle_area(m.vertex(v[0]), m.vertex(v[1]), m.vertex(v[2]));
    for (int j = 0; j < 3; ++j)
      longest = std::max(longest, norm(sub(m.vertex(v[j]), m.vertex(v[(j + 1) % 3]))));
  }
  EXPECT_NEAR(refined, area, 1e-9);
  EXPECT_DOUBLE_EQ(longest, r.longest); // the report's longest edge is the mesh's
}

TEST(MetricRefinement, KeepsItsLastStageUnderAVertexBudget) {
  // The coarse stage: a mesh of the first vertices of the result (the refinement only appends),
  // of the input's topology, the last one of at most the budget's vertices.
  const SurfaceMesh torus = to_surface(test::torus(2, 0.7, 24, 12));
  SurfaceMesh m = torus;
  std::vector<MetricTensor> metric(m.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  std::vector<uint64_t> none;
  std::vector<uint32_t> coarse;
  refine_to_metric(m, metric, none, 0.05, 10000000, {}, &coarse, 4000);
  ASSERT_FALSE(coarse.empty());
  const uint32_t used = *std::max_element(coarse.begin(), coarse.end()) + 1;
  EXPECT_LE(used, 4000u);
  EXPECT_GT(used, 4000u / 4); // the last such stage: the next one more than doubles
  EXPECT_GT(m.vertex_count(), 4 * size_t(used));
  SurfaceMesh stage;
  stage.positions.assign(m.positions.begin(), m.positions.begin() + 3 * used);
  stage.triangles = coarse;
  const Topology a = compute_topology(torus), b = compute_topology(stage);
  EXPECT_TRUE(b.manifold());
  EXPECT_EQ(b.euler, a.euler);
  EXPECT_EQ(b.boundary_loops, a.boundary_loops);
  EXPECT_EQ(b.components, a.components);
  // The input itself when it is within the budget.
  SurfaceMesh again = torus;
  std::vector<MetricTensor> metric2(again.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  refine_to_metric(again, metric2, none, 0.05, 10000000, {}, &coarse, 300);
  EXPECT_EQ(coarse, torus.triangles);
}

TEST(MetricRefinement, StopsAtTheSampleLimitAndSaysSo) {
  SurfaceMesh m = to_surface(test::grid(4));
  std::vector<MetricTensor> metric(m.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  std::vector<uint64_t> none;
  const MetricRefinement r = refine_to_metric(m, metric, none, 1e-4, 200);
  EXPECT_TRUE(r.limited);
  EXPECT_LE(m.vertex_count(), 200u);
}

namespace {

// The edge graph of a torus (R 2, r 0.7, 120 x 48) under the euclidean metric.
MetricGraph torus_graph() {
  const SurfaceMesh m = to_surface(test::torus(2, 0.7, 120, 48));
  const std::vector<MetricTensor> metric(m.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  return build_metric_graph(m, metric, {});
}

// Gonzalez's greedy net from vertex 0 to `count` sites.
void greedy_net(FarthestPointSampler& s, size_t count) {
  s.insert(0);
  while (s.sites().size() < count)
    s.insert(s.farthest());
}

} // namespace

TEST(FarthestPointSampling, GreedyNetCoversAndPacksAtItsRadius) {
  // Gonzalez: after k sites, every vertex is within the k-th insertion radius of a site, and
  // all sites are at least that far apart (checked by independent Dijkstra runs).
  const MetricGraph g = torus_graph();
  FarthestPointSampler s(g);
  greedy_net(s, 300);
  const double covering = s.covering_radius();
  const std::vector<double> d = dijkstra(g, s.sites());
  double worst = 0;
  for (size_t v = 0; v < d.size(); ++v) {
    EXPECT_NEAR(d[v], s.distance()[v], 1e-12);
    worst = std::max(worst, d[v]);
  }
  EXPECT_DOUBLE_EQ(worst, covering);
  const double last = s.insertion_radius().back();
  EXPECT_GE(last, covering);
  double packing = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < s.sites().size(); ++i) {
    const std::vector<double> from = dijkstra(g, {s.sites()[i]});
    for (size_t j = 0; j < s.sites().size(); ++j)
      if (j != i) packing = std::min(packing, from[s.sites()[j]]);
  }
  EXPECT_GE(packing, last - 1e-12);
  const std::vector<double> nearest = nearest_site_distances(g, s.sites());
  EXPECT_NEAR(*std::min_element(nearest.begin(), nearest.end()), packing, 1e-12);
  EXPECT_NEAR(packing_distance(g, s.sites(), s.owner(), s.distance()), packing, 1e-12);
}

TEST(FarthestPointSampling, ResetIsOneMultiSourceDijkstra) {
  // reset runs two halves of the vertices on two cores and mends the cut: the distances must be
  // a whole-graph Dijkstra's, and each vertex's cell a site at that distance. On the torus the
  // cut is a ring across the tube; on the grid a constraint curve crosses it.
  SurfaceMesh grid = to_surface(test::grid(60));
  std::vector<uint64_t> constrained;
  for (size_t t = 0; t < grid.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      const uint32_t a = grid.triangles[3 * t + j], b = grid.triangles[3 * t + (j + 1) % 3];
      if (std::abs(grid.vertex(a)[0] - 0.5) < 1e-9 && std::abs(grid.vertex(b)[0] - 0.5) < 1e-9)
        constrained.push_back(edge_key(a, b));
    }
  std::sort(constrained.begin(), constrained.end());
  const std::vector<MetricTensor> metric(grid.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  for (const MetricGraph& g : {torus_graph(), build_metric_graph(grid, metric, constrained)}) {
    FarthestPointSampler net(g);
    greedy_net(net, 150);
    std::vector<uint32_t> moved = net.sites();
    for (size_t s = 0; s < moved.size(); s += 3) // a third moved to a neighbour, as Lloyd does
      moved[s] = g.target[g.offset[moved[s]]];
    std::sort(moved.begin(), moved.end());
    moved.erase(std::unique(moved.begin(), moved.end()), moved.end());
    FarthestPointSampler fresh(g);
    fresh.reset(moved);
    const std::vector<double> want = dijkstra(g, moved);
    size_t reached = 0;
    for (size_t v = 0; v < want.size(); ++v) {
      ASSERT_NEAR(fresh.distance()[v], want[v], 1e-12) << v;
      if (std::isinf(want[v])) continue;
      ++reached;
      ASSERT_LT(fresh.owner()[v], moved.size());
      // the cell's site is at that distance: the vertex's distance to its own site alone
      const std::vector<double> own = dijkstra(g, {moved[fresh.owner()[v]]});
      ASSERT_NEAR(own[v], want[v], 1e-12) << v;
      if (reached > 300) break; // (one Dijkstra per checked vertex)
    }
    EXPECT_EQ(fresh.covering_radius(), *std::max_element(want.begin(), want.end()));
  }
}

TEST(FarthestPointSampling, GreedyFromResetSeedsEqualsGreedyFromInsertedSeeds) {
  // remesh.enet starts the net from the curves' corners by one reset, not one insert each: the
  // net grown from there (the heap then holds only the local maxima) must be the same.
  const MetricGraph g = torus_graph();
  const std::vector<uint32_t> seeds = {0, 517, 1234, 2020, 3001};
  FarthestPointSampler one_by_one(g), at_once(g);
  for (uint32_t v : seeds)
    one_by_one.insert(v);
  at_once.reset(seeds);
  for (FarthestPointSampler* s : {&one_by_one, &at_once})
    while (s->sites().size() < 250)
      s->insert(s->farthest());
  EXPECT_EQ(at_once.sites(), one_by_one.sites());
  EXPECT_EQ(at_once.distance(), one_by_one.distance());
  EXPECT_EQ(at_once.owner(), one_by_one.owner());
}

TEST(FarthestPointSampling, UpdatedCellsEqualAFreshDiagram) {
  // A net of 200 sites, then: 20 sites moved to a neighbouring vertex, 10 removed (their cells
  // given to the next site), 5 added. update_cells over the changed cells must give the
  // distances (and, but for ties, the cells) of a fresh multi-source Dijkstra.
  const MetricGraph g = torus_graph();
  FarthestPointSampler net(g);
  greedy_net(net, 200);
  std::vector<uint32_t> sites = net.sites(), owner = net.owner();
  std::vector<double> distance = net.distance();
  std::vector<uint8_t> changed(sites.size(), 0);
  for (size_t s = 0; s < 20; ++s) { // moved
    sites[10 * s] = g.target[g.offset[sites[10 * s]]];
    changed[10 * s] = 1;
  }
  std::vector<uint32_t> index(sites.size()), kept;
  for (uint32_t s = 0; s < sites.size(); ++s) { // every 20th, from 5, removed into the next
    index[s] = uint32_t(kept.size());           // a removed site's: the next kept one's
    if (s % 20 != 5 || s + 1 == sites.size()) kept.push_back(s);
  }
  std::vector<uint32_t> new_sites;
  std::vector<uint8_t> dirty;
  for (uint32_t s : kept) {
    new_sites.push_back(sites[s]);
    dirty.push_back(changed[s] || (s > 0 && s % 20 == 6));
  }
  for (uint32_t& o : owner)
    o = index[o];
  for (uint32_t k = 0; k < 5; ++k) { // added (a vertex of some cell)
    new_sites.push_back(uint32_t(97 * k + 13) % uint32_t(g.vertex_count()));
    dirty.push_back(1);
  }
  update_cells(g, new_sites, dirty, owner, distance);
  FarthestPointSampler fresh(g);
  fresh.reset(new_sites);
  size_t other_cell = 0;
  for (size_t v = 0; v < distance.size(); ++v) {
    EXPECT_NEAR(distance[v], fresh.distance()[v], 1e-12) << v;
    other_cell += owner[v] != fresh.owner()[v];
  }
  EXPECT_LE(other_cell, distance.size() / 200); // ties only
}

TEST(FarthestPointSampling, ConstrainedVerticesAreReachedOnlyAlongConstraints) {
  SurfaceMesh m = to_surface(test::grid(20));
  const std::vector<MetricTensor> metric(m.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  std::vector<uint64_t> constrained;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      const uint32_t a = m.triangles[3 * t + j], b = m.triangles[3 * t + (j + 1) % 3];
      if (m.vertex(a)[0] == 0 && m.vertex(b)[0] == 0) constrained.push_back(edge_key(a, b));
    }
  std::sort(constrained.begin(), constrained.end());
  const MetricGraph g = build_metric_graph(m, metric, constrained);
  FarthestPointSampler s(g);
  uint32_t centre = 0;
  for (uint32_t v = 0; v < m.vertex_count(); ++v)
    if (std::abs(m.vertex(v)[0] - 0.5) < 1e-9 && std::abs(m.vertex(v)[1] - 0.5) < 1e-9) centre = v;
  s.insert(centre);
  // The side x = 0 is unreachable from an interior site: its vertices are the farthest.
  const uint32_t f = s.farthest();
  EXPECT_EQ(m.vertex(f)[0], 0.0);
  EXPECT_TRUE(std::isinf(s.distance()[f]));
}

TEST(EnetRemesher, TorusNetIsAManifoldDualOfGenusOneWithItsGuarantees) {
  const SurfaceMesh input = to_surface(test::torus(2, 0.7, 160, 64));
  remesh::EnetOptions o;
  o.metric = MetricKind::Euclidean;
  o.vertices = 600;
  o.adapt = false, o.smoothing = 0, o.flip_angle = 0, o.min_angle = 0; // the pure net and its dual
  double eps = 0;
  FineSurface fine = mesh_fine_surface(input, o, no_stage, &eps);
  const remesh::EnetResult r = remesh::build_enet(std::move(fine), o, eps, no_stage);
  EXPECT_TRUE(r.repaired);
  EXPECT_EQ(r.mesh.vertex_count(), 600u + r.repair_sites);
  const Topology t = compute_topology(r.mesh);
  EXPECT_TRUE(t.manifold());
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_EQ(t.genus, 1);
  // Every fine vertex within the covering radius of a site, by an independent Dijkstra.
  const std::vector<double> d = dijkstra(r.graph, r.sites);
  for (double x : d)
    EXPECT_LE(x, r.covering_radius + 1e-12);
  if (r.repair_sites == 0) {
    EXPECT_GE(r.packing_radius, r.covering_radius - 1e-12);
  }
  // _EPSILON: each cell's radius is at most the covering radius, and one of them equals it.
  EXPECT_FLOAT_EQ(*std::max_element(r.epsilon.begin(), r.epsilon.end()), float(r.covering_radius));
}

TEST(EnetRemesher, ReportedRadiiHoldWithEveryStageOnAScan) {
  // The radii reported for what remesh.enet runs by default (error-driven sites, a Lloyd step,
  // flips, the angle repair's moves and splits, the fit), checked by a labelled Dijkstra of our
  // own from the final sites: every fine vertex lies within the covering radius of a site and
  // one at it; the packing radius is the shortest path between two sites, found as the
  // shortest d(u) + |uw| + d(w) over the edges between two cells (a shortest path between
  // two sites crosses such an edge, and every such sum is a path between two sites).
  remesh::EnetOptions o;
  o.vertices = 3000;
  o.adapt = false;
  o.adapt = true;
  double eps = 0;
  FineSurface fine = demo_fine_surface("armadillo.off", o, &eps);
  ASSERT_TRUE(fine.constrained.empty()); // symmetric walks: no kept curve on the scan
  const remesh::EnetResult r = remesh::build_enet(std::move(fine), o, eps, no_stage);
  ASSERT_TRUE(r.repaired);
  EXPECT_GT(r.error_sites, 0u);
  EXPECT_GT(r.angle_repair.moves, 0u);
  const MetricGraph& g = r.graph;
  std::vector<uint32_t> label;
  const std::vector<double> d = dijkstra(g, r.sites, &label);
  const double covering = *std::max_element(d.begin(), d.end());
  EXPECT_NEAR(covering, r.covering_radius, 1e-9 * r.covering_radius);
  double packing = std::numeric_limits<double>::infinity();
  for (uint32_t u = 0; u < g.vertex_count(); ++u)
    for (uint32_t e = g.offset[u]; e < g.offset[u + 1]; ++e)
      if (label[g.target[e]] != label[u]) packing = std::min(packing, d[u] + g.weight[e] + d[g.target[e]]);
  EXPECT_NEAR(packing, r.packing_radius, 1e-9 * r.packing_radius);
  EXPECT_GT(r.packing_radius, 0.0);
}

TEST(EdgeFlips, RaiseTheMinimumAngleOfAFlatFanAndKeepTheMesh) {
  // A square split along its long-way diagonal after squashing: flipping fixes the slivers.
  SurfaceMesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 1, 0.2, 0, 0, 0.2, 0, 0.5, -0.05, 0};
  m.triangles = {0, 1, 2, 0, 2, 3, 0, 4, 1};
  const size_t flips = improve_by_flips(m, {});
  EXPECT_GE(flips, 1u);
  const Topology t = compute_topology(m);
  EXPECT_TRUE(t.manifold());
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_EQ(m.triangle_count(), 3u);
}

namespace {

SurfaceMesh cube_cage() {
  SurfaceMesh cube;
  cube.positions = {-1, -1, -1, -1, -1, 1, -1, 1, -1, -1, 1, 1, 1, -1, -1, 1, -1, 1, 1, 1, -1, 1, 1, 1};
  const uint32_t quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads)
    cube.triangles.insert(cube.triangles.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  return cube;
}

} // namespace

class LimitSurface : public ::testing::TestWithParam<SubdivisionScheme> {};

TEST_P(LimitSurface, CubeCageLimitIsAClosedSphereInsideTheCage) {
  const LimitSampling l = sample_limit_surface(cube_cage(), GetParam(), 12);
  const Topology t = compute_topology(l.mesh);
  EXPECT_TRUE(t.manifold());
  EXPECT_TRUE(t.closed());
  EXPECT_TRUE(t.consistently_oriented);
  EXPECT_EQ(t.genus, 0);
  // The limit lies in the cage's convex hull and, for this cage, well outside a ball of
  // radius 0.5; normals point out.
  for (size_t i = 0; i < l.mesh.vertex_count(); ++i) {
    const Vec3 p = l.mesh.vertex(i);
    for (double c : p)
      EXPECT_LT(std::abs(c), 1.0);
    EXPECT_GT(norm(p), 0.5);
    EXPECT_GT(dot(l.frames[i].normal, p), 0.0);
    EXPECT_GT(l.frames[i].k1 + l.frames[i].k2, 0.0) << "mean curvature of the bulging limit";
  }
}

TEST_P(LimitSurface, ExactCurvatureAgreesWithJetsOnADenseSampling) {
  // The patches' second derivatives against the jet fitted to a dense sampling of the same
  // limit surface: agreement away from the extraordinary points, where the limit curvature
  // itself is singular.
  const LimitSampling l = sample_limit_surface(cube_cage(), GetParam(), 40);
  std::vector<double> normals;
  for (const auto& f : l.frames)
    normals.insert(normals.end(), f.normal.begin(), f.normal.end());
  const auto jets = estimate_curvature(l.mesh, normals, CurvatureOptions{});
  std::vector<double> errors;
  for (size_t i = 0; i < jets.size(); ++i) {
    const double mean_exact = 0.5 * (l.frames[i].k1 + l.frames[i].k2);
    errors.push_back(std::abs(0.5 * (jets[i].k1 + jets[i].k2) - mean_exact) / mean_exact);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.02) << "median relative error of the mean curvature";
  EXPECT_LT(errors[errors.size() * 9 / 10], 0.05) << "90th percentile";
}

INSTANTIATE_TEST_SUITE_P(Schemes, LimitSurface,
                         ::testing::Values(SubdivisionScheme::CatmullClark, SubdivisionScheme::Loop),
                         [](const auto& info) {
                           return std::string(info.param == SubdivisionScheme::Loop ? "loop" : "catmark");
                         });

TEST(EnetRemesher, FandiskKeepsItsCreases) {
  // fandisk's sharp edges are constraint curves: their corners are sites, and every vertex on
  // a crease belongs to the cell of a site on the creases (so the dual's edges follow them).
  remesh::EnetOptions o;
  o.vertices = 3000;
  double eps = 0;
  FineSurface fine = demo_fine_surface("fandisk.off", o, &eps);
  EXPECT_GT(fine.constrained.size(), 500u);
  EXPECT_GT(fine.corners.size(), 10u);
  const remesh::EnetResult r = remesh::build_enet(std::move(fine), o, eps, no_stage);
  EXPECT_TRUE(r.repaired);
  std::vector<uint8_t> is_site(r.graph.vertex_count(), 0);
  for (uint32_t s : r.sites)
    is_site[s] = 1;
  for (uint32_t c : r.fine.corners)
    EXPECT_TRUE(is_site[c]) << "corner " << c;
  size_t on_curves = 0;
  for (size_t v = 0; v < r.graph.vertex_count(); ++v)
    if (r.graph.vertex_constrained[v]) {
      ++on_curves;
      EXPECT_TRUE(r.graph.vertex_constrained[r.sites[r.owner[v]]])
          << "crease vertex " << v << " in an interior cell";
    }
  EXPECT_GT(on_curves, 1000u);
  const Topology t = compute_topology(r.mesh);
  EXPECT_TRUE(t.manifold() && t.closed());
  EXPECT_EQ(t.genus, 0);
}

TEST(VertexFit, MovingTheWorstSpotsVerticesWithinTheirCellsLowersTheLargestError) {
  // Armadillo's scan detail leaves spots whose errors have both signs around a vertex, which no
  // offset along its normal balances; trying the vertex at the other fine vertices of its cell
  // lowers the largest error further, on the same triangles and within the angle bound.
  remesh::EnetOptions o;
  o.vertices = 2000;
  o.fit = false;
  o.adapt = false;
  double eps = 0;
  FineSurface fine = demo_fine_surface("armadillo.off", o, &eps);
  const remesh::EnetResult r = remesh::build_enet(std::move(fine), o, eps, no_stage);
  std::vector<uint8_t> keep(r.sites.size(), 0);
  for (size_t s = 0; s < r.sites.size(); ++s)
    keep[s] = r.graph.vertex_constrained[r.sites[s]];
  remesh::VertexFitOptions sweeps_only, with_spots;
  sweeps_only.spot_rounds = 0;
  SurfaceMesh a = r.mesh, b = r.mesh;
  const remesh::VertexFitStats sa = remesh::fit_vertices(a, r.owner, r.fine.mesh, keep, sweeps_only);
  const remesh::VertexFitStats sb = remesh::fit_vertices(b, r.owner, r.fine.mesh, keep, with_spots);
  EXPECT_EQ(sa.relocated, 0u);
  EXPECT_GT(sb.relocated, 0u);
  EXPECT_LE(sb.error_after, 0.97 * sa.error_after) << sa.error_after << " -> " << sb.error_after;
  EXPECT_LT(sb.error_after, sb.error_before);
  ASSERT_EQ(a.triangles, b.triangles);
  // Every vertex is a fine vertex of its own cell moved along its normal by at most half its
  // shortest edge, and no angle went below the bound.
  std::vector<double> shortest(b.vertex_count(), std::numeric_limits<double>::infinity());
  double smallest = 180;
  for (size_t t = 0; t < b.triangle_count(); ++t) {
    const auto c = b.triangle(t);
    const auto angles = triangle_angles(b.vertex(c[0]), b.vertex(c[1]), b.vertex(c[2]));
    smallest = std::min({smallest, angles[0], angles[1], angles[2]});
    for (int j = 0; j < 3; ++j) {
      const uint32_t u = c[size_t(j)], v = c[size_t(j + 1) % 3];
      const double l = norm(sub(r.mesh.vertex(u), r.mesh.vertex(v)));
      shortest[u] = std::min(shortest[u], l), shortest[v] = std::min(shortest[v], l);
    }
  }
  EXPECT_GE(smallest, 20.0 - 1e-9);
  std::vector<double> nearest(b.vertex_count(), std::numeric_limits<double>::infinity());
  for (size_t v = 0; v < r.owner.size(); ++v)
    if (const uint32_t s = r.owner[v]; s < b.vertex_count())
      nearest[s] = std::min(nearest[s], norm(sub(b.vertex(s), r.fine.mesh.vertex(uint32_t(v)))));
  for (uint32_t s = 0; s < b.vertex_count(); ++s)
    EXPECT_LE(nearest[s], 0.5 * shortest[s] * (1 + 1e-9)) << "vertex " << s;
}

TEST(VoronoiDual, AStripOneCellWideMissesItsDualEdgesAndAsksForSites) {
  // A 40 x 2 strip with sites on its centre line every 4 units: each cell spans the width, so
  // neighbouring cells share Voronoi edges from boundary to boundary and no dual triangle.
  SurfaceMesh strip;
  const int nx = 40, ny = 2;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      strip.positions.insert(strip.positions.end(), {double(i), double(j), 0.0});
  auto id = [&](int i, int j) { return uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      strip.triangles.insert(strip.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j),
                                                     id(i + 1, j + 1), id(i, j + 1)});
  const std::vector<MetricTensor> metric(strip.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  const MetricGraph g = build_metric_graph(strip, metric, {});
  FarthestPointSampler s(g);
  std::vector<uint32_t> sites;
  for (int i = 2; i < nx; i += 4)
    sites.push_back(id(i, 1));
  s.reset(sites);
  const VoronoiDual d = voronoi_dual(strip, g, s.owner(), s.distance(), s.sites());
  EXPECT_TRUE(d.triangles.empty());
  EXPECT_EQ(d.missing_dual_edges, sites.size() - 1);
  EXPECT_FALSE(d.manifold());
}

TEST(VoronoiDual, ABoundaryLoopMetByFewerThanThreeCellsAsksForASite) {
  // A square with one or two sites: the dual cannot keep its boundary (no triangle), and each
  // round adds the loop's vertex farthest from its site; three sites meet it.
  const SurfaceMesh square = to_surface(test::grid(12));
  const std::vector<MetricTensor> metric(square.vertex_count(), MetricTensor{1, 0, 0, 1, 0, 1});
  const MetricGraph g = build_metric_graph(square, metric, {});
  FarthestPointSampler s(g);
  s.insert(0);
  for (int round = 0; round < 2; ++round) {
    const VoronoiDual d = voronoi_dual(square, g, s.owner(), s.distance(), s.sites());
    EXPECT_EQ(d.thin_boundary_loops, 1u) << "round " << round;
    ASSERT_FALSE(d.repairs.empty());
    s.insert(d.repairs.back());
  }
  EXPECT_EQ(voronoi_dual(square, g, s.owner(), s.distance(), s.sites()).thin_boundary_loops, 0u);
}
