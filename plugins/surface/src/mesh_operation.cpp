// surface.mesh: restricted Delaunay refinement of a closed mesh (Embree oracle), an implicit
// surface (named or a user expression), a 3D image or a point set (bipolar oracle), with the
// guarantees measured in the report.
#include "domains.hpp"
#include "mesh_parameters.hpp"

#include <delone_common/attribute_transfer.hpp>
#include <delone_common/feature_curves.hpp>
#include <delone_common/hausdorff_distance.hpp>
#include <delone_common/input_repair.hpp>
#include <delone_common/mesh_invariants.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/normal_estimation.hpp>
#include <delone_common/normal_orientation.hpp>
#include <delone_common/surface_sampling.hpp>
#include <delone_common/triangle_quality.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>

namespace delone::surface {
namespace {

// The distance to the measure at a spread of the points, its median: the scale of the
// sampling (and noise) that an offset must exceed to be closed.
double median_distance_to_measure(const std::vector<double>& xyz, size_t k) {
  const ImplicitFunction d = distance_to_measure_implicit(xyz, k, 0);
  const size_t n = xyz.size() / 3, stride = std::max<size_t>(1, n / 2000);
  std::vector<double> values;
  for (size_t i = 0; i < n; i += stride)
    values.push_back(d.f({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}));
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The input's vertices as a point set, with oriented normals: its NORMAL attribute, or
// robust PCA normals oriented along a spanning tree (normals.estimate's defaults).
std::vector<double> oriented_normals(Host& host, delone_mesh input, const std::vector<double>& xyz,
                                     nlohmann::json& report) {
  const size_t n = xyz.size() / 3;
  const std::vector<float> given = host.read_float_attribute(input, "NORMAL", DELONE_DOMAIN_VERTEX, 3);
  if (given.size() == xyz.size()) {
    report["normals"] = "input";
    std::vector<double> out(given.begin(), given.end());
    for (size_t i = 0; i < n; ++i) {
      const double l = std::sqrt(out[3 * i] * out[3 * i] + out[3 * i + 1] * out[3 * i + 1] +
                                 out[3 * i + 2] * out[3 * i + 2]);
      for (int k = 0; k < 3; ++k)
        out[3 * i + k] = l > 0 ? out[3 * i + k] / l : 0;
    }
    return out;
  }
  StageTimer t(host, "normals");
  host.progress(0.02, "normals");
  const PointIndex index(xyz);
  const NeighborGraph graph = knn_graph(index, xyz, std::min<size_t>(18, n));
  std::vector<double> normals = robust_normals(xyz, graph, 3);
  const OrientationSummary s = orient_normals_mst(xyz, graph, normals);
  report["normals"] = {{"estimated", "robust, k 18, mst"}, {"unoriented", s.unoriented}};
  return normals;
}

// Points on a line or in a plane bound no solid: refused before any refinement, which would
// only grow an open sheet until its limits.
void refuse_flat_point_set(const std::vector<double>& xyz, double diagonal) {
  const size_t n = xyz.size() / 3;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i)
    mean += Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  mean /= double(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) - mean;
    cov += d * d.transpose();
  }
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov / double(n)).eigenvalues();
  const double thin = std::sqrt(std::max(0.0, spread[0])), second = std::sqrt(std::max(0.0, spread[1]));
  if (second <= 1e-9 * diagonal)
    throw PluginError(DELONE_ERROR_BAD_INPUT, "surface.mesh with domain 'points': the " + std::to_string(n) +
                                                  " input points lie on a line; they bound no surface");
  if (thin <= 1e-9 * diagonal)
    throw PluginError(DELONE_ERROR_BAD_INPUT,
                      "surface.mesh with domain 'points': the " + std::to_string(n) +
                          " input points lie in a plane; they bound no closed surface");
}

// What refinement meshes, and what the bounds are relative to: a mesh domain's input (read
// once, repaired) with its oracle, or an implicit function (named, an expression, an image, a
// point set's).
struct Domain {
  explicit Domain(const Host& host) : repaired_input(host) {}
  std::optional<ImplicitFunction> implicit; // for the report's distance to the surface
  double scale = 1;                         // what size and distance are relative to
  double level_cap = std::numeric_limits<double>::infinity();
  std::function<double(const Vec3&)> size_field;
  SurfaceMesh input;
  RepairedMesh prepared;
  OwnedMesh repaired_input;
  delone_mesh reference = nullptr; // the mesh domain's surface (the input, or its repair)
  // Last, so it goes first: it may hold the oracle of repaired_input and point into the rest.
  std::unique_ptr<SurfaceDomain> surface;
};

