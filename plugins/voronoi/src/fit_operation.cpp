// voronoi.fit_embedding: an SEG embedding of the unit square fitted to a distance graph
// (paper 002 section 4; plugins/common/embedding_fit.cpp), written onto a triangulated square as
// the vertex attribute _SEG so that hosts fit once and reuse it (voronoi.diagram metric=seg,
// seg_attributes ["_SEG"]).
#include "fit_parameters.hpp"
#include "operations.hpp"

#include <delone_common/edge_table.hpp>
#include <delone_common/embedding_fit.hpp>
#include <delone_common/input_repair.hpp>
#include <delone_common/plugin_host.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace delone::voronoi {
namespace {

DistanceGraph graph_of(const FitParameters& p) {
  nlohmann::json points = p.graph_points, edges = p.graph;
  const std::string file = p.graph_file;
  if (!file.empty()) {
    std::ifstream in(file);
    if (!in)
      throw PluginError(DELONE_ERROR_NOT_FOUND,
                        "voronoi.fit_embedding: cannot open graph_file '" + file + "'");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_object() || !j.contains("points") || !j.contains("edges"))
      throw PluginError(DELONE_ERROR_BAD_INPUT, "voronoi.fit_embedding: graph_file '" + file +
                                                    "' is not a JSON object with \"points\" and \"edges\"");
    points = j.at("points"), edges = j.at("edges");
  }
  DistanceGraph g;
  try {
    for (const auto& q : points)
      g.points.push_back({q.at(0).get<double>(), q.at(1).get<double>()});
    for (const auto& e : edges) {
      const double a = e.at(0).get<double>(), b = e.at(1).get<double>();
      if (a < 0 || b < 0 || a != std::floor(a) || b != std::floor(b))
        throw std::invalid_argument("edge [" + e.dump() + "] needs point indices");
      g.edges.push_back({uint32_t(a), uint32_t(b), e.at(2).get<double>()});
    }
  } catch (const std::exception& ex) {
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT, std::string("voronoi.fit_embedding: ") + ex.what());
  }
  return g;
}

// The target length of each mesh edge (a density attribute times its length), or a graph's
// over the vertex ids.
std::vector<DistanceGraph::Edge> surface_target_lengths(const Host& host, const FitParameters& p,
                                                        const SurfaceMesh& mesh, delone_mesh input) {
  if (mesh.triangle_count() == 0 && p.graph.empty() && p.graph_file.empty())
    throw PluginError(DELONE_ERROR_BAD_INPUT,
                      "voronoi.fit_embedding: the input is a point set; give its graph "
                      "(graph or graph_file over its point indices)");
  if (!p.graph.empty() || !p.graph_file.empty()) return graph_of(p).edges;
  const std::string& density = p.length_attribute;
  if (density.empty())
    throw PluginError(
        DELONE_ERROR_INVALID_ARGUMENT,
        "voronoi.fit_embedding: a surface needs target lengths: length_attribute (a density on the "
        "mesh's edges), or graph / graph_file over its vertex ids");
  const std::vector<float> rho = host.read_float_attribute(input, density.c_str(), DELONE_DOMAIN_VERTEX, 1);
  if (rho.size() != mesh.vertex_count())
    throw PluginError(DELONE_ERROR_BAD_INPUT, "voronoi.fit_embedding: length_attribute '" + density +
                                                  "' is not a float vertex attribute of the input");
  std::vector<DistanceGraph::Edge> edges;
  std::set<uint64_t> seen; // each edge once, in the order the triangles first meet it
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      uint32_t a = mesh.triangles[3 * t + j], b = mesh.triangles[3 * t + (j + 1) % 3];
      if (a > b) std::swap(a, b);
      if (!seen.insert(edge_key(a, b)).second) continue;
      const double l = norm(sub(mesh.vertex(a), mesh.vertex(b))) * 0.5 * (double(rho[a]) + double(rho[b]));
      edges.push_back({a, b, l});
    }
  return edges;
}

