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

// What the stages share: the parameters, the surface the cells live on and its metric, and
// the last progress report, which long loops repeat as their cancellation poll.
struct DiagramRun {
  const Host& host;
  const nlohmann::json& params;
  DiagramParameters p;
  std::string metric;
  bool geodesic = true;
  double anisotropy = 2;
  RepairedMesh prepared;
  FineSurface fine; // for geodesic metrics the fine sampling, else the input itself
  std::vector<CurvatureFrame> frames;
  SegSetup seg;
  MetricGraph graph;
  std::vector<MetricTensor> tensors;
  // The closed-form metrics: the surface's area, how long its edges are in the data (the
  // embedding, or the position) per model unit on average, and the tensors' largest stretch.
  double surface_area = 0, data_per_model = 0, stretch = 1;
  double last_fraction = 0.5;
  const char* last_stage = "cells";
  ProgressFn poll;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();

  DiagramRun(const DiagramRun&) = delete; // poll points at this
  DiagramRun(const Host& h, const nlohmann::json& values) : host(h), params(values) {
    poll = [this](double) { host.progress(last_fraction, last_stage); };
  }
  const SurfaceMesh& surface() const { return fine.mesh; }
  void progress(double fraction, const char* stage) {
    last_fraction = fraction, last_stage = stage;
    host.progress(fraction, stage);
  }
  void lap(const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    host.stage_time(stage, std::chrono::duration<double>(now - t0).count());
    t0 = now;
  }
};

// The cells as labelled: on the surface, refined at the boundaries for closed-form metrics,
// with the per-vertex data the distances are measured in (k values per vertex).
struct Cells {
  SurfaceMesh mesh;
  std::vector<double> data;
  size_t k = 3;
  size_t settled = 0; // unresolved vertices settled by the last labelling
};

// The sites asked for as positions (snapped to the surface's vertices once it is built):
// vertex ids of the input, or the points of a second input; empty when they are to be sampled.
std::vector<double> requested_site_points(const Host& host, const DiagramParameters& p,
                                          const delone_mesh* inputs, size_t input_count) {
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
  return site_points;
}

// The surface the cells are computed on: for geodesic metrics the fine sampling (distances by
// Dijkstra over its edges), else the input itself (closed-form distances at its vertices,
// boundaries placed exactly on its edges).
void build_surface(DiagramRun& r, size_t wanted) {
  const DiagramParameters& p = r.p;
  const SurfaceMesh& input = r.prepared.mesh;
  r.host.progress(0, "sampling");
  if (r.geodesic) {
    FineSurfaceOptions fo;
    fo.metric = r.metric == "euclidean"   ? MetricKind::Euclidean
                : r.metric == "isophotic" ? MetricKind::Isophotic
                                          : MetricKind::Curvature;
    fo.vertices = wanted;
    fo.delta = p.delta;
    fo.isophotic_scale = p.isophotic_scale;
    fo.max_anisotropy = r.anisotropy;
    fo.resolution = p.resolution;
    fo.max_samples = p.max_samples;
    fo.preserve_boundary = false; // cells cross creases and meet boundaries as distances say
    fo.feature_angle = 0;
    fo.curvature_neighbors = p.curvature_neighbors;
    double eps = 0;
    r.fine = mesh_fine_surface(
        input, fo, [&](const char* stage, double f) { r.host.progress(0.3 * f, stage); }, &eps);
    if (r.fine.refinement.limited)
      r.host.log(DELONE_LOG_WARNING,
                 "voronoi.diagram: the fine sampling reached max_samples; cells are coarser "
                 "than resolution asks");
  } else {
    r.fine.mesh = input;
    r.fine.input_vertices = input.vertex_count();
    if (r.metric == "labelle_shewchuk") {
      CurvatureOptions co;
      co.neighbors = p.curvature_neighbors;
      r.frames = estimate_curvature(input, unsplit_vertex_normals(input, NormalWeighting::Angle), co,
                                    [&](double f) { r.host.progress(0.3 * f, "curvature"); });
    }
  }
  r.lap("sampling");
}

