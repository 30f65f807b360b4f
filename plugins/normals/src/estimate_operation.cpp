// normals.estimate: unoriented normals by PCA, jets, Voronoi poles or robust PCA (point sets
// and mesh vertices) or from the faces (meshes), then a consistent orientation.
#include "estimate_parameters.hpp"
#include "operations.hpp"

#include <delone_common/input_repair.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/normal_estimation.hpp>
#include <delone_common/normal_orientation.hpp>
#include <delone_common/normal_scale.hpp>
#include <delone_common/plugin_host.hpp>
#include <delone_common/vertex_normals.hpp>
#include <delone_common/voronoi_covariance.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace delone::normals {
namespace {

std::vector<float> to_float(const std::vector<double>& v) {
  return std::vector<float>(v.begin(), v.end());
}

// Mean and 90th percentile of the unoriented angle (degrees) between estimate and reference,
// and the fraction of points whose normals point the same way.
nlohmann::json compare(const std::vector<double>& est, const std::vector<float>& ref) {
  const size_t n = est.size() / 3;
  std::vector<double> angles;
  angles.reserve(n);
  size_t same = 0, counted = 0;
  for (size_t i = 0; i < n; ++i) {
    const double* a = &est[3 * i];
    const float* b = &ref[3 * i];
    const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double lb = std::sqrt(double(b[0]) * b[0] + double(b[1]) * b[1] + double(b[2]) * b[2]);
    if (!(la > 0) || !(lb > 0)) continue;
    const double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb);
    angles.push_back(std::acos(std::min(1.0, std::abs(c))) * 180.0 / M_PI);
    same += c > 0;
    ++counted;
  }
  if (angles.empty()) return {{"compared", 0}};
  const double mean = std::accumulate(angles.begin(), angles.end(), 0.0) / double(angles.size());
  std::nth_element(angles.begin(), angles.begin() + size_t(0.9 * double(angles.size() - 1)), angles.end());
  return {{"compared", counted},
          {"mean_error_degrees", mean},
          {"p90_error_degrees", angles[size_t(0.9 * double(angles.size() - 1))]},
          {"oriented_like_reference", double(same) / double(counted)}};
}

// For a closed mesh: flip everything if most normals point inwards (p + e n inside).
bool make_outward(const Host& host, delone_mesh surface, const std::vector<double>& xyz,
                  std::vector<double>& normals, double diagonal) {
  const delone_services& s = host.services();
  delone_oracle* oracle = nullptr;
  host.check(s.oracle_acquire(host.context(), surface, &oracle), "building the surface oracle");
  const size_t n = xyz.size() / 3, step = std::max<size_t>(1, n / 2000);
  std::vector<double> probes;
  for (size_t i = 0; i < n; i += step) {
    if (normals[3 * i] == 0 && normals[3 * i + 1] == 0 && normals[3 * i + 2] == 0) continue;
    for (int k = 0; k < 3; ++k)
      probes.push_back(xyz[3 * i + k] + 1e-4 * diagonal * normals[3 * i + k]);
  }
  std::vector<uint8_t> inside(probes.size() / 3);
  const delone_status st = s.oracle_inside(oracle, probes.data(), inside.size(), inside.data());
  s.oracle_release(oracle);
  host.check(st, "inside test");
  const size_t in = std::count(inside.begin(), inside.end(), 1);
  if (2 * in <= inside.size()) return false;
  for (double& x : normals)
    x = -x;
  return true;
}

// The normals as estimated, on the input or (method faces) on the mesh split at creases.
struct Estimate {
  std::vector<double> normals;
  SurfaceMesh mesh;             // method faces: the mesh split at creases
  std::vector<uint32_t> source; // input vertex of each output vertex
  OrientationSummary summary;
  bool oriented = false;
  std::string orientation; // as asked, "auto" resolved where it is decided
};