// The size_expression field; sizes at or below zero (or NaN) would stall the refinement, so
// the smallest positive ball the oracle resolves stands in.
std::function<double(const Vec3&)> size_field_of(const std::string& expression) {
  if (expression.empty()) return {};
  return [f = expression_implicit(expression, {0, 0, 0}, 1, "size_expression").f](const Vec3& x) {
    const double s = f(x);
    return s > 0 ? s : std::numeric_limits<double>::infinity();
  };
}

void open_mesh_domain(Host& host, const nlohmann::json& params, const SurfaceParameters& p,
                      const delone_mesh* inputs, size_t input_count, Domain& d) {
  if (input_count < 1 || services->mesh_triangle_count(inputs[0]) == 0)
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                      "surface.mesh with domain 'mesh' needs a triangle mesh as input");
  // The oracle of the input as given is built while the input is checked and repaired: most
  // inputs need no change, and the domain then takes it from the input's cache (the build
  // was a third to a half of the initialisation: bunny00 0.048 of 0.1 s). A failed build is
  // ignored here; the repaired input's own build reports its error.
  {
    std::jthread speculative([&] {
      delone_oracle* o = nullptr;
      if (services->oracle_acquire(host.context(), inputs[0], &o) == DELONE_OK) services->oracle_release(o);
    });
    d.prepared = prepare_surface(host, inputs[0], params, "surface.mesh");
  }
  d.input = d.prepared.mesh;
  if (d.prepared.counts.changed()) {
    // The oracle and a size attribute work on the repaired mesh.
    d.repaired_input.reset(host.create(d.input));
    host.copy_attributes(inputs[0], d.repaired_input.get(), DELONE_DOMAIN_VERTEX, d.prepared.vertex_source);
  }
  d.reference = d.repaired_input.get() ? d.repaired_input.get() : inputs[0];
  d.scale = d.input.diagonal();
  d.surface = make_mesh_domain(host, d.reference, d.input, 64, p.size_attribute, d.size_field);
}

// A point set's implicit surface: a partition of unity of its tangent planes, or a level set
// of the distance to its measure.
ImplicitFunction point_set_surface(Host& host, const SurfaceParameters& p, const delone_mesh* inputs,
                                   size_t input_count, Domain& d, nlohmann::json& report) {
  if (input_count < 1 || services->mesh_vertex_count(inputs[0]) < 4)
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                      "surface.mesh with domain 'points' needs a point set of at least 4 points as input");
  const SurfaceMesh in = host.read(inputs[0]);
  d.scale = in.diagonal();
  if (!(d.scale > 0)) throw PluginError(DELONE_ERROR_BAD_INPUT, "the input points all coincide");
  refuse_flat_point_set(in.positions, d.scale);
  report["method"] = p.method;
  report["points"] = in.vertex_count();
  if (p.method == "implicit") {
    std::vector<double> normals = oriented_normals(host, inputs[0], in.positions, report);
    return point_set_implicit(in.positions, std::move(normals), p.k);
  }
  const size_t k = std::max<size_t>(1, size_t(std::ceil(p.mass * double(in.vertex_count()))));
  report["k"] = k;
  double level = p.level * d.scale;
  if (level == 0) level = 2 * median_distance_to_measure(in.positions, k);
  report["level"] = level;
  // The two sheets of the offset are 2 level apart and the inner one's curvature radius can be
  // as small as the level: balls larger than it would bridge the sheets.
  d.level_cap = level;
  return distance_to_measure_implicit(in.positions, k, level);
}

