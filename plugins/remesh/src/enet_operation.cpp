// remesh.enet: an epsilon-net of the input surface under a metric, connected as the dual of
// its Voronoi diagram, with the guarantees measured in the report.
#include "enet_parameters.hpp"
#include "enet_remesher.hpp"
#include "operations.hpp"

#include <delone_common/attribute_transfer.hpp>
#include <delone_common/hausdorff_distance.hpp>
#include <delone_common/input_repair.hpp>
#include <delone_common/mesh_invariants.hpp>
#include <delone_common/plugin_host.hpp>
#include <delone_common/seg_parameters.hpp>
#include <delone_common/triangle_quality.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace delone::remesh {
namespace {

nlohmann::json topology_json(const Topology& t) {
  return {{"vertices", t.vertices},
          {"faces", t.faces},
          {"components", t.components},
          {"boundary_loops", t.boundary_loops},
          {"genus", t.genus >= 0 ? nlohmann::json(t.genus) : nlohmann::json(nullptr)},
          {"manifold", t.manifold()},
          {"closed", t.closed()},
          {"orientable", t.orientable}};
}

// Progress spans of the remesher's stages, as fractions of the whole run (build_enet and the
// fine sampling name them); a stage not listed sits at 0.85, before the report's own stages.
struct StageSpan {
  const char* name;
  double from, to;
};
constexpr StageSpan kStageSpans[] = {
    {"limit surface", 0.0, 0.1}, {"curvature", 0.0, 0.1},      {"features", 0.1, 0.1}, {"sampling", 0.1, 0.2},
    {"graph", 0.2, 0.2},         {"farthest point", 0.2, 0.6}, {"dual", 0.6, 0.62},    {"repair", 0.62, 0.66},
    {"smoothing", 0.66, 0.7},    {"adapt", 0.7, 0.8},          {"packing", 0.8, 0.85}, {"flips", 0.85, 0.85},
    {"angles", 0.85, 0.85},      {"fit", 0.85, 0.85}};

// Progress and stage times: a stage's time runs from its first progress call to the next
// stage's; stages can recur (repairs after the error-driven rounds) and progress never goes
// back.
class StageProgress {
public:
  explicit StageProgress(Host& host) : host_(host) {}
  StageFn fn() {
    return [this](const char* name, double f) { report(name, f); };
  }
  void report(const char* name, double f) {
    if (current_ != name) close(name);
    double base = 0.85, span = 0;
    for (const StageSpan& s : kStageSpans)
      if (std::string(s.name) == name) base = s.from, span = s.to - s.from;
    reported_ = std::max(reported_, base + span * std::min(1.0, f));
    host_.progress(reported_, name);
  }
  // Ends the current stage (its time added up) and starts `next`.
  void close(const std::string& next) {
    const auto now = std::chrono::steady_clock::now();
    auto it = std::find_if(times_.begin(), times_.end(), [&](const auto& e) { return e.first == current_; });
    if (it == times_.end()) it = times_.insert(times_.end(), {current_, 0.0});
    it->second += std::chrono::duration<double>(now - since_).count();
    current_ = next, since_ = now;
  }
  void publish() const {
    for (const auto& [name, t] : times_)
      host_.stage_time(name.c_str(), t);
  }

private:
  Host& host_;
  std::string current_ = "check input";
  std::chrono::steady_clock::time_point since_ = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, double>> times_;
  double reported_ = 0;
};

bool is_anisotropic(const std::string& metric) {
  return metric == "anisotropic" || metric == "seg";
}

// The remesher's options from the operation's parameters. Anisotropic metrics: triangles
// well-shaped in the metric are stretched in space on purpose, so the Euclidean angle repair
// and flips would undo what the metric asks.
EnetOptions enet_options(const EnetParameters& given) {
  EnetOptions o = given;
  const std::string& metric = given.metric_name;
  o.metric = metric == "anisotropic" ? MetricKind::Curvature
             : metric == "seg"       ? MetricKind::Isophotic
                                     : parse_metric_kind(metric);
  if (o.max_anisotropy <= 0) o.max_anisotropy = is_anisotropic(metric) ? 6 : 2;
  if (is_anisotropic(metric)) o.flip_angle = 0, o.min_angle = 0;
  o.keep_coarse = true; // the net's first sites are found on it
  return o;
}

// The fine sampling: of the input, or of the limit surface of a subdivision cage.
FineSurface sample_fine_surface(Host& host, const SurfaceMesh& input, const std::string& subdivision,
                                const EnetOptions& o, const StageFn& stage, double* eps) {
  FineSurface fine;
  if (subdivision != "none") {
    try {
      fine = limit_fine_surface(
          input, subdivision == "loop" ? SubdivisionScheme::Loop : SubdivisionScheme::CatmullClark, o, stage,
          eps);
    } catch (const std::invalid_argument& e) {
      throw PluginError(DELONE_ERROR_BAD_INPUT, std::string("remesh.enet: ") + e.what());
    }
  } else {
    fine = mesh_fine_surface(input, o, stage, eps);
  }
  if (fine.refinement.limited)
    host.log(DELONE_LOG_WARNING, "remesh.enet: the fine sampling reached max_samples (" +
                                     std::to_string(o.max_samples) +
                                     "); distances are coarser than resolution asks");
  return fine;
}

// The report's guarantees and counts (the Hausdorff distance is measured apart).
nlohmann::json enet_report(const nlohmann::json& p, const EnetResult& r, const EnetOptions& o,
                           const TransferredMesh& carried, const Topology& before, const Topology& after,
                           bool topology_kept) {
  const bool anisotropic = is_anisotropic(p.at("metric").get<std::string>());
  const QualitySummary q = summarize_quality(r.mesh);
  return nlohmann::json{
      {"metric", p.at("metric")},
      {"vertices", carried.mesh.vertex_count()},
      {"net_vertices", r.mesh.vertex_count()},
      {"triangles", r.mesh.triangle_count()},
      {"target_vertices", o.epsilon > 0 ? nlohmann::json(nullptr) : nlohmann::json(o.vertices)},
      {"target_epsilon", o.epsilon > 0 ? nlohmann::json(o.epsilon) : nlohmann::json(nullptr)},
      {"covering_radius", r.covering_radius},
      {"packing_radius", r.packing_radius},
      {"greedy_radius", r.greedy_radius},
      {"estimated_epsilon", r.estimated_epsilon},
      {"metric_area", r.metric_area},
      {"sites",
       {{"seeds", r.seed_sites},
        {"greedy", r.greedy_sites},
        {"error", r.error_sites},
        {"repairs", r.repair_sites}}},
      {"repair",
       {{"rounds", r.repair_rounds},
        {"orphans", r.orphans_repaired},
        {"non_disk_cells", r.non_disk_repaired},
        {"non_manifold", r.non_manifold_repaired},
        {"manifold", r.repaired}}},
      {"flips", r.flips},
      {"angle_repair",
       {{"flips", r.angle_repair.flips},
        {"moves", r.angle_repair.moves},
        {"collapses", r.angle_repair.collapses},
        {"splits", r.angle_repair.splits},
        {"remaining", r.angle_repair.remaining},
        {"corner_exempt", r.angle_repair.corner_exempt},
        {"reverted", r.angle_repair.reverted}}},
      {"vertex_fit",
       {{"moved", r.fit.moved},
        {"relocated", r.fit.relocated},
        {"mean_offset", r.fit.mean_offset},
        {"max_offset", r.fit.max_offset},
        {"local_error_before", r.fit.error_before},
        {"local_error_after", r.fit.error_after}}},
      {"fine_sampling",
       {{"vertices", r.fine.mesh.vertex_count()},
        {"initial_vertices", r.fine.input_vertices},
        {"resolution", r.fine.resolution},
        {"triangles", r.fine.mesh.triangle_count()},
        {"added_vertices", r.fine.refinement.added_vertices},
        {"longest_edge", r.fine.refinement.longest},
        {"limited", r.fine.refinement.limited},
        {"constrained_edges", r.fine.constrained.size()},
        {"corners", r.fine.corners.size()}}},
      {"topology_before", topology_json(before)},
      {"topology_after", topology_json(after)},
      {"topology_preserved", topology_kept},
      {"guarantees_hold", r.repaired && topology_kept},
      {"attributes",
       {{"carried", carried.attributes.size()},
        {"charts", carried.charts},
        {"seam_vertices", carried.seam_copies}}},
      {"min_angle", q.min_angle},
      {"mean_min_angle", q.mean_min_angle},
      {"angle_histogram", q.angle_histogram},
      {"aspect_ratio", {{"min", q.min_aspect}, {"mean", q.mean_aspect}, {"max", q.max_aspect}}},
      {"max_anisotropy", o.max_anisotropy},
      {"angle_bound",
       anisotropic
           ? nlohmann::json{{"euclidean", "none"},
                            {"holds", "none in space: the dual of the metric's Voronoi diagram, its "
                                      "triangles stretched up to max_anisotropy; min_angle and flip_angle "
                                      "were not applied"}}
       : r.angle_repair.remaining > 0
           ? nlohmann::json{{"euclidean", o.min_angle},
                            {"holds", "no: " + std::to_string(r.angle_repair.remaining) +
                                          " triangles stay under min_angle (angle_repair.remaining)"}}
           : nlohmann::json{{"euclidean", o.min_angle},
                            {"holds", "every angle at least min_angle but at the input's own sharper "
                                      "corners (angle_repair.corner_exempt)"}}},
  };
}

// Two-sided Hausdorff distance between the output and the surface it approximates: the input,
// or for a cage its limit surface (the fine sampling).
nlohmann::json hausdorff_report(Host& host, const EnetResult& r, const EnetParameters& given,
                                delone_mesh input_handle, const SurfaceMesh& input, delone_mesh out) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool limit_surface = given.subdivision != "none";
  delone_mesh reference = input_handle;
  OwnedMesh limit(host);
  if (limit_surface) limit.reset(reference = host.create(r.fine.mesh));
  const SurfaceMesh& surface = limit_surface ? r.fine.mesh : input;
  const OneSidedDistance to_input = one_sided_distance(host, r.mesh, reference, given.hausdorff_samples,
                                                       given.seed, 0.85, 0.075, "hausdorff");
  const OneSidedDistance to_output = one_sided_distance(host, surface, out, given.hausdorff_samples,
                                                        given.seed + 1, 0.925, 0.075, "hausdorff");
  const double h = std::max(to_input.max, to_output.max), scale = input.diagonal();
  host.stage_time("hausdorff", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return {{"max", h},
          {"reference", limit_surface ? "limit surface" : "input"},
          {"relative", scale > 0 ? h / scale : 0.0},
          {"diagonal", scale},
          {"output_to_input", to_input.to_json()},
          {"input_to_output", to_output.to_json()}};
}

// The driver, as a sequence of named stages: options, input (repaired), the SEG metric, the
// fine sampling, the net and its dual (build_enet), the guarantees checked, the attributes
// carried, the report and its Hausdorff distance.
delone_status run(delone_context* ctx, const char* params_json, const delone_mesh* inputs, size_t,
                  delone_mesh* output) {
  return run_operation(services, ctx, params_json, [&](Host& host, const nlohmann::json& p) {
    const EnetParameters given = read_enet_parameters(p);
    EnetOptions o = enet_options(given);
    StageProgress progress(host);
    const RepairedMesh prepared = prepare_surface(host, inputs[0], p, "remesh.enet");
    const SurfaceMesh& input = prepared.mesh;
    nlohmann::json seg_report;
    if (given.metric_name == "seg") {
      if (given.subdivision != "none")
        throw PluginError(
            DELONE_ERROR_INVALID_ARGUMENT,
            "remesh.enet: metric seg measures the input's own embedding; subdivision must be none");
      const SegSetup seg = seg_setup(host, inputs[0], prepared, p, "remesh.enet");
      o.vertex_metric = pullback_tensors(input, seg.embedding, seg.scaling, o.max_anisotropy);
      seg_report = seg.report;
    }
    const Topology before = compute_topology(input);

    double eps = 0;
    FineSurface fine = sample_fine_surface(host, input, given.subdivision, o, progress.fn(), &eps);
    EnetResult r = build_enet(std::move(fine), o, eps, progress.fn());
    progress.close("hausdorff");
    progress.publish();

    const Topology after = compute_topology(r.mesh);
    const bool topology_kept = after.manifold() && after.components == before.components &&
                               after.genus == before.genus && after.boundary_loops == before.boundary_loops;
    check_guarantee(host, p, r.repaired && topology_kept,
                    "remesh.enet: the dual is not a 2-manifold with the input's topology after " +
                        std::to_string(r.repair_rounds) +
                        " repair rounds; raise vertices, resolution or repair_rounds");
    if (r.repaired && topology_kept)
      DELONE_CHECK_MESH(r.mesh, kManifold | kOriented, "the epsilon-net's dual");
    if (r.angle_repair.reverted)
      host.log(DELONE_LOG_WARNING,
               "remesh.enet: the small-angle repair was undone (it changed the topology, on parts "
               "thinner than a cell); " +
                   std::to_string(r.angle_repair.remaining) + " triangles stay under min_angle");
    // The bound is the repair's aim, not a certificate: where triangles stay under it, a warning
    // and the report's angle_bound say how many (the output is still written).
    if (!r.angle_repair.reverted && r.angle_repair.remaining > 0)
      host.log(DELONE_LOG_WARNING, "remesh.enet: " + std::to_string(r.angle_repair.remaining) +
                                       " triangles stay under min_angle after the repair");

    // The input's UVs, colours and custom attributes, seams split (the Embree oracle finds
    // each vertex's closest input point).
    const TransferredMesh carried =
        transfer_attributes(host, read_carried_attributes(host, inputs[0], {"_EPSILON"}), prepared, r.mesh);
    delone_mesh out = host.create(carried.mesh);
    OwnedMesh guard(host, out);
    host.set_attribute(out, "_EPSILON", DELONE_DOMAIN_VERTEX, 1, follow_origin(r.epsilon, carried.origin));
    write_carried_attributes(host, out, carried);

    nlohmann::json report = enet_report(p, r, o, carried, before, after, topology_kept);
    if (given.metric_name == "seg") report["seg"] = seg_report;
    if (given.hausdorff_samples > 0 && r.mesh.triangle_count() > 0)
      report["hausdorff"] = hausdorff_report(host, r, given, inputs[0], input, out);
    host.report({{"remesh", report}});
    *output = guard.release();
    host.progress(1, "done");
  });
}

const std::string kFullSchema =
    with_input_repair_parameters(with_seg_parameters(enet_schema().dump()).c_str());

} // namespace

const delone_operation_desc enet_operation = {
    sizeof(delone_operation_desc),
    "remesh.enet",
    "Epsilon-net remesh",
    "Remeshes a surface into an epsilon-net (greedy farthest-point sampling, Gonzalez) under a metric "
    "(euclidean, root-curvature, isophotic or graded; Clarkson), with geodesic distances by Dijkstra on a "
    "fine sampling, connected as the dual of the net's Voronoi diagram in that metric; orphans and "
    "non-manifold parts of the dual are repaired by adding sites. Reports the covering and packing radii, "
    "the Hausdorff distance to the input, topology before and after and the minimum angle; the vertex "
    "attribute _EPSILON holds each vertex's Voronoi cell radius.",
    kFullSchema.c_str(),
    DELONE_OP_CONCURRENT | DELONE_OP_PRODUCES_MESH,
    1,
    1,
    run};

} // namespace delone::remesh