// Method faces: the triangles' normals averaged at vertices, split where a crease is sharper
// than the feature angle; oriented by the winding.
void estimate_on_faces(const Host& host, const SurfaceMesh& in, const EstimateParameters& p,
                       const nlohmann::json& params, nlohmann::json& report, Estimate& e) {
  host.progress(0, "faces");
  StageTimer t(host, "estimate");
  const std::string& w = p.weighting;
  VertexNormals vn = vertex_normals(in,
                                    w == "area"      ? NormalWeighting::Area
                                    : w == "uniform" ? NormalWeighting::Uniform
                                                     : NormalWeighting::Angle,
                                    p.feature_angle);
  e.normals = std::move(vn.normals);
  e.mesh = std::move(vn.mesh);
  e.source = std::move(vn.source);
  report["weighting"] = w;
  report["feature_angle"] = params.at("feature_angle"); // as given
  report["split_vertices"] = vn.split_vertices;
  e.oriented = true; // by the winding
  e.summary.components = 0;
}

// The Voronoi covariance measure at radii in average spacings.
void estimate_by_vcm(const Host& host, const SurfaceMesh& in, const EstimateParameters& p,
                     nlohmann::json& report, Estimate& e) {
  StageTimer t(host, "estimate");
  VcmOptions o;
  o.offset_radius = p.vcm_offset;
  o.convolution_radius = p.vcm_convolution;
  o.dtm_neighbours = p.dtm_k;
  o.in_average_spacings = true;
  VcmNormals v = vcm_normals(in.positions, o, [&](double f) { host.progress(0.7 * f, "vcm"); });
  if (!(v.average_spacing > 0))
    throw PluginError(DELONE_ERROR_BAD_INPUT,
                      "method vcm: every point is at the same place (average spacing 0)");
  e.normals = std::move(v.normals);
  report["average_spacing"] = v.average_spacing;
  report["offset_radius"] = v.offset_radius;
  report["convolution_radius"] = v.convolution_radius;
  report["dtm_k"] = p.dtm_k;
  report["failed_cells"] = v.failed_cells;
  if (p.dtm_k > 0) report["empty_cells"] = v.hidden_sites;
}

// Method adaptive: the neighbours each PCA fit uses, from the noise, spacing and curvature
// measured on the points, at most max_k (automatic: 64 up to 250k points, falling as
// 1 / sqrt(n) to 32 at a million, where a 64-point query alone costs 4 s on 2 cores).
NormalScale choose_scale(const std::vector<double>& xyz, const PointIndex& index, const EstimateParameters& p,
                         nlohmann::json& report) {
  const size_t n = xyz.size() / 3;
  NormalScaleOptions o;
  o.max_k = p.max_k > 0 ? p.max_k
                        : size_t(std::clamp(std::round(64 * std::sqrt(250000.0 / double(n))), 32.0, 64.0));
  o.min_k = std::min(o.min_k, o.max_k);
  const NormalScale s = choose_normal_scale(index, xyz, o);
  nlohmann::json a = {
      {"k", s.k}, {"max_k", o.max_k}, {"measured", s.measured}, {"averaging_passes", s.averaging_passes}};
  if (s.measured) {
    a["noise"] = s.noise;
    a["spacing"] = s.spacing;
    a["noise_ratio"] = s.noise_ratio;
    a["curvature_ratio"] =
        std::isfinite(s.curvature_ratio) ? nlohmann::json(s.curvature_ratio) : nlohmann::json();
    a["probes"] = s.probes;
  }
  if (s.measured) a["wanted_k"] = s.wanted_k;
  report["adaptive"] = a;
  return s;
}

