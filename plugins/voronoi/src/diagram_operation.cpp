// voronoi.diagram: a Voronoi diagram on a surface under a chosen metric, its orphans found and,
// on request, repaired by added sites (paper 002 section 5), output as the input cut along the
// cell boundaries with each triangle's cell.
#include "diagram_parameters.hpp"
#include "operations.hpp"

#include <delone_common/curvature.hpp>
#include <delone_common/farthest_point_sampling.hpp>
#include <delone_common/fine_surface.hpp>
#include <delone_common/input_repair.hpp>
#include <delone_common/plugin_host.hpp>
#include <delone_common/point_neighbors.hpp>
#include <delone_common/region_colours.hpp>
#include <delone_common/seg_parameters.hpp>
#include <delone_common/surface_sampling.hpp>
#include <delone_common/triangle_quality.hpp>
#include <delone_common/vertex_normals.hpp>
#include <delone_common/voronoi_cells.hpp>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>

namespace delone::voronoi {
namespace {

std::vector<uint32_t> nearest_vertices(const SurfaceMesh& mesh, const std::vector<double>& points) {
  const PointIndex index(mesh.positions);
  std::vector<uint32_t> out(points.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) {
    uint32_t v = 0;
    double d2 = 0;
    index.knn(points.data() + 3 * i, 1, &v, &d2);
    out[i] = v;
  }
  return out;
}

// Identity tensors: the graph's weights are arc lengths.
std::vector<MetricTensor> identity_tensors(size_t n) {
  return std::vector<MetricTensor>(n, {1, 0, 0, 1, 0, 1});
}

struct Diagram {
  std::vector<uint32_t> owner;  // site index per vertex of the surface
  std::vector<double> distance; // to that site, in the metric
};

void run_diagram(const Host& host, const nlohmann::json& params, const delone_mesh* inputs,
                 size_t input_count, delone_mesh* output) {
  const DiagramParameters p = read_diagram_parameters(params);
  const std::string metric = p.metric;
  const bool geodesic = metric != "seg" && metric != "labelle_shewchuk";
  const RepairedMesh prepared = prepare_surface(host, inputs[0], params, "voronoi.diagram");
  const SurfaceMesh& input = prepared.mesh;
  const double diag = input.diagonal();
  double anisotropy = p.max_anisotropy;
  if (anisotropy <= 0) anisotropy = (metric == "riemannian" || metric == "labelle_shewchuk") ? 10 : 2;
  auto t0 = std::chrono::steady_clock::now();
  auto lap = [&](const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    host.stage_time(stage, std::chrono::duration<double>(now - t0).count());
    t0 = now;
  };

  // The sites asked for: positions (snapped to the surface's vertices once it is built).
  const std::vector<int64_t> ids = p.sites.get<std::vector<int64_t>>();
  std::vector<double> site_points;
  if (!ids.empty()) {
    const SurfaceMesh original = host.read(inputs[0]);
    for (int64_t id : ids) {
      if (id < 0 || size_t(id) >= original.vertex_count())
        throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                          "voronoi.diagram: site vertex " + std::to_string(id) +
                              " is not a vertex of the input (" + std::to_string(original.vertex_count()) +
                              " vertices)");
      for (int k = 0; k < 3; ++k)
        site_points.push_back(original.positions[3 * size_t(id) + k]);
    }
  } else if (input_count > 1) {
    site_points = host.read(inputs[1]).positions;
    if (site_points.empty())
      throw PluginError(DELONE_ERROR_BAD_INPUT,
                        "voronoi.diagram: the second input (the sites) has no points");
  }
  const size_t wanted = site_points.empty() ? size_t(p.site_count) : site_points.size() / 3;