// Channels of up to four floats as _SEG, _SEG_1, ...: value(v, i) is coordinate i of vertex v.
template <class Value>
nlohmann::json write_channels(const Host& host, delone_mesh out, size_t vertices, size_t coordinates,
                              const Value& value) {
  nlohmann::json names = nlohmann::json::array();
  for (size_t c = 0; 4 * c < coordinates; ++c) {
    const size_t comps = std::min<size_t>(4, coordinates - 4 * c);
    std::vector<float> values(vertices * comps);
    for (size_t v = 0; v < vertices; ++v)
      for (size_t j = 0; j < comps; ++j)
        values[v * comps + j] = float(value(v, 4 * c + j));
    const std::string name = c == 0 ? "_SEG" : "_SEG_" + std::to_string(c);
    host.set_attribute(out, name.c_str(), DELONE_DOMAIN_VERTEX, uint32_t(comps), values);
    names.push_back(name);
  }
  return names;
}

void warn_polygon_inequality(const Host& host, size_t violations, double worst) {
  if (violations > 0)
    host.log(DELONE_LOG_WARNING,
             "voronoi.fit_embedding: " + std::to_string(violations) +
                 " edges break the polygon inequality (a length longer than a path between "
                 "its ends, up to " +
                 std::to_string(worst) + " times); the fit cannot match them");
}

// On a surface (one input): the mesh's vertices are the points, the edges the mesh's (lengths
// from a density attribute) or a graph's over vertex ids; x(p) = (s p, y(p)).
void fit_on_surface(const Host& host, const FitParameters& p, delone_mesh input, delone_mesh* output) {
  const SurfaceMesh mesh = host.read(input);
  const std::vector<DistanceGraph::Edge> edges = surface_target_lengths(host, p, mesh, input);
  SurfaceFitOptions o;
  o.dimension = p.dimension;
  o.position_scale = p.position_scale;
  o.tikhonov = p.tikhonov;
  o.iterations = p.iterations;
  o.starts = p.starts;
  o.seed = p.seed;
  host.progress(0, "fit");
  o.progress = [&](double f) { host.progress(0.9 * f, "fit"); };
  double worst = 1;
  std::vector<size_t> violations;
  SurfaceEmbeddingFit fit;
  try {
    fit = fit_surface_embedding(mesh.positions, edges, o);
    violations = polygon_inequality_violations(mesh.vertex_count(), edges, &worst);
  } catch (const std::invalid_argument& e) {
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT, std::string("voronoi.fit_embedding: ") + e.what());
  }
  warn_polygon_inequality(host, violations.size(), worst);
  delone_mesh out = nullptr;
  host.check(host.services().mesh_clone(input, &out), "copying the input");
  OwnedMesh guard(host, out);
  const size_t k = o.dimension - 3, nv = mesh.vertex_count();
  const nlohmann::json names =
      write_channels(host, out, nv, k, [&](size_t v, size_t i) { return fit.fields[v * k + i]; });
  host.report({{"fit",
                {{"domain", "surface"},
                 {"relative_error", fit.relative_error},
                 {"initial_error", fit.initial_error},
                 {"iterations", fit.iterations},
                 {"start", fit.start},
                 {"start_errors", fit.start_errors},
                 {"dimension", fit.dimension},
                 {"position_scale", fit.position_scale},
                 {"vertices", nv},
                 {"edges", edges.size()},
                 {"attributes", names},
                 {"polygon_inequality", {{"violations", violations.size()}, {"worst_ratio", worst}}}}}});
  *output = guard.release();
  host.progress(1, "done");
}

// The unit square at `n` x `n` cells through the fitted map: the linear coordinates as its
// positions, the spline coordinates per vertex into `spline`.
SurfaceMesh mapped_square(const EmbeddingFit& fit, size_t n, std::vector<std::vector<double>>& spline) {
  SurfaceMesh square;
  for (size_t i = 0; i <= n; ++i)
    for (size_t j = 0; j <= n; ++j) {
      const std::vector<double> x = fit.evaluate(double(i) / double(n), double(j) / double(n));
      square.positions.insert(square.positions.end(), {x[0], x[1], 0.0});
      spline.emplace_back(x.begin() + 2, x.end());
    }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      const uint32_t a = uint32_t(i * (n + 1) + j), b = uint32_t(a + n + 1);
      square.triangles.insert(square.triangles.end(), {a, b, b + 1, a, b + 1, a + 1});
    }
  return square;
}

