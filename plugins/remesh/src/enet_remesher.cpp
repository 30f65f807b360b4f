#include "enet_remesher.hpp"

#include <delone_common/feature_edges.hpp>
#include <delone_common/triangle_quality.hpp>
#include <delone_common/vertex_normals.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace delone::remesh {
namespace {

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double mean_edge_length(const SurfaceMesh& m) {
  double sum = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j)
      sum += norm(sub(m.vertex(m.triangles[3 * t + j]), m.vertex(m.triangles[3 * t + (j + 1) % 3])));
  return m.triangle_count() ? sum / double(3 * m.triangle_count()) : 0;
}

} // namespace

double metric_area(const SurfaceMesh& mesh, const std::vector<MetricTensor>& metric) {
  double mu = 0;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const auto v = mesh.triangle(t);
    const Vec3 n = cross(sub(mesh.vertex(v[1]), mesh.vertex(v[0])), sub(mesh.vertex(v[2]), mesh.vertex(v[0])));
    const double area = 0.5 * norm(n);
    if (area == 0) continue;
    double density = 0;
    for (uint32_t i : v)
      density += metric_area_density(metric[i], n) / 3;
    mu += area * density;
  }
  return mu;
}

FineSurface mesh_fine_surface(const SurfaceMesh& input, const EnetOptions& o, const StageFn& stage,
                              double* estimated_epsilon) {
  FineSurface fine;
  fine.mesh = input;
  fine.input_vertices = input.vertex_count();
  const double diag = input.diagonal();
  const std::vector<double> normals = vertex_normals(input, NormalWeighting::Angle, 0).normals;
  std::vector<CurvatureFrame> frames(input.vertex_count());
  if (o.metric != MetricKind::Euclidean) {
    CurvatureOptions co;
    co.neighbors = o.curvature_neighbors;
    // A radius of curvature below two mean edge lengths is not resolved by the input: noise or
    // a crease (kept by the constraints instead).
    const double edge = mean_edge_length(input);
    co.max_curvature = edge > 0 ? 0.5 / edge : 0;
    frames = estimate_curvature(input, normals, co, [&](double f) { stage("curvature", f); });
  } else {
    for (size_t i = 0; i < frames.size(); ++i) {
      Vec3 n = {normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]};
      if (norm(n) > 0) frames[i].normal = scale(1 / norm(n), n);
    }
  }
  MetricOptions mo;
  mo.kind = o.metric;
  mo.delta = o.delta / diag;
  mo.isophotic_scale = o.isophotic_scale * diag;
  mo.max_anisotropy = o.max_anisotropy;
  std::vector<double> feature;
  if (o.metric == MetricKind::Graded)
    feature = lipschitz_feature_size(input, frames, o.feature_size_min * diag, o.feature_size_max * diag);
  fine.metric.resize(input.vertex_count());
  for (size_t i = 0; i < frames.size(); ++i)
    fine.metric[i] = metric_tensor(frames[i], mo, feature.empty() ? 1.0 : feature[i]);

  const FeatureEdges features = feature_edges(input, o.feature_angle, o.preserve_boundary);
  fine.constrained = features.edges;
  fine.corners = features.corners;

  // An epsilon-net of n points in a surface of metric area mu has epsilon about
  // sqrt(mu / n) (paper 001 Lemma 3.1); the constant is what Gonzalez gives on the sphere.
  const double mu = metric_area(input, fine.metric);
  const double eps = o.epsilon > 0 ? o.epsilon : 1.1 * std::sqrt(mu / double(std::max<size_t>(o.vertices, 1)));
  *estimated_epsilon = eps;
  stage("sampling", 0);
  fine.refinement = refine_to_metric(fine.mesh, fine.metric, fine.constrained, eps / o.resolution, o.max_samples,
                                     [&](double f) { stage("sampling", f); });
  return fine;
}