// Sites on the surface's vertices: the nearest to the points asked for, or sampled (uniformly,
// or by farthest points in arc length); two on one vertex are merged, with a warning.
std::vector<uint32_t> place_sites(DiagramRun& r, const std::vector<double>& site_points, size_t wanted) {
  const SurfaceMesh& surface = r.surface();
  const size_t nv = surface.vertex_count();
  r.host.progress(0.3, "sites");
  std::vector<uint32_t> site_vertex;
  if (!site_points.empty()) {
    site_vertex = nearest_vertices(surface, site_points);
  } else if (r.p.sampling == "uniform") {
    const std::vector<double> random = sample_surface(surface, wanted, r.p.seed);
    site_vertex =
        nearest_vertices(surface, std::vector<double>(random.end() - 3 * long(wanted), random.end()));
  } else {
    const MetricGraph arc = build_metric_graph(surface, identity_tensors(nv), {});
    FarthestPointSampler fps(arc);
    std::mt19937_64 rng(r.p.seed);
    fps.insert(uint32_t(rng() % nv));
    while (fps.sites().size() < std::min(wanted, nv)) {
      r.host.progress(0.3 + 0.2 * double(fps.sites().size()) / double(wanted), "sites");
      fps.insert(fps.farthest());
    }
    site_vertex = fps.sites();
  }
  std::set<uint32_t> seen;
  std::vector<uint32_t> unique;
  for (uint32_t v : site_vertex)
    if (seen.insert(v).second) unique.push_back(v);
  if (unique.size() < site_vertex.size())
    r.host.log(DELONE_LOG_WARNING, "voronoi.diagram: " + std::to_string(site_vertex.size() - unique.size()) +
                                       " sites fell on the same surface vertex as another and were merged");
  r.lap("sites");
  return unique;
}

// The metric's distances: the fine sampling's graph, the SEG embedding, or a tensor per
// vertex; and for the closed-form metrics the scales the boundary refinement works in.
void build_metric(DiagramRun& r, delone_mesh input) {
  const SurfaceMesh& surface = r.surface();
  const size_t nv = surface.vertex_count();
  if (r.geodesic) {
    r.graph = build_metric_graph(surface, r.fine.metric, {});
    return;
  }
  if (r.metric == "seg") {
    r.seg = seg_setup(r.host, input, r.prepared, r.params, "voronoi.diagram");
  } else {
    MetricOptions mo;
    mo.kind = MetricKind::Curvature;
    mo.delta = r.p.delta / r.prepared.mesh.diagonal();
    mo.max_anisotropy = r.anisotropy;
    r.tensors.resize(nv);
    for (size_t v = 0; v < nv; ++v)
      r.tensors[v] = metric_tensor(r.frames[v], mo);
    for (const MetricTensor& m : r.tensors)
      r.stretch = std::max(r.stretch, std::sqrt(m[0] + m[3] + m[5])); // sqrt(trace) >= sqrt(lambda_max)
  }
  const std::vector<double>& base = r.metric == "seg" ? r.seg.embedding.coordinates : surface.positions;
  const size_t kb = r.metric == "seg" ? r.seg.embedding.dimension : 3;
  for (size_t t = 0; t < surface.triangle_count(); ++t) {
    const auto v = surface.triangle(t);
    r.surface_area += triangle_area(surface.vertex(v[0]), surface.vertex(v[1]), surface.vertex(v[2]));
    for (int j = 0; j < 3; ++j) {
      const uint32_t a = v[size_t(j)], b = v[size_t((j + 1) % 3)];
      double s2 = 0;
      for (size_t c = 0; c < kb; ++c)
        s2 += (base[kb * a + c] - base[kb * b + c]) * (base[kb * a + c] - base[kb * b + c]);
      r.data_per_model += std::sqrt(s2) / std::max(1e-300, norm(sub(surface.vertex(a), surface.vertex(b))));
    }
  }
  r.data_per_model /= double(std::max<size_t>(1, 3 * surface.triangle_count()));
}