  // The surface the cells are computed on: for geodesic metrics the fine sampling (distances by
  // Dijkstra over its edges), else the input itself (closed-form distances at its vertices,
  // boundaries placed exactly on its edges).
  FineSurface fine;
  std::vector<CurvatureFrame> frames;
  host.progress(0, "sampling");
  if (geodesic) {
    FineSurfaceOptions fo;
    fo.metric = metric == "euclidean"   ? MetricKind::Euclidean
                : metric == "isophotic" ? MetricKind::Isophotic
                                        : MetricKind::Curvature;
    fo.vertices = wanted;
    fo.delta = p.delta;
    fo.isophotic_scale = p.isophotic_scale;
    fo.max_anisotropy = anisotropy;
    fo.resolution = p.resolution;
    fo.max_samples = p.max_samples;
    fo.preserve_boundary = false; // cells cross creases and meet boundaries as distances say
    fo.feature_angle = 0;
    fo.curvature_neighbors = p.curvature_neighbors;
    double eps = 0;
    fine = mesh_fine_surface(
        input, fo, [&](const char* stage, double f) { host.progress(0.3 * f, stage); }, &eps);
    if (fine.refinement.limited)
      host.log(DELONE_LOG_WARNING,
               "voronoi.diagram: the fine sampling reached max_samples; cells are coarser "
               "than resolution asks");
  } else {
    fine.mesh = input;
    fine.input_vertices = input.vertex_count();
    if (metric == "labelle_shewchuk") {
      CurvatureOptions co;
      co.neighbors = p.curvature_neighbors;
      frames = estimate_curvature(input, unsplit_vertex_normals(input, NormalWeighting::Angle), co,
                                  [&](double f) { host.progress(0.3 * f, "curvature"); });
    }
  }
  const SurfaceMesh& surface = fine.mesh;
  const size_t nv = surface.vertex_count();
  lap("sampling");

  // Sites on the surface's vertices.
  host.progress(0.3, "sites");
  std::vector<uint32_t> site_vertex;
  const MetricGraph arc = build_metric_graph(surface, identity_tensors(nv), {});
  if (!site_points.empty()) {
    site_vertex = nearest_vertices(surface, site_points);
  } else if (p.sampling == "uniform") {
    const std::vector<double> random = sample_surface(surface, wanted, p.seed);
    site_vertex =
        nearest_vertices(surface, std::vector<double>(random.end() - 3 * long(wanted), random.end()));
  } else {
    FarthestPointSampler fps(arc);
    std::mt19937_64 rng(p.seed);
    fps.insert(uint32_t(rng() % nv));
    while (fps.sites().size() < std::min(wanted, nv)) {
      host.progress(0.3 + 0.2 * double(fps.sites().size()) / double(wanted), "sites");
      fps.insert(fps.farthest());
    }
    site_vertex = fps.sites();
  }
  const size_t asked_sites = site_vertex.size();
  {
    std::set<uint32_t> seen;
    std::vector<uint32_t> unique;
    for (uint32_t v : site_vertex)
      if (seen.insert(v).second) unique.push_back(v);
    if (unique.size() < site_vertex.size())
      host.log(DELONE_LOG_WARNING, "voronoi.diagram: " + std::to_string(site_vertex.size() - unique.size()) +
                                       " sites fell on the same surface vertex as another and were merged");
    site_vertex = unique;
  }
  lap("sites");