EnetResult build_enet(FineSurface fine, const EnetOptions& o, double estimated_epsilon, const StageFn& stage) {
  EnetResult r;
  r.estimated_epsilon = estimated_epsilon;
  r.fine = std::move(fine);
  const SurfaceMesh& m = r.fine.mesh;
  r.metric_area = metric_area(m, r.fine.metric);
  r.graph = build_metric_graph(m, r.fine.metric, r.fine.constrained);
  const size_t n = m.vertex_count();
  FarthestPointSampler sampler(r.graph);
  constexpr double inf = std::numeric_limits<double>::infinity();

  // Corners of the constraint curves are sites from the start, then one seeded vertex; the
  // farthest vertex then reaches every component and constraint curve left (infinite first).
  std::vector<uint8_t> is_site(n, 0);
  auto insert = [&](FarthestPointSampler& s, uint32_t v) {
    if (is_site[v]) return false;
    is_site[v] = 1;
    s.insert(v);
    return true;
  };
  auto seed = [&](FarthestPointSampler& s) {
    size_t count = 0;
    for (uint32_t c : r.fine.corners)
      count += insert(s, c);
    if (r.fine.corners.empty() && n > 0) count += insert(s, uint32_t(splitmix(o.seed) % n));
    return count;
  };
  // Greedy insertion until `target` sites or the farthest candidate is within `radius`.
  auto greedy = [&](FarthestPointSampler& s, size_t target, double radius, bool count) {
    while (s.sites().size() < target) {
      const uint32_t v = s.farthest();
      const double d = s.distance()[v];
      if (d <= radius || !insert(s, v)) break;
      if (count) {
        if (d == inf) {
          ++r.seed_sites;
        } else {
          ++r.greedy_sites;
          r.greedy_radius = d;
        }
      }
      if ((s.sites().size() & 511) == 0) stage("farthest point", double(s.sites().size()) / double(target));
    }
  };
  stage("farthest point", 0);
  const size_t target = o.epsilon > 0 ? n : std::min(o.vertices, n);
  double radius = o.epsilon;
  const bool constrained = !r.fine.constrained.empty();
  if (constrained && o.epsilon <= 0) {
    // A trial net finds the epsilon the target count reaches, so the constraint curves can be
    // sampled to it first: otherwise a site just off a curve and a later one on it make slivers.
    FarthestPointSampler trial(r.graph);
    seed(trial);
    greedy(trial, target, 0, false);
    radius = trial.covering_radius();
    std::fill(is_site.begin(), is_site.end(), 0);
  }
  r.seed_sites = seed(sampler);
  std::vector<uint8_t> interior;
  if (constrained) {
    // The curves first, to half the epsilon (as Delaunay refinement protects boundaries: a
    // point beside a curve is then never the farthest), then only the rest of the surface, so
    // no curve vertex becomes a site just beside an interior one.
    sampler.set_candidates(&r.graph.vertex_constrained);
    greedy(sampler, target, 0.5 * radius, true);
    interior.resize(n);
    for (size_t v = 0; v < n; ++v)
      interior[v] = !r.graph.vertex_constrained[v];
    sampler.set_candidates(&interior);
  }
  greedy(sampler, target, o.epsilon, true);

  // The dual, repaired until it is a 2-manifold (paper 002 section 5: added sites remove orphans).
  stage("dual", 0);
  VoronoiDual dual = voronoi_dual(m, sampler.owner(), sampler.distance(), sampler.sites());
  for (; !dual.manifold() && r.repair_rounds < o.repair_rounds; ++r.repair_rounds) {
    r.orphans_repaired += dual.orphan_pieces;
    r.non_disk_repaired += dual.non_disk_cells;
    r.non_manifold_repaired += dual.non_manifold_edges + dual.non_manifold_vertices + dual.lonely_sites;
    for (uint32_t v : dual.repairs)
      if (insert(sampler, v)) ++r.repair_sites;
    stage("repair", double(r.repair_rounds + 1) / double(o.repair_rounds));
    dual = voronoi_dual(m, sampler.owner(), sampler.distance(), sampler.sites());
  }
  r.repaired = dual.manifold();

  r.sites = sampler.sites();
  r.owner = sampler.owner();
  r.distance = sampler.distance();
  r.mesh.positions.reserve(3 * r.sites.size());
  for (uint32_t v : r.sites) {
    const Vec3 p = m.vertex(v);
    r.mesh.positions.insert(r.mesh.positions.end(), p.begin(), p.end());
  }
  r.mesh.triangles = std::move(dual.triangles);
  r.epsilon.assign(r.sites.size(), 0.f);
  for (size_t v = 0; v < n; ++v) {
    if (r.owner[v] >= r.sites.size() || r.distance[v] == inf) continue;
    r.covering_radius = std::max(r.covering_radius, r.distance[v]);
    float& e = r.epsilon[r.owner[v]];
    e = std::max(e, float(r.distance[v]));
  }
  stage("packing", 0);
  const std::vector<double> nearest = nearest_site_distances(r.graph, r.sites);
  r.packing_radius = nearest.empty() ? 0 : *std::min_element(nearest.begin(), nearest.end());
  return r;
}

} // namespace delone::remesh
