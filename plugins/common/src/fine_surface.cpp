#include <delone_common/fine_surface.hpp>

#include <delone_common/feature_edges.hpp>
#include <delone_common/morton_order.hpp>
#include <delone_common/triangle_quality.hpp>
#include <delone_common/vertex_normals.hpp>

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>

namespace delone {

// The constant is what Gonzalez's nets reach here on spheres and on real meshes (within ten
// percent).
double net_epsilon(double mu, size_t n) {
  return 0.85 * std::sqrt(mu / double(std::max<size_t>(n, 1)));
}

namespace {

// An input that alone offers 10 or more vertices per site (a large scan remeshed coarsely):
// its own vertices resolve the metric, so the fine sampling needs less refinement and the
// jets can take their neighbours from the edge rings.
bool dense_input(size_t input_vertices, double target) {
  return double(input_vertices) >= 10 * target;
}

double surface_area(const SurfaceMesh& m) {
  double a = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto v = m.triangle(t);
    a += triangle_area(m.vertex(v[0]), m.vertex(v[1]), m.vertex(v[2]));
  }
  return a;
}

double mean_edge_length(const SurfaceMesh& m) {
  double sum = 0;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j)
      sum += norm(sub(m.vertex(m.triangles[3 * t + j]), m.vertex(m.triangles[3 * t + (j + 1) % 3])));
  return m.triangle_count() ? sum / double(3 * m.triangle_count()) : 0;
}

// Renumbers the fine vertices in Morton order: the refinement appends midpoints far (in
// memory) from their neighbours, and the graph walks that follow (Dijkstra, cells, the dual)
// then miss the cache on most steps (1M-triangle inputs: a quarter faster in this order).
void reorder_spatially(FineSurface& fine, const ProgressFn& poll) {
  const std::vector<uint32_t> order = morton_order(fine.mesh.positions);
  if (poll) poll(1);
  std::vector<uint32_t> index(order.size());
  for (uint32_t i = 0; i < order.size(); ++i)
    index[order[i]] = i;
  std::vector<double> positions(fine.mesh.positions.size());
  std::vector<MetricTensor> metric(fine.metric.size());
  for (uint32_t i = 0; i < order.size(); ++i) {
    std::copy_n(fine.mesh.positions.begin() + 3 * order[i], 3, positions.begin() + 3 * i);
    metric[i] = fine.metric[order[i]];
    tick(poll, i, 1);
  }
  fine.mesh.positions.swap(positions);
  fine.metric.swap(metric);
  for (size_t i = 0; i < fine.mesh.triangles.size(); ++i) {
    fine.mesh.triangles[i] = index[fine.mesh.triangles[i]];
    tick(poll, i, 1);
  }
  // The triangles in the order of their smallest vertex (a counting sort, stable): the
  // refinement appends a triangle's children far from it, and every pass over the triangles
  // (the graph's edge table, the metric area, the dual) then jumped about the vertices (the
  // graph stage took twice as long).
  const std::vector<uint32_t>& t = fine.mesh.triangles;
  const size_t nt = t.size() / 3;
  std::vector<uint32_t> start(order.size() + 1, 0);
  auto smallest = [&](size_t f) { return std::min({t[3 * f], t[3 * f + 1], t[3 * f + 2]}); };
  for (size_t f = 0; f < nt; ++f)
    ++start[smallest(f) + 1];
  for (size_t v = 0; v < order.size(); ++v)
    start[v + 1] += start[v];
  std::vector<uint32_t> sorted(t.size());
  for (size_t f = 0; f < nt; ++f) {
    const uint32_t at = start[smallest(f)]++;
    std::copy_n(t.begin() + 3 * long(f), 3, sorted.begin() + 3 * long(at));
    tick(poll, f, 1);
  }
  fine.mesh.triangles.swap(sorted);
  for (uint64_t& e : fine.constrained)
    e = edge_key(index[uint32_t(e >> 32)], index[uint32_t(e & 0xffffffffu)]);
  std::sort(fine.constrained.begin(), fine.constrained.end());
  for (uint32_t& c : fine.corners)
    c = index[c];
  for (uint32_t& v : fine.coarse.fine_vertex)
    v = index[v];
}