  // The metric's cells.
  SegSetup seg;
  MetricGraph graph;
  std::vector<MetricTensor> tensors;
  if (geodesic) {
    graph = build_metric_graph(surface, fine.metric, {});
  } else if (metric == "seg") {
    seg = seg_setup(host, inputs[0], prepared, params, "voronoi.diagram");
  } else {
    MetricOptions mo;
    mo.kind = MetricKind::Curvature;
    mo.delta = p.delta / diag;
    mo.max_anisotropy = anisotropy;
    tensors.resize(nv);
    for (size_t v = 0; v < nv; ++v)
      tensors[v] = metric_tensor(frames[v], mo);
  }
  // One diagram: for geodesic metrics the cells of a multi-source Dijkstra on the fine sampling
  // (connected by construction: a vertex's path to its site stays in its cell); for the
  // closed-form metrics the labels at the surface's vertices, the boundaries refined
  // `boundary_refinement` times at edge midpoints, and pieces narrower than the samples
  // settled (voronoi_cells.hpp).
  const int refinement = p.boundary_refinement;
  const size_t base_vertices = nv;
  SurfaceMesh cells_mesh;   // what the cells are labelled on (the surface, refined at boundaries)
  std::vector<double> data; // per vertex of cells_mesh: the embedding (seg) or the position
  size_t k = 3;
  double stretch = 1; // labelle_shewchuk: the largest stretch of a tensor (bounds d's slope)
  if (metric == "labelle_shewchuk")
    for (const MetricTensor& m : tensors)
      stretch = std::max(stretch, std::sqrt(m[0] + m[3] + m[5])); // sqrt(trace) >= sqrt(lambda_max)
  size_t settled = 0;
  // The surface's area and how long its edges are in the closed-form metrics' data (the
  // embedding, or the position) per model unit, on average: the same for every round of repair.
  double surface_area = 0, data_per_model = 0;
  if (!geodesic) {
    const std::vector<double>& base = metric == "seg" ? seg.embedding.coordinates : surface.positions;
    const size_t kb = metric == "seg" ? seg.embedding.dimension : 3;
    for (size_t t = 0; t < surface.triangle_count(); ++t) {
      const auto v = surface.triangle(t);
      surface_area += triangle_area(surface.vertex(v[0]), surface.vertex(v[1]), surface.vertex(v[2]));
      for (int j = 0; j < 3; ++j) {
        const uint32_t a = v[size_t(j)], b = v[size_t((j + 1) % 3)];
        double s2 = 0;
        for (size_t c = 0; c < kb; ++c)
          s2 += (base[kb * a + c] - base[kb * b + c]) * (base[kb * a + c] - base[kb * b + c]);
        data_per_model += std::sqrt(s2) / std::max(1e-300, norm(sub(surface.vertex(a), surface.vertex(b))));
      }
    }
    data_per_model /= double(std::max<size_t>(1, 3 * surface.triangle_count()));
  }
  // The last report, which the loops below repeat as their cancellation poll.
  double last_fraction = 0.5;
  const char* last_stage = "cells";
  const ProgressFn poll = [&](double) { host.progress(last_fraction, last_stage); };
  auto compute = [&](const std::vector<uint32_t>& sv) {
    Diagram d;
    cells_mesh = surface;
    if (geodesic) {
      FarthestPointSampler fps(graph);
      fps.reset(sv);
      d.owner = fps.owner();
      d.distance = fps.distance();
      return d;
    }
    std::vector<CellLabel> labels(base_vertices);
    std::vector<Vec3> positions;
    std::vector<MetricTensor> site_tensors;
    for (uint32_t v : sv) {
      positions.push_back(surface.vertex(v));
      if (!tensors.empty()) site_tensors.push_back(tensors[v]);
    }
    std::unique_ptr<LiftedSites> lifted;
    std::unique_ptr<TensorSites> tensor_sites;
    CellQuery query;
    if (metric == "seg") {
      k = seg.embedding.dimension;
      data = seg.embedding.coordinates;
      lifted = std::make_unique<LiftedSites>(seg.embedding, sv);
      query = [&](const double* x) {
        CellLabel l;
        lifted->two_nearest(x, l.site, l.distance, l.second, l.second_distance);
        return l;
      };
    } else {
      k = 3;
      data = surface.positions;
      tensor_sites = std::make_unique<TensorSites>(positions, site_tensors);
      query = [&](const double* x) { return tensor_sites->label({x[0], x[1], x[2]}); };
    }
    parallel_for_polled(
        base_vertices, 16, poll, 0,
        [&](const tbb::blocked_range<size_t>& r) {
          for (size_t v = r.begin(); v != r.end(); ++v)
            labels[v] = query(data.data() + k * v);
        },
        2048);
    // Boundaries are resolved to a sixteenth of the cells' spacing, sqrt(area / sites) in the
    // data's units: finer inputs are not refined further.
    const double spacing = data_per_model * std::sqrt(surface_area / double(std::max<size_t>(1, sv.size())));
    refine_cell_boundaries(cells_mesh, data, k, labels, query, refinement, spacing / 16, poll);
    // An edge's length in the units of the distances: the embedded length for seg (distances to
    // a lifted site change no faster along it); for labelle_shewchuk its length stretched by
    // both tensors at play at its first end (the margin d_second - d_site changes by at most
    // that), sqrt(trace) bounding each tensor's largest stretch.
    auto stretch_of = [&](uint32_t site) {
      if (site >= site_tensors.size()) return stretch;
      const MetricTensor& m = site_tensors[site];
      return std::sqrt(m[0] + m[3] + m[5]);
    };
    settled = settle_unresolved_pieces(
        cells_mesh, labels, sv,
        [&](uint32_t a, uint32_t b) {
          double s2 = 0;
          for (size_t c = 0; c < k; ++c)
            s2 += (data[k * a + c] - data[k * b + c]) * (data[k * a + c] - data[k * b + c]);
          if (metric == "seg") return std::sqrt(s2);
          return 0.5 * (stretch_of(labels[a].site) + stretch_of(labels[a].second)) * std::sqrt(s2);
        },
        poll);
    d.owner.resize(labels.size());
    d.distance.resize(labels.size());
    for (size_t v = 0; v < labels.size(); ++v)
      d.owner[v] = labels[v].site, d.distance[v] = labels[v].distance;
    return d;
  };