void open_implicit_domain(Host& host, const SurfaceParameters& p, const delone_mesh* inputs,
                          size_t input_count, Domain& d, nlohmann::json& report) {
  if (p.domain == "implicit") {
    const std::vector<double>& c = p.bounding_centre;
    d.implicit = p.expression.empty()
                     ? named_implicit(p.surface)
                     : expression_implicit(p.expression, {c[0], c[1], c[2]}, p.bounding_radius);
    d.scale = 2 * d.implicit->radius;
  } else if (p.domain == "image") {
    d.implicit = image_implicit({p.image, p.grid, p.iso, p.inside});
    d.scale = 2 * d.implicit->radius;
  } else {
    d.implicit = point_set_surface(host, p, inputs, input_count, d, report);
  }
  report["surface"] = d.implicit->what;
  d.surface = make_implicit_domain(*d.implicit, d.size_field);
}

// The curves a mesh domain protects: creases past feature_angle and, for an open input, its
// boundary loops (with a point budget, below). Returns the input's topology when it is open.
Topology protect_mesh_curves(const SurfaceParameters& p, const SurfaceMesh& input, RefinementCriteria& c,
                             nlohmann::json& features) {
  Topology input_topology;
  // The full topology only for open inputs (counting boundary edges is a third of its time).
  if (boundary_edge_count(input) > 0) input_topology = compute_topology(input);
  if (p.feature_angle > 0) {
    const FeatureEdges fe = feature_edges(input, p.feature_angle, false);
    c.curves = feature_curves(input, fe);
    features = {{"crease_edges", fe.crease_edges}, {"corners", fe.corners.size()}};
  }
  if (input_topology.boundary_edges == 0) return input_topology;
  for (FeatureCurve& b : feature_curves(input, feature_edges(input, 0, true))) {
    b.boundary = true;
    c.curves.push_back(std::move(b));
  }
  features["boundary_edges"] = input_topology.boundary_edges;
  // An open surface has no inside to hide sheets that nearly touch (a CAD export's parts on
  // coincident faces): their restricted facets are refined down to the gap without end. A
  // budget of ten times its area over the size bound squared (a closed-up mesh at the size
  // bound has about one vertex per size squared) stops that as not converged.
  double area = 0;
  for (size_t f = 0; f < input.triangle_count(); ++f) {
    const uint32_t* t = &input.triangles[3 * f];
    area += triangle_area(input.vertex(t[0]), input.vertex(t[1]), input.vertex(t[2]));
  }
  const double budget = 10 * area / (c.size * c.size);
  if (std::isfinite(budget)) {
    c.max_points = std::min(c.max_points, std::max<size_t>(20000, size_t(budget)));
    features["point_budget"] = c.max_points;
  }
  return input_topology;
}

void add_feature_polylines(const nlohmann::json& polylines, RefinementCriteria& c) {
  for (const auto& line : polylines) {
    std::vector<Vec3> points;
    for (const auto& q : line) {
      const Vec3 x = {q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>()};
      if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
        throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                          "parameter 'feature_polylines' of 'surface.mesh': a point is not finite");
      points.push_back(x);
    }
    c.curves.push_back(feature_curve(std::move(points)));
  }
}

[[noreturn]] void refuse_empty_result(const RefinementResult& r,
                                      const std::optional<ImplicitFunction>& implicit) {
  if (!implicit)
    throw PluginError(DELONE_ERROR_OPERATION_FAILED,
                      r.points > 0 ? "surface.mesh found no restricted facet: the input lies in one plane "
                                     "(a flat patch has no 3D Delaunay triangulation to restrict)"
                                   : "surface.mesh found no restricted facet");
  const Vec3 o = implicit->centre;
  throw PluginError(DELONE_ERROR_OPERATION_FAILED, "surface.mesh found no surface: the " + implicit->what +
                                                       " does not change sign in its bounding ball (centre " +
                                                       nlohmann::json(o).dump() + ", radius " +
                                                       nlohmann::json(implicit->radius).dump() + ")");
}

// Distance of the facets to an implicit surface, to first order: |f| / |grad f| at facet
// samples (central differences; samples where f is undefined, outside an image's grid, skipped).
double max_distance_to_surface(const SurfaceMesh& mesh, const ImplicitFunction& implicit, double scale) {
  const std::vector<double> s = sample_surface(mesh, 20000, 1);
  double worst = 0;
  for (size_t i = 0; i < s.size(); i += 3) {
    const Vec3 x = {s[i], s[i + 1], s[i + 2]};
    const double h = 1e-6 * scale;
    const Vec3 g = {(implicit.f(add(x, {h, 0, 0})) - implicit.f(add(x, {-h, 0, 0}))) / (2 * h),
                    (implicit.f(add(x, {0, h, 0})) - implicit.f(add(x, {0, -h, 0}))) / (2 * h),
                    (implicit.f(add(x, {0, 0, h})) - implicit.f(add(x, {0, 0, -h}))) / (2 * h)};
    const double d = std::abs(implicit.f(x)) / std::max(norm(g), 1e-300);
    if (std::isfinite(d)) worst = std::max(worst, d);
  }
  return worst;
}