// From shape operators at the vertices of fine.mesh: the metric, the kept curves and the
// refinement to the target's resolution.
void finish_fine_surface(FineSurface& fine, const SurfaceMesh& input,
                         const std::vector<CurvatureFrame>& frames, const FeatureEdges& features,
                         const FineSurfaceOptions& o, const StageFn& stage, double* estimated_epsilon) {
  const double diag = input.diagonal();
  MetricOptions mo;
  mo.kind = o.metric;
  mo.delta = o.delta / diag;
  mo.isophotic_scale = o.isophotic_scale * diag;
  mo.max_anisotropy = o.max_anisotropy > 0 ? o.max_anisotropy : 2;
  std::vector<double> feature;
  if (o.metric == MetricKind::Graded)
    feature = lipschitz_feature_size(input, frames, o.feature_size_min * diag, o.feature_size_max * diag);
  fine.metric.resize(frames.size());
  tbb::parallel_for(size_t(0), frames.size(), [&](size_t i) {
    fine.metric[i] = o.vertex_metric.size() == frames.size()
                         ? o.vertex_metric[i]
                         : metric_tensor(frames[i], mo, feature.empty() ? 1.0 : feature[i]);
  });

  fine.constrained = features.edges;
  fine.corners = features.corners;

  const double mu = metric_area(input, fine.metric);
  const double eps = o.epsilon > 0 ? o.epsilon : net_epsilon(mu, o.vertices);
  *estimated_epsilon = eps;
  stage("sampling", 0);
  // Automatic: 3, or 2 where the input alone offers 10 or more vertices per site (large scans:
  // the refinement to 3 doubled the fine sampling there, and so the time, for 15 percent less
  // error).
  const double target = o.epsilon > 0 ? mu / (eps / 0.85) / (eps / 0.85) : double(o.vertices);
  fine.resolution = o.resolution > 0 ? o.resolution : (dense_input(fine.mesh.vertex_count(), target) ? 2 : 3);
  // With keep_coarse, the last stage of the refinement with at most six vertices per site (its
  // vertices stay, and keep their numbers: the refinement only appends), for the greedy net's
  // first sites.
  std::vector<uint32_t> coarse_triangles;
  fine.refinement = refine_to_metric(
      fine.mesh, fine.metric, fine.constrained, eps / fine.resolution, o.max_samples,
      [&](double f) { stage("sampling", f); }, o.keep_coarse ? &coarse_triangles : nullptr,
      size_t(6 * target));
  if (!coarse_triangles.empty()) {
    CoarseSurface& coarse = fine.coarse;
    coarse.mesh.triangles = std::move(coarse_triangles);
    const size_t n = *std::max_element(coarse.mesh.triangles.begin(), coarse.mesh.triangles.end()) + 1;
    coarse.mesh.positions.assign(fine.mesh.positions.begin(), fine.mesh.positions.begin() + 3 * long(n));
    coarse.metric.assign(fine.metric.begin(), fine.metric.begin() + long(n));
    coarse.fine_vertex.resize(n);
    for (uint32_t v = 0; v < n; ++v)
      coarse.fine_vertex[v] = v;
  }
  reorder_spatially(fine, [&](double f) { stage("sampling", f); });
}

} // namespace

FineSurface mesh_fine_surface(const SurfaceMesh& input, const FineSurfaceOptions& o, const StageFn& stage,
                              double* estimated_epsilon) {
  FineSurface fine;
  fine.mesh = input;
  fine.input_vertices = input.vertex_count();
  stage("curvature", 0);
  const std::vector<double> normals = unsplit_vertex_normals(input, NormalWeighting::Angle);
  std::vector<CurvatureFrame> frames(input.vertex_count());
  // The kept curves need only the input: found on the other core while the jets are fitted
  // (one serial pass over the edges, a quarter of a second on 1M triangles).
  FeatureEdges features;
  tbb::task_group curves;
  curves.run([&] { features = feature_edges(input, o.feature_angle, o.preserve_boundary); });
  struct Join { // a cancel thrown by the curvature stage waits for the curves before unwinding
    tbb::task_group& g;
    ~Join() {
      try {
        g.wait();
      } catch (...) {
      }
    }
  } join{curves};
  if (o.metric != MetricKind::Euclidean && o.vertex_metric.size() != input.vertex_count()) {
    CurvatureOptions co;
    co.neighbors = o.curvature_neighbors;
    // On coarse inputs the nearest vertices in space fit better (elephant at 5k: 0.23 against
    // 0.30 percent Hausdorff with rings); on dense ones rings are as good and 3x faster.
    if (o.epsilon <= 0 && dense_input(input.vertex_count(), double(o.vertices)))
      co.neighborhood = CurvatureNeighborhood::Rings;
    // A radius of curvature below two mean edge lengths is not resolved by the input (noise
    // or a crease, kept by the constraints instead), nor one below the output's spacing
    // sqrt(area / n) by the output: clamped to the larger of the two radii.
    const double edge = mean_edge_length(input);
    const double spacing =
        o.epsilon > 0 ? 0 : std::sqrt(surface_area(input) / double(std::max<size_t>(o.vertices, 1)));
    const double radius = std::max(2 * edge, spacing);
    co.max_curvature = radius > 0 ? 1 / radius : 0;
    frames = estimate_curvature(input, normals, co, [&](double f) { stage("curvature", f); });
  } else {
    for (size_t i = 0; i < frames.size(); ++i) {
      Vec3 n = {normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]};
      if (norm(n) > 0) frames[i].normal = scale(1 / norm(n), n);
    }
  }
  curves.wait();
  finish_fine_surface(fine, input, frames, features, o, stage, estimated_epsilon);
  return fine;
}

FineSurface limit_fine_surface(const SurfaceMesh& cage, SubdivisionScheme scheme, const FineSurfaceOptions& o,
                               const StageFn& stage, double* estimated_epsilon) {
  stage("limit surface", 0);
  // A grid per ptex face giving the sampling about 3 resolution^2 samples per target vertex.
  const bool loop = scheme == SubdivisionScheme::Loop;
  const size_t ptex = loop ? cage.triangle_count() : 3 * cage.triangle_count();
  const double resolution = o.resolution > 0 ? o.resolution : 3;
  const double wanted = 3 * resolution * resolution * double(std::max<size_t>(o.vertices, 100));
  const double per_face = wanted / double(std::max<size_t>(ptex, 1)) * (loop ? 2 : 1);
  const int grid = std::clamp(int(std::ceil(std::sqrt(per_face))), 2, 128);
  LimitSampling limit = sample_limit_surface(cage, scheme, grid);
  FineSurface fine;
  fine.mesh = std::move(limit.mesh);
  fine.input_vertices = fine.mesh.vertex_count();
  std::vector<CurvatureFrame> frames = std::move(limit.frames);
  const SurfaceMesh surface = fine.mesh;
  FineSurfaceOptions limit_options = o; // the grid above is made for its resolution
  limit_options.resolution = resolution;
  stage("features", 0);
  const FeatureEdges features = feature_edges(surface, o.feature_angle, o.preserve_boundary);
  finish_fine_surface(fine, surface, frames, features, limit_options, stage, estimated_epsilon);
  return fine;
}
} // namespace delone
