// measure.quality: triangle shape, area, volume, manifoldness and topology of a mesh.
#include "operations.hpp"

#include <delone_common/mesh_topology.hpp>
#include <delone_common/plugin_host.hpp>
#include <delone_common/triangle_quality.hpp>

#include <cmath>

namespace delone::measure {
namespace {

constexpr const char* kSchema = R"({
  "type": "object",
  "title": "Mesh quality",
  "properties": {}
})";

nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

delone_status run(delone_context* ctx, const char* params_json, const delone_mesh* inputs, size_t,
                  delone_mesh*) {
  return run_operation(services, ctx, params_json, [&](Host& host, const nlohmann::json&) {
    const SurfaceMesh m = host.read(inputs[0]);
    host.progress(0, "topology");
    Topology t;
    {
      StageTimer timer(host, "topology");
      t = compute_topology(m);
    }
    host.progress(0.5, "quality");
    QualitySummary q;
    {
      StageTimer timer(host, "quality");
      q = summarize_quality(m);
    }
    nlohmann::json hist = nlohmann::json::array();
    for (size_t c : q.angle_histogram)
      hist.push_back(c);
    nlohmann::json quality = {
        {"vertices", m.vertex_count()},
        {"triangles", m.triangle_count()},
        {"min_angle", q.min_angle},
        {"max_angle", q.max_angle},
        {"mean_min_angle", q.mean_min_angle},
        {"min_angle_histogram", {{"bin_degrees", 10}, {"counts", hist}}},
        {"aspect_ratio",
         {{"min", finite_or_null(q.min_aspect)},
          {"mean", q.mean_aspect},
          {"max", finite_or_null(q.max_aspect)}}},
        {"degenerate_triangles", q.degenerate},
        {"area", q.area},
        {"volume", t.closed() && t.manifold() && t.consistently_oriented
                       ? nlohmann::json(std::abs(q.signed_volume))
                       : nlohmann::json(nullptr)},
    };
    nlohmann::json topology = {
        {"manifold", t.manifold()},
        {"closed", t.closed()},
        {"orientable", t.orientable},
        {"consistently_oriented", t.consistently_oriented},
        {"non_manifold_edges", t.non_manifold_edges},
        {"non_manifold_vertices", t.non_manifold_vertices},
        {"boundary_edges", t.boundary_edges},
        {"boundary_loops", t.boundary_loops},
        {"components", t.components},
        {"isolated_vertices", t.isolated_vertices},
        {"edges", t.edges},
        {"euler_characteristic", t.euler},
        {"genus", t.genus >= 0 ? nlohmann::json(t.genus) : nlohmann::json(nullptr)},
    };
    host.report({{"quality", quality}, {"topology", topology}});
    host.progress(1, "quality");
  });
}

} // namespace

const delone_operation_desc quality_operation = {
    sizeof(delone_operation_desc),
    "measure.quality",
    "Mesh quality",
    "Triangle angles (min, max, histogram of each triangle's smallest angle), aspect ratio, area, "
    "volume of closed meshes, non-manifold edges and vertices, boundary loops, connected components, "
    "Euler characteristic and genus.",
    kSchema,
    DELONE_OP_CONCURRENT | DELONE_OP_NEEDS_TRIANGLES,
    1,
    1,
    run};

} // namespace delone::measure