nlohmann::json refinement_report(const RefinementResult& r, const RefinementCriteria& c, const Topology& t,
                                 const QualitySummary& q) {
  return {
      {"vertices", r.mesh.vertex_count()},
      {"triangles", r.mesh.triangle_count()},
      {"delaunay_vertices", r.points},
      {"refinement_steps", r.steps},
      {"manifold_steps", r.manifold_steps},
      {"converged", r.converged},
      // "turned": the aligned run's manifold phase gave up and a generically rotated frame
      // converged (or did not) instead.
      {"frame", r.turned ? "turned" : "aligned"},
      {"min_angle", q.min_angle},
      {"angle_bound", c.angle_degrees},
      {"bad_facets", r.bad_facets},
      {"max_ball_radius", r.max_radius},
      {"size_bound", c.size},
      {"max_centre_distance", r.max_distance},
      {"distance_bound", c.distance},
      {"closed", t.closed()},
      {"manifold", t.manifold()},
      {"components", t.components},
      {"euler_characteristic", t.euler},
      {"genus", t.genus >= 0 ? nlohmann::json(t.genus) : nlohmann::json(nullptr)},
  };
}

// A closed 2-manifold meeting the bounds is what this operation promises (manifold vertices
// included: compute_topology checks each vertex's fan); for an open input, a 2-manifold with
// as many boundary loops as it has. Refused (or partial, with allow_partial) otherwise.
void certify(Host& host, const nlohmann::json& params, const SurfaceParameters& p, const delone_mesh* inputs,
             const RefinementResult& r, const Topology& t, const QualitySummary& q,
             const Topology& input_topology, nlohmann::json& report) {
  const bool open_input = p.domain == "mesh" && input_topology.boundary_edges > 0;
  const bool holds = r.converged && t.manifold() &&
                     (open_input ? t.boundary_loops == input_topology.boundary_loops : t.closed());
  if (open_input) report["input_boundary_loops"] = input_topology.boundary_loops;
  report["guarantees_hold"] = holds;
  // Few points often define no closed surface in their bounding ball: say so.
  const std::string hint = p.domain == "points" && services->mesh_vertex_count(inputs[0]) < 1000
                               ? "; the implicit surface of " +
                                     std::to_string(services->mesh_vertex_count(inputs[0])) +
                                     " points need not be closed: more points, or method=distance_to_measure"
                               : "";
  check_guarantee(host, params, holds,
                  "surface.mesh: " +
                      std::string(!r.converged ? "refinement did not converge"
                                  : open_input
                                      ? "the output is not a 2-manifold with the input's boundary loops"
                                      : "the output is not a closed 2-manifold") +
                      " (" + std::to_string(t.boundary_edges) + " boundary edges, " +
                      std::to_string(t.non_manifold_edges) + " non-manifold edges, " +
                      std::to_string(t.non_manifold_vertices) + " non-manifold vertices, minimum angle " +
                      std::to_string(q.min_angle) + ")" + hint);
  DELONE_CHECK_MESH(r.mesh, kManifold | kOriented | (open_input ? 0u : kClosed),
                    "restricted Delaunay refinement");
}

// The distance to the surface for a mesh domain: measure.hausdorff's, both ways.
nlohmann::json mesh_hausdorff(Host& host, const Domain& d, const SurfaceMesh& output, delone_mesh out,
                              size_t samples) {
  StageTimer st(host, "hausdorff");
  const OneSidedDistance to_input =
      one_sided_distance(host, output, d.reference, samples, 1, 0.9, 0.05, "hausdorff");
  const OneSidedDistance to_output =
      one_sided_distance(host, d.input, out, samples, 2, 0.95, 0.05, "hausdorff");
  const double h = std::max(to_input.max, to_output.max);
  return {{"max", h},
          {"relative", h / d.scale},
          {"output_to_input", to_input.to_json()},
          {"input_to_output", to_output.to_json()}};
}