  host.progress(0.5, "cells");
  Diagram d = compute(site_vertex);
  host.progress(0.5, "cells");
  CellPieces pieces = cell_pieces(cells_mesh, d.owner, site_vertex, d.distance, poll);
  lap("cells");
  nlohmann::json orphans_found = nlohmann::json::array();
  for (size_t s = 0; s < site_vertex.size(); ++s)
    if (pieces.pieces_of_site[s] > 1)
      orphans_found.push_back({{"site", s}, {"pieces", pieces.pieces_of_site[s]}});
  const size_t orphan_cells_before = pieces.orphan_cells();

  size_t rounds = 0, added = 0;
  bool stuck = false;
  const bool repair = p.repair_orphans;
  const PointIndex surface_index(surface.positions);
  if (repair) {
    const size_t max_rounds = p.repair_rounds;
    while (!pieces.orphan_pieces.empty() && rounds < max_rounds) {
      last_fraction = 0.6 + 0.2 * double(rounds) / double(max_rounds), last_stage = "orphans";
      host.progress(last_fraction, last_stage);
      ++rounds;
      // Paper 002 section 5: a site added where the orphan lies: at the piece's surface vertex
      // farthest from its site, or where the piece holds none (it lies between the surface's
      // vertices, on boundary midpoints), at the nearest surface vertex to its farthest point
      // that is not a site yet.
      std::set<uint32_t> existing(site_vertex.begin(), site_vertex.end());
      std::vector<uint32_t> best(pieces.piece_site.size(), UINT32_MAX);
      for (uint32_t v = 0; v < base_vertices; ++v) {
        const uint32_t q = pieces.piece[v];
        if (q == UINT32_MAX || existing.count(v)) continue;
        if (best[q] == UINT32_MAX || d.distance[v] > d.distance[best[q]]) best[q] = v;
      }
      const size_t before = site_vertex.size();
      for (size_t i = 0; i < pieces.orphan_pieces.size(); ++i) {
        uint32_t v = best[pieces.orphan_pieces[i]];
        if (v == UINT32_MAX) {
          const uint32_t far = pieces.orphan_vertices[i];
          std::array<uint32_t, 16> idx{};
          std::array<double, 16> d2{};
          const size_t found =
              surface_index.knn(cells_mesh.positions.data() + 3 * size_t(far), 16, idx.data(), d2.data());
          for (size_t j = 0; j < found && v == UINT32_MAX; ++j)
            if (!existing.count(idx[j])) v = idx[j];
        }
        if (v != UINT32_MAX && existing.insert(v).second) site_vertex.push_back(v), ++added;
      }
      if (site_vertex.size() == before) {
        stuck = true; // no vertex of the surface is left to put a site on near the orphans
        break;
      }
      d = compute(site_vertex);
      pieces = cell_pieces(cells_mesh, d.owner, site_vertex, d.distance, poll);
    }
    lap("orphans");
  }
  const size_t orphans_left = pieces.orphan_cells();