// The point methods: a fit over each point's k nearest neighbours (pca, jet, robust) or the
// Voronoi poles, then an orientation over the neighbour graph or towards a viewpoint.
void estimate_on_points(const Host& host, const SurfaceMesh& in, const EstimateParameters& p,
                        const nlohmann::json& params, const std::string& method, nlohmann::json& report,
                        Estimate& e) {
  if (in.vertex_count() < 3)
    throw PluginError(DELONE_ERROR_BAD_INPUT, "normals.estimate needs at least 3 points");
  size_t k = std::min<size_t>(p.k, in.vertex_count() - 1); // neighbours besides the point
  // pca, jet, robust and adaptive fit the k nearest; every method orients over them by the MST.
  const bool fits_neighbours = method != "poles" && method != "vcm";
  const bool by_mst = e.orientation == "mst" || e.orientation == "auto" || e.orientation == "outward";
  NeighborGraph graph;
  NormalScale scale; // method adaptive
  const auto build_graph = [&](const char* stage, double from) {
    StageTimer t(host, stage);
    // The tree goes once the graph is built (on 5M points, 200 MB the fit needs no more).
    const PointIndex index(in.positions);
    if (method == "adaptive") {
      scale = choose_scale(in.positions, index, p, report);
      k = scale.k;
    }
    // A fit over fewer than 17 neighbours still orients over 17 (the MST needs the links).
    const size_t linked = method == "adaptive" ? std::min(std::max<size_t>(k, 17), in.vertex_count() - 1) : k;
    graph = normal_neighbourhoods(index, in.positions, linked,
                                  [&](double f) { host.progress(from + 0.3 * f, stage); });
    if (linked > k) graph.counts.assign(in.vertex_count(), uint32_t(k + 1));
  };
  if (fits_neighbours) {
    build_graph("neighbours", 0);
    if (p.radius > 0) limit_to_radius(graph, p.radius, std::min<size_t>(6, k + 1));
  }
  if (method == "vcm") {
    estimate_by_vcm(host, in, p, report, e);
  } else {
    StageTimer t(host, "estimate");
    auto prog = [&](double f) { host.progress(0.3 + 0.4 * f, method.c_str()); };
    if (method == "pca" || method == "adaptive")
      e.normals = pca_normals(in.positions, graph, prog);
    else if (method == "jet")
      e.normals = jet_normals(in.positions, graph, p.jet_degree, prog);
    else if (method == "poles")
      e.normals = pole_normals(in.positions, prog);
    else
      e.normals = robust_normals(in.positions, graph, p.iterations, prog);
    if (method == "adaptive" && scale.averaging_passes > 0)
      average_normals(e.normals, graph, scale.averaging_passes);
  }
  // The orientation's own graph, when the estimate did not need one.
  if (!fits_neighbours && by_mst) build_graph("orient", 0.7);
  if (method == "adaptive") graph.counts.clear();
  report["k"] = k; // the fit's neighbours, or the orientation graph's for vcm and poles
  if (p.radius > 0) report["radius"] = params.at("radius");
  if (method == "jet") report["jet_degree"] = p.jet_degree;
  if (method == "robust") report["iterations"] = p.iterations;
  e.source.resize(in.vertex_count());
  std::iota(e.source.begin(), e.source.end(), 0u);
  if (e.orientation == "auto") e.orientation = "mst";
  StageTimer t(host, "orient");
  if (e.orientation == "mst" || e.orientation == "outward") {
    e.summary = orient_normals_mst(in.positions, std::move(graph), e.normals, nullptr,
                                   [&](double f) { host.progress(0.7 + 0.3 * f, "orient"); });
    e.oriented = true;
  } else if (e.orientation == "viewpoint") {
    e.summary = orient_towards(in.positions, e.normals, p.viewpoint.data());
    e.oriented = true;
  }
}

// What the report says of the result: the orientation used, the points left without a
// normal or an orientation, and the angles to a reference attribute when one is named.
void describe(const EstimateParameters& p, const Estimate& e, const std::vector<float>& reference,
              nlohmann::json& report) {
  const std::vector<double>& normals = e.normals;
  size_t missing = 0;
  for (size_t i = 0; i < normals.size() / 3; ++i)
    missing += normals[3 * i] == 0 && normals[3 * i + 1] == 0 && normals[3 * i + 2] == 0;
  report["orientation"] = e.oriented ? e.orientation : "none";
  report["not_estimated"] = missing;
  report["unoriented"] = e.oriented ? e.summary.unoriented : normals.size() / 3;
  report["components"] = e.summary.components;
  if (reference.empty()) return;
  std::vector<float> ref(3 * e.source.size());
  for (size_t i = 0; i < e.source.size(); ++i)
    for (int c = 0; c < 3; ++c)
      ref[3 * i + c] = reference[3 * e.source[i] + c];
  report["reference"] = compare(normals, ref);
  report["reference"]["attribute"] = p.reference;
}