// The driver, as a sequence of named stages: the domain, the criteria and protected curves, the
// refinement, its report and certification, the attributes carried, the Hausdorff distance.
delone_status run(delone_context* ctx, const char* params_json, const delone_mesh* inputs, size_t input_count,
                  delone_mesh* output) {
  return run_operation(services, ctx, params_json, [&](Host& host, const nlohmann::json& params) {
    const SurfaceParameters p = read_surface_parameters(params);
    Domain d(host);
    nlohmann::json report = {{"domain", p.domain}};
    host.progress(0, "initialise");
    {
      StageTimer t(host, "initialise");
      d.size_field = size_field_of(p.size_expression);
      if (p.domain == "mesh")
        open_mesh_domain(host, params, p, inputs, input_count, d);
      else
        open_implicit_domain(host, p, inputs, input_count, d, report);
    }
    RefinementCriteria c;
    c.angle_degrees = p.angle;
    c.size = std::min(p.size * d.scale, d.level_cap);
    c.distance = p.distance * d.scale;
    c.max_points = p.max_vertices;
    c.manifold = p.manifold;
    nlohmann::json features = {{"curves", 0}};
    const Topology input_topology =
        p.domain == "mesh" ? protect_mesh_curves(p, d.input, c, features) : Topology{};
    add_feature_polylines(p.feature_polylines, c);
    features["curves"] = c.curves.size();

    host.progress(0.05, "refine");
    RefinementResult r;
    {
      StageTimer t(host, "refine");
      r = refine_restricted_delaunay(*d.surface, c,
                                     [&](double f) { host.progress(0.05 + 0.85 * f, "refine"); });
    }
    if (r.mesh.triangle_count() == 0) refuse_empty_result(r, d.implicit);
    const Topology t = compute_topology(r.mesh);
    const QualitySummary q = summarize_quality(r.mesh);
    report.update(refinement_report(r, c, t, q));
    features["samples"] = r.curve_samples;
    features["splits"] = r.curve_splits;
    report["features"] = features;
    if (d.size_field || !p.size_attribute.empty())
      report["max_ball_radius_over_local_size"] = r.max_size_ratio;
    if (d.implicit) {
      StageTimer st(host, "distance");
      report["max_distance_to_surface"] = max_distance_to_surface(r.mesh, *d.implicit, d.scale);
    }
    certify(host, params, p, inputs, r, t, q, input_topology, report);

    TransferredMesh carried;
    carried.mesh = r.mesh;
    if (p.domain == "mesh")
      carried = transfer_attributes(host, read_carried_attributes(host, inputs[0], {}), d.prepared, r.mesh);
    OwnedMesh out(host, host.create(carried.mesh));
    write_carried_attributes(host, out.get(), carried);
    if (p.domain == "mesh" && p.hausdorff_samples > 0)
      report["hausdorff"] = mesh_hausdorff(host, d, r.mesh, out.get(), p.hausdorff_samples);
    host.report({{"surface", report}});
    *output = out.release();
    host.progress(1, "done");
  });
}

} // namespace

const std::string kFullSchema = with_input_repair_parameters(surface_schema().dump().c_str());

const delone_operation_desc mesh_operation = {
    sizeof(delone_operation_desc),
    "surface.mesh",
    "Surface mesh (restricted Delaunay)",
    "Meshes a surface by Delaunay refinement of its restricted Delaunay triangulation (Boissonnat-Oudot): "
    "facets whose smallest angle, surface Delaunay ball radius or centre distance exceed the bounds are "
    "refined by inserting the ball's centre, then facets at boundary or non-manifold edges, so the output is "
    "a closed 2-manifold (or one with the input's boundaries). Domains: a triangle mesh (Embree oracle), a "
    "named implicit surface or a "
    "muparser expression, a 3D image (NRRD, OpenVDB) at an iso value, or a point set (partition-of-unity "
    "implicit, or the distance to a measure for sets with outliers).",
    kFullSchema.c_str(),
    DELONE_OP_CONCURRENT | DELONE_OP_PRODUCES_MESH,
    0,
    1,
    run};

} // namespace delone::surface