// Each edge's target and fitted lengths (for graphs of up to 2000 edges).
nlohmann::json fitted_lengths(const DistanceGraph& g, const EmbeddingFit& fit) {
  nlohmann::json edges = nlohmann::json::array();
  if (g.edges.size() > 2000) return edges;
  for (const auto& e : g.edges) {
    const std::vector<double> xa = fit.evaluate(g.points[e.a][0], g.points[e.a][1]);
    const std::vector<double> xb = fit.evaluate(g.points[e.b][0], g.points[e.b][1]);
    double s = 0;
    for (size_t k = 0; k < xa.size(); ++k)
      s += (xa[k] - xb[k]) * (xa[k] - xb[k]);
    edges.push_back({e.a, e.b, e.length, std::sqrt(s)});
  }
  return edges;
}

// On the plane (no input): a graph over points of the unit square, fitted by a spline map;
// the output is the square through it, with the spline coordinates as _SEG (and _SEG_1, ...
// past four).
void fit_on_plane(const Host& host, const FitParameters& p, delone_mesh* output) {
  const DistanceGraph g = graph_of(p);
  EmbeddingFitOptions o = p; // the square fit's options are the parameters' own
  host.progress(0, "polygon inequality");
  o.progress = [&](double f) { host.progress(0.1 + 0.7 * f, "fit"); };
  EmbeddingFit fit;
  double worst = 1;
  std::vector<size_t> violations;
  try {
    check_graph(g);
    violations = polygon_inequality_violations(g, &worst);
    host.progress(0.1, "fit");
    fit = fit_embedding(g, o);
  } catch (const std::invalid_argument& e) {
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT, std::string("voronoi.fit_embedding: ") + e.what());
  }
  warn_polygon_inequality(host, violations.size(), worst);
  host.progress(0.8, "square");
  std::vector<std::vector<double>> spline;
  const delone_mesh out = host.create(mapped_square(fit, p.resolution, spline));
  OwnedMesh guard(host, out);
  const nlohmann::json names = write_channels(host, out, spline.size(), o.dimension - 2,
                                              [&](size_t v, size_t i) { return spline[v][i]; });
  host.report({{"fit",
                {{"domain", "plane"},
                 {"relative_error", fit.relative_error},
                 {"iterations", fit.iterations},
                 {"start", fit.start},
                 {"start_errors", fit.start_errors},
                 {"dimension", fit.dimension},
                 {"control", fit.control},
                 {"c1", fit.c1},
                 {"c2", fit.c2},
                 {"points", g.points.size()},
                 {"edges", g.edges.size()},
                 {"attributes", names},
                 {"lengths", fitted_lengths(g, fit)},
                 {"polygon_inequality", {{"violations", violations.size()}, {"worst_ratio", worst}}}}}});
  *output = guard.release();
  host.progress(1, "done");
}

delone_status run(delone_context* ctx, const char* params, const delone_mesh* inputs, size_t input_count,
                  delone_mesh* output) {
  return run_operation(services, ctx, params, [&](const Host& host, const nlohmann::json& params) {
    const FitParameters p = read_fit_parameters(params);
    if (input_count > 0)
      fit_on_surface(host, p, inputs[0], output);
    else
      fit_on_plane(host, p, output);
  });
}

const std::string kFullSchema = with_time_limit_parameter(fit_schema().dump().c_str());

} // namespace

const delone_operation_desc fit_embedding_operation = {
    sizeof(delone_operation_desc),
    "voronoi.fit_embedding",
    "Fit an SEG embedding",
    "Fits an embedding x(u, v) = (c1 u, c2 v, x3, ..., xm) of the unit square, its last m - 2 coordinates "
    "cubic B-splines, to a distance graph (points in [0, 1]^2, edges with target lengths) by Gauss-Newton "
    "with Tikhonov regularisation from several random starts (paper 002 section 4). Writes the square, "
    "triangulated, with the spline coordinates as the vertex attribute _SEG (then _SEG_1, ... beyond four): "
    "voronoi.diagram with metric seg and seg_attributes [\"_SEG\"] draws its SEG Voronoi diagram. Reports "
    "the relative error sum |L - L_fit| / sum L, the iterations, each edge's lengths and where the graph "
    "breaks the generalised polygon inequality. With a surface as input: x(p) = (s p, y(p)), the fields y "
    "per vertex fitted to the mesh's edges (lengths from a density attribute) or to a graph over its vertex "
    "ids, written onto the input as _SEG.",
    kFullSchema.c_str(),
    DELONE_OP_CONCURRENT | DELONE_OP_PRODUCES_MESH,
    0,
    1,
    run};

} // namespace delone::voronoi