// The closed-form metrics' cells: the labels at the surface's vertices, the boundaries refined
// `boundary_refinement` times at edge midpoints, and pieces narrower than the samples settled
// (voronoi_cells.hpp).
Diagram label_closed_form(const DiagramRun& r, const std::vector<uint32_t>& sv, Cells& cells) {
  const SurfaceMesh& surface = r.surface();
  const size_t base_vertices = surface.vertex_count();
  std::vector<CellLabel> labels(base_vertices);
  std::vector<Vec3> positions;
  std::vector<MetricTensor> site_tensors;
  for (uint32_t v : sv) {
    positions.push_back(surface.vertex(v));
    if (!r.tensors.empty()) site_tensors.push_back(r.tensors[v]);
  }
  std::unique_ptr<LiftedSites> lifted;
  std::unique_ptr<TensorSites> tensor_sites;
  CellQuery query;
  const bool seg = r.metric == "seg";
  if (seg) {
    cells.k = r.seg.embedding.dimension;
    cells.data = r.seg.embedding.coordinates;
    lifted = std::make_unique<LiftedSites>(r.seg.embedding, sv);
    query = [&](const double* x) {
      CellLabel l;
      lifted->two_nearest(x, l.site, l.distance, l.second, l.second_distance);
      return l;
    };
  } else {
    cells.k = 3;
    cells.data = surface.positions;
    tensor_sites = std::make_unique<TensorSites>(positions, site_tensors);
    query = [&](const double* x) { return tensor_sites->label({x[0], x[1], x[2]}); };
  }
  const size_t k = cells.k;
  const std::vector<double>& data = cells.data;
  parallel_for_polled(
      base_vertices, 16, r.poll, 0,
      [&](const tbb::blocked_range<size_t>& range) {
        for (size_t v = range.begin(); v != range.end(); ++v)
          labels[v] = query(data.data() + k * v);
      },
      2048);
  // Boundaries are resolved to a sixteenth of the cells' spacing, sqrt(area / sites) in the
  // data's units: finer inputs are not refined further.
  const double spacing =
      r.data_per_model * std::sqrt(r.surface_area / double(std::max<size_t>(1, sv.size())));
  refine_cell_boundaries(cells.mesh, cells.data, k, labels, query, r.p.boundary_refinement, spacing / 16,
                         r.poll);
  // An edge's length in the units of the distances: the embedded length for seg (distances to
  // a lifted site change no faster along it); for labelle_shewchuk its length stretched by
  // both tensors at play at its first end (the margin d_second - d_site changes by at most
  // that), sqrt(trace) bounding each tensor's largest stretch.
  auto stretch_of = [&](uint32_t site) {
    if (site >= site_tensors.size()) return r.stretch;
    const MetricTensor& m = site_tensors[site];
    return std::sqrt(m[0] + m[3] + m[5]);
  };
  cells.settled = settle_unresolved_pieces(
      cells.mesh, labels, sv,
      [&](uint32_t a, uint32_t b) {
        double s2 = 0;
        for (size_t c = 0; c < k; ++c)
          s2 += (data[k * a + c] - data[k * b + c]) * (data[k * a + c] - data[k * b + c]);
        if (seg) return std::sqrt(s2);
        return 0.5 * (stretch_of(labels[a].site) + stretch_of(labels[a].second)) * std::sqrt(s2);
      },
      r.poll);
  Diagram d;
  d.owner.resize(labels.size());
  d.distance.resize(labels.size());
  for (size_t v = 0; v < labels.size(); ++v)
    d.owner[v] = labels[v].site, d.distance[v] = labels[v].distance;
  return d;
}

// One diagram: for geodesic metrics the cells of a multi-source Dijkstra on the fine sampling
// (connected by construction: a vertex's path to its site stays in its cell), else the
// closed-form labelling.
Diagram compute_cells(const DiagramRun& r, const std::vector<uint32_t>& sv, Cells& cells) {
  cells.mesh = r.surface();
  if (!r.geodesic) return label_closed_form(r, sv, cells);
  FarthestPointSampler fps(r.graph);
  fps.reset(sv);
  return {fps.owner(), fps.distance()};
}

struct OrphanRepair {
  size_t rounds = 0, added = 0;
  bool stuck = false; // no vertex of the surface was left to put a site on near the orphans
};

// Paper 002 section 5: a site added where each orphan lies: at the piece's surface vertex
// farthest from its site, or where the piece holds none (it lies between the surface's
// vertices, on boundary midpoints), at the nearest surface vertex to its farthest point that
// is not a site yet. Returns how many were added.
size_t add_orphan_sites(const DiagramRun& r, const Cells& cells, const Diagram& d, const CellPieces& pieces,
                        const PointIndex& surface_index, std::vector<uint32_t>& site_vertex) {
  std::set<uint32_t> existing(site_vertex.begin(), site_vertex.end());
  std::vector<uint32_t> best(pieces.piece_site.size(), UINT32_MAX);
  for (uint32_t v = 0; v < r.surface().vertex_count(); ++v) {
    const uint32_t q = pieces.piece[v];
    if (q == UINT32_MAX || existing.count(v)) continue;
    if (best[q] == UINT32_MAX || d.distance[v] > d.distance[best[q]]) best[q] = v;
  }
  size_t added = 0;
  for (size_t i = 0; i < pieces.orphan_pieces.size(); ++i) {
    uint32_t v = best[pieces.orphan_pieces[i]];
    if (v == UINT32_MAX) {
      const uint32_t far = pieces.orphan_vertices[i];
      std::array<uint32_t, 16> idx{};
      std::array<double, 16> d2{};
      const size_t found =
          surface_index.knn(cells.mesh.positions.data() + 3 * size_t(far), 16, idx.data(), d2.data());
      for (size_t j = 0; j < found && v == UINT32_MAX; ++j)
        if (!existing.count(idx[j])) v = idx[j];
    }
    if (v != UINT32_MAX && existing.insert(v).second) site_vertex.push_back(v), ++added;
  }
  return added;
}