  // The surface cut along the cell boundaries.
  last_fraction = 0.85, last_stage = "cut";
  host.progress(0.85, "cut");
  auto crossing = [&](uint32_t u, uint32_t v) -> double {
    const uint32_t a = d.owner[u], b = d.owner[v];
    if (metric == "seg") {
      // Along the embedded edge x(t) = (1 - t) x(u) + t x(v), |x - A|^2 - |x - B|^2 is linear in t.
      const Embedding& e = seg.embedding; // sites are vertices of the surface: their lift is e's
      auto h = [&](uint32_t w) {
        double s = 0;
        for (size_t c = 0; c < k; ++c) {
          const double x = data[k * w + c], pa = e.point(site_vertex[a])[c], pb = e.point(site_vertex[b])[c];
          s += (x - pa) * (x - pa) - (x - pb) * (x - pb);
        }
        return s;
      };
      const double hu = h(u), hv = h(v);
      return hu == hv ? 0.5 : hu / (hu - hv);
    }
    if (metric == "labelle_shewchuk") {
      auto q = [&](uint32_t w, uint32_t s) {
        const Vec3 e = sub(cells_mesh.vertex(w), surface.vertex(site_vertex[s]));
        const MetricTensor& m = tensors[site_vertex[s]];
        return m[0] * e[0] * e[0] + m[3] * e[1] * e[1] + m[5] * e[2] * e[2] +
               2 * (m[1] * e[0] * e[1] + m[2] * e[0] * e[2] + m[4] * e[1] * e[2]);
      };
      const double hu = std::sqrt(q(u, a)) - std::sqrt(q(u, b)), hv = std::sqrt(q(v, a)) - std::sqrt(q(v, b));
      return hu == hv ? 0.5 : hu / (hu - hv);
    }
    // Geodesic: each end's distance to the other cell's site is at most its own neighbour's plus
    // the edge; the boundary is where those bounds meet.
    double length = 0;
    for (uint32_t i = graph.offset[u]; i < graph.offset[u + 1]; ++i)
      if (graph.target[i] == v) length = graph.weight[i];
    if (!(length > 0)) return 0.5;
    return (d.distance[v] + length - d.distance[u]) / (2 * length);
  };
  const CellMesh cut = cut_along_cells(cells_mesh, d.owner, crossing, poll);
  lap("cut");
  host.progress(0.95, "output");

  const size_t ns = site_vertex.size();
  std::vector<double> area(ns, 0);
  for (size_t t = 0; t < cut.mesh.triangle_count(); ++t) {
    const auto v = cut.mesh.triangle(t);
    if (cut.region[t] < ns)
      area[cut.region[t]] +=
          triangle_area(cut.mesh.vertex(v[0]), cut.mesh.vertex(v[1]), cut.mesh.vertex(v[2]));
  }
  const delone_mesh out = host.create(cut.mesh);
  OwnedMesh guard(host, out);
  host.progress(0.96, "output");
  host.check(host.services().mesh_set_attribute(out, "_REGION", DELONE_DOMAIN_FACE, DELONE_SCALAR_UINT32, 1,
                                                cut.region.data(), cut.region.size()),
             "writing _REGION");
  host.progress(0.965, "output");
  std::vector<float> colours(4 * cut.region.size());
  for (size_t t = 0; t < cut.region.size(); ++t) {
    const auto c = region_colour(cut.region[t]);
    for (int k = 0; k < 3; ++k)
      colours[4 * t + k] = float(c[k]) / 255.0f;
    colours[4 * t + 3] = 1.0f;
  }
  host.set_attribute(out, "COLOR_0", DELONE_DOMAIN_FACE, 4, colours);
  host.progress(0.97, "output");