delone_status run(delone_context* ctx, const char* params_json, const delone_mesh* inputs, size_t,
                  delone_mesh* output) {
  return run_operation(services, ctx, params_json, [&](Host& host, const nlohmann::json& params) {
    const EstimateParameters p = read_estimate_parameters(params);
    const SurfaceMesh in = host.read(inputs[0]);
    const bool is_mesh = !in.triangles.empty();
    std::string method = p.method;
    if (method == "auto") method = is_mesh ? "faces" : "adaptive";
    if (method == "faces" && !is_mesh)
      throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                        "method 'faces' needs a triangle mesh; the input is a "
                        "point set (use adaptive, pca, jet, poles, robust or vcm)");
    const bool auto_orientation = p.orientation == "auto";
    const std::vector<float> reference =
        host.read_float_attribute(inputs[0], p.reference.c_str(), DELONE_DOMAIN_VERTEX, 3);

    nlohmann::json report = {{"method", method}, {"points", in.vertex_count()}};
    Estimate e;
    e.orientation = p.orientation;
    if (method == "faces")
      estimate_on_faces(host, in, p, params, report, e);
    else
      estimate_on_points(host, in, p, params, method, report, e);

    const SurfaceMesh& result = method == "faces" ? e.mesh : in;
    // Outward: for closed meshes, by the oracle's inside test (the "auto" choice for closed
    // meshes; open ones keep the orientation of their winding).
    const bool closed = is_mesh && compute_topology(in).closed();
    if (e.orientation == "outward" || (auto_orientation && closed)) {
      if (!closed)
        throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                          std::string("orientation 'outward' needs a closed triangle mesh; the input is ") +
                              (is_mesh ? "open" : "a point set") + " (use mst or viewpoint)");
      StageTimer t(host, "orient");
      report["flipped_outward"] = make_outward(host, inputs[0], result.positions, e.normals, in.diagonal());
    }
    if (e.orientation == "viewpoint" && method == "faces")
      e.summary = orient_towards(result.positions, e.normals, p.viewpoint.data());
    if (auto_orientation) e.orientation = closed ? "outward" : (method == "faces" ? "winding" : "mst");
    describe(p, e, reference, report);

    delone_mesh out = host.create(result);
    try {
      host.copy_attributes(inputs[0], out, DELONE_DOMAIN_VERTEX, e.source, "NORMAL");
      host.set_attribute(out, "NORMAL", DELONE_DOMAIN_VERTEX, 3, to_float(e.normals));
    } catch (...) {
      services->mesh_destroy(out);
      throw;
    }
    host.report({{"normals", report}});
    host.progress(1, "done");
    *output = out;
  });
}

} // namespace

const std::string kFullSchema = with_time_limit_parameter(estimate_schema().dump().c_str());

const delone_operation_desc estimate_operation = {
    sizeof(delone_operation_desc),
    "normals.estimate",
    "Estimate normals",
    "Per-point normals of a point set (by default PCA over a neighbourhood chosen from the points' noise, "
    "spacing and curvature; or PCA, osculating jets, Voronoi poles, robust reweighted PCA, the Voronoi "
    "covariance measure) or per-vertex normals of a mesh (angle- or area-weighted faces, split at creases), "
    "oriented consistently by a minimum "
    "spanning tree, towards a viewpoint, or outward of a closed mesh. Writes the NORMAL attribute; with a "
    "reference "
    "normal attribute in the input, reports the angular error and the orientation agreement.",
    kFullSchema.c_str(),
    DELONE_OP_CONCURRENT | DELONE_OP_PRODUCES_MESH,
    1,
    1,
    run};

} // namespace delone::normals