OrphanRepair repair_orphans(DiagramRun& r, std::vector<uint32_t>& site_vertex, Diagram& d, CellPieces& pieces,
                            Cells& cells) {
  OrphanRepair o;
  const PointIndex surface_index(r.surface().positions);
  const size_t max_rounds = r.p.repair_rounds;
  while (!pieces.orphan_pieces.empty() && o.rounds < max_rounds) {
    r.progress(0.6 + 0.2 * double(o.rounds) / double(max_rounds), "orphans");
    ++o.rounds;
    const size_t added = add_orphan_sites(r, cells, d, pieces, surface_index, site_vertex);
    if (added == 0) {
      o.stuck = true;
      break;
    }
    o.added += added;
    d = compute_cells(r, site_vertex, cells);
    pieces = cell_pieces(cells.mesh, d.owner, site_vertex, d.distance, r.poll);
  }
  r.lap("orphans");
  return o;
}

// Where the cell boundary crosses the edge u-v, as the fraction of the way from u.
double boundary_crossing(const DiagramRun& r, const Cells& cells, const Diagram& d,
                         const std::vector<uint32_t>& site_vertex, uint32_t u, uint32_t v) {
  const uint32_t a = d.owner[u], b = d.owner[v];
  if (r.metric == "seg") {
    // Along the embedded edge x(t) = (1 - t) x(u) + t x(v), |x - A|^2 - |x - B|^2 is linear in t.
    const Embedding& e = r.seg.embedding; // sites are vertices of the surface: their lift is e's
    auto h = [&](uint32_t w) {
      double s = 0;
      for (size_t c = 0; c < cells.k; ++c) {
        const double x = cells.data[cells.k * w + c], pa = e.point(site_vertex[a])[c],
                     pb = e.point(site_vertex[b])[c];
        s += (x - pa) * (x - pa) - (x - pb) * (x - pb);
      }
      return s;
    };
    const double hu = h(u), hv = h(v);
    return hu == hv ? 0.5 : hu / (hu - hv);
  }
  if (r.metric == "labelle_shewchuk") {
    auto q = [&](uint32_t w, uint32_t s) {
      const Vec3 e = sub(cells.mesh.vertex(w), r.surface().vertex(site_vertex[s]));
      const MetricTensor& m = r.tensors[site_vertex[s]];
      return m[0] * e[0] * e[0] + m[3] * e[1] * e[1] + m[5] * e[2] * e[2] +
             2 * (m[1] * e[0] * e[1] + m[2] * e[0] * e[2] + m[4] * e[1] * e[2]);
    };
    const double hu = std::sqrt(q(u, a)) - std::sqrt(q(u, b)), hv = std::sqrt(q(v, a)) - std::sqrt(q(v, b));
    return hu == hv ? 0.5 : hu / (hu - hv);
  }
  // Geodesic: each end's distance to the other cell's site is at most its own neighbour's plus
  // the edge; the boundary is where those bounds meet.
  const MetricGraph& graph = r.graph;
  double length = 0;
  for (uint32_t i = graph.offset[u]; i < graph.offset[u + 1]; ++i)
    if (graph.target[i] == v) length = graph.weight[i];
  if (!(length > 0)) return 0.5;
  return (d.distance[v] + length - d.distance[u]) / (2 * length);
}

// The cut mesh as the output, each triangle's cell as _REGION and a colour per cell.
delone_mesh write_cells(const Host& host, const CellMesh& cut, OwnedMesh& guard) {
  const delone_mesh out = host.create(cut.mesh);
  guard.reset(out);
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
  return out;
}

nlohmann::json orphan_list(const CellPieces& pieces) {
  nlohmann::json orphans = nlohmann::json::array();
  for (size_t s = 0; s < pieces.pieces_of_site.size(); ++s)
    if (pieces.pieces_of_site[s] > 1) orphans.push_back({{"site", s}, {"pieces", pieces.pieces_of_site[s]}});
  return orphans;
}