  nlohmann::json sites = nlohmann::json::array();
  for (size_t s = 0; s < ns; ++s) {
    const Vec3 x = surface.vertex(site_vertex[s]);
    sites.push_back(
        {{"position", {x[0], x[1], x[2]}}, {"area", area[s]}, {"pieces", pieces.pieces_of_site[s]}});
  }
  nlohmann::json orphans_now = nlohmann::json::array();
  for (size_t s = 0; s < ns; ++s)
    if (pieces.pieces_of_site[s] > 1)
      orphans_now.push_back({{"site", s}, {"pieces", pieces.pieces_of_site[s]}});
  nlohmann::json report = {
      {"metric", metric},
      {"cells", ns},
      {"sites_asked", asked_sites},
      {"sites", sites},
      {"orphan_cells", orphans_left},
      {"orphans", orphans_now},
      {"orphans_found", {{"cells", orphan_cells_before}, {"list", orphans_found}}},
      {"repair",
       {{"asked", repair},
        {"rounds", rounds},
        {"sites_added", added},
        {"orphans_left", orphans_left},
        {"stuck", stuck}}},
      {"boundary_refinement", geodesic ? 0 : refinement},
      {"unresolved_vertices_settled", settled},
      {"surface",
       {{"vertices", nv},
        {"triangles", surface.triangle_count()},
        {"refined", geodesic},
        {"input_vertices", fine.input_vertices}}},
      {"output", {{"vertices", cut.mesh.vertex_count()}, {"triangles", cut.mesh.triangle_count()}}},
  };
  if (metric == "seg") report["seg"] = seg.report;
  if (metric != "euclidean" && metric != "seg") report["max_anisotropy"] = anisotropy;
  host.report({{"voronoi", report}});
  check_guarantee(host, params, !repair || orphans_left == 0,
                  "voronoi.diagram: " + std::to_string(orphans_left) + " cells are still orphans after " +
                      std::to_string(rounds) + " repair rounds; " +
                      (stuck ? "their pieces have no surface vertex left for a site: a finer input"
                             : "raise repair_rounds"));
  *output = guard.release();
  host.progress(1, "done");
}

delone_status run(delone_context* ctx, const char* params, const delone_mesh* inputs, size_t input_count,
                  delone_mesh* output) {
  return run_operation(services, ctx, params, [&](const Host& host, const nlohmann::json& p) {
    run_diagram(host, p, inputs, input_count, output);
  });
}

const std::string kFullSchema =
    with_input_repair_parameters(with_seg_parameters(diagram_schema().dump()).c_str());

} // namespace

const delone_operation_desc diagram_operation = {
    sizeof(delone_operation_desc),
    "voronoi.diagram",
    "Voronoi diagram",
    "A Voronoi diagram on a surface: sites given (vertex ids, or a point set as a second input) or sampled; "
    "metrics: geodesic euclidean, curvature, isophotic and riemannian (Dijkstra on a fine sampling), "
    "Labelle-Shewchuk (a tensor per site) and SEG (the Euclidean diagram of the sites lifted into R^m by "
    "an embedding, cut by the embedded surface; paper 002). The output is the input cut along the cell "
    "boundaries with each triangle's cell as the face attribute _REGION (and COLOR_0 for display); the "
    "report lists the cells, their areas and the orphans (cells in more than one piece), and with "
    "repair_orphans the sites added until none remain.",
    kFullSchema.c_str(),
    DELONE_OP_CONCURRENT | DELONE_OP_PRODUCES_MESH | DELONE_OP_NEEDS_TRIANGLES,
    1,
    2,
    run};

} // namespace delone::voronoi