// What the report says of the cells: each site's position, area and pieces.
nlohmann::json site_list(const DiagramRun& r, const CellMesh& cut, const CellPieces& pieces,
                         const std::vector<uint32_t>& site_vertex) {
  const size_t ns = site_vertex.size();
  std::vector<double> area(ns, 0);
  for (size_t t = 0; t < cut.mesh.triangle_count(); ++t) {
    const auto v = cut.mesh.triangle(t);
    if (cut.region[t] < ns)
      area[cut.region[t]] +=
          triangle_area(cut.mesh.vertex(v[0]), cut.mesh.vertex(v[1]), cut.mesh.vertex(v[2]));
  }
  nlohmann::json sites = nlohmann::json::array();
  for (size_t s = 0; s < ns; ++s) {
    const Vec3 x = r.surface().vertex(site_vertex[s]);
    sites.push_back(
        {{"position", {x[0], x[1], x[2]}}, {"area", area[s]}, {"pieces", pieces.pieces_of_site[s]}});
  }
  return sites;
}

void run_diagram(const Host& host, const nlohmann::json& params, const delone_mesh* inputs,
                 size_t input_count, delone_mesh* output) {
  DiagramRun r(host, params);
  r.p = read_diagram_parameters(params);
  r.metric = r.p.metric;
  r.geodesic = r.metric != "seg" && r.metric != "labelle_shewchuk";
  r.prepared = prepare_surface(host, inputs[0], params, "voronoi.diagram");
  r.anisotropy = r.p.max_anisotropy > 0                                         ? r.p.max_anisotropy
                 : (r.metric == "riemannian" || r.metric == "labelle_shewchuk") ? 10
                                                                                : 2;
  const std::vector<double> site_points = requested_site_points(host, r.p, inputs, input_count);
  const size_t wanted = site_points.empty() ? size_t(r.p.site_count) : site_points.size() / 3;
  build_surface(r, wanted);
  std::vector<uint32_t> site_vertex = place_sites(r, site_points, wanted);
  const size_t asked_sites = site_vertex.size();
  build_metric(r, inputs[0]);

  host.progress(0.5, "cells");
  Cells cells;
  Diagram d = compute_cells(r, site_vertex, cells);
  host.progress(0.5, "cells");
  CellPieces pieces = cell_pieces(cells.mesh, d.owner, site_vertex, d.distance, r.poll);
  r.lap("cells");
  const nlohmann::json orphans_found = orphan_list(pieces);
  const size_t orphan_cells_before = pieces.orphan_cells();
  const bool repair = r.p.repair_orphans;
  const OrphanRepair o = repair ? repair_orphans(r, site_vertex, d, pieces, cells) : OrphanRepair{};
  const size_t orphans_left = pieces.orphan_cells();

  // The surface cut along the cell boundaries.
  r.progress(0.85, "cut");
  const CellMesh cut = cut_along_cells(
      cells.mesh, d.owner,
      [&](uint32_t u, uint32_t v) { return boundary_crossing(r, cells, d, site_vertex, u, v); }, r.poll);
  r.lap("cut");
  host.progress(0.95, "output");
  OwnedMesh guard(host);
  write_cells(host, cut, guard);

  const SurfaceMesh& surface = r.surface();
  nlohmann::json report = {
      {"metric", r.metric},
      {"cells", site_vertex.size()},
      {"sites_asked", asked_sites},
      {"sites", site_list(r, cut, pieces, site_vertex)},
      {"orphan_cells", orphans_left},
      {"orphans", orphan_list(pieces)},
      {"orphans_found", {{"cells", orphan_cells_before}, {"list", orphans_found}}},
      {"repair",
       {{"asked", repair},
        {"rounds", o.rounds},
        {"sites_added", o.added},
        {"orphans_left", orphans_left},
        {"stuck", o.stuck}}},
      {"boundary_refinement", r.geodesic ? 0 : r.p.boundary_refinement},
      {"unresolved_vertices_settled", cells.settled},
      {"surface",
       {{"vertices", surface.vertex_count()},
        {"triangles", surface.triangle_count()},
        {"refined", r.geodesic},
        {"input_vertices", r.fine.input_vertices}}},
      {"output", {{"vertices", cut.mesh.vertex_count()}, {"triangles", cut.mesh.triangle_count()}}},
  };
  if (r.metric == "seg") report["seg"] = r.seg.report;
  if (r.metric != "euclidean" && r.metric != "seg") report["max_anisotropy"] = r.anisotropy;
  host.report({{"voronoi", report}});
  check_guarantee(host, params, !repair || orphans_left == 0,
                  "voronoi.diagram: " + std::to_string(orphans_left) + " cells are still orphans after " +
                      std::to_string(o.rounds) + " repair rounds; " +
                      (o.stuck ? "their pieces have no surface vertex left for a site: a finer input"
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
