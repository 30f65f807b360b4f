// mesh.repair: weld, remove bad faces, split non-manifold parts, orient, fill small holes;
// every vertex and face attribute of the input survives (seams stay split).
#include "operations.hpp"
#include "repair_parameters.hpp"

#include <delone_common/attribute_transfer.hpp>
#include <delone_common/input_repair.hpp>
#include <delone_common/mesh_repair.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/plugin_host.hpp>

#include <stdexcept>

namespace delone::mesh {
namespace {

delone_status run(delone_context* ctx, const char* params_json, const delone_mesh* inputs, size_t,
                  delone_mesh* output) {
  return run_operation(services, ctx, params_json, [&](Host& host, const nlohmann::json& p) {
    const RepairParameters given = read_repair_parameters(p);
    const RepairOptions& o = given;
    const bool keep_seams = given.seams == "keep";
    host.progress(0, "read");
    const SurfaceMesh input = host.read(inputs[0]);
    if (input.triangle_count() == 0)
      throw PluginError(DELONE_ERROR_BAD_INPUT,
                        "mesh.repair needs a triangle mesh; the input has no triangles");
    host.progress(0.05, "repair");
    RepairedMesh r;
    {
      StageTimer timer(host, "repair");
      r = repair_mesh(input, o);
    }
    if (r.mesh.triangle_count() == 0)
      throw PluginError(DELONE_ERROR_OPERATION_FAILED,
                        "mesh.repair: no triangle is left (every face was degenerate)");
    host.progress(0.7, "attributes");
    const Topology t = compute_topology(r.mesh);
    std::vector<CarriedAttribute> attributes;
    {
      StageTimer timer(host, "attributes");
      attributes = read_carried_attributes(host, inputs[0], {});
      // NORMAL is carried here too: repair keeps the geometry, so the input's normals still hold.
      std::vector<float> normals = host.read_float_attribute(inputs[0], "NORMAL", DELONE_DOMAIN_VERTEX, 3);
      if (!normals.empty())
        attributes.push_back({"NORMAL", DELONE_SCALAR_FLOAT32, 3, std::move(normals), {}});
    }
    RepairedMesh merged = r;
    if (!keep_seams) merged.corner_source.assign(r.mesh.triangles.size(), kNoSource);
    const TransferredMesh out = split_at_attribute_seams(attributes, keep_seams ? r : merged);
    OwnedMesh result(host, host.create(out.mesh));
    write_carried_attributes(host, result.get(), out);
    // Face attributes follow each face's source (zeros on a hole's fill).
    host.copy_attributes(inputs[0], result.get(), DELONE_DOMAIN_FACE, r.face_source);
    nlohmann::json report = r.counts.to_json();
    report["seam_vertices"] = out.seam_copies;
    report["output"]["vertices"] = out.mesh.vertex_count();
    report["topology"] = {{"manifold", t.manifold()},
                          {"closed", t.closed()},
                          {"components", t.components},
                          {"boundary_loops", t.boundary_loops},
                          {"genus", t.genus >= 0 ? nlohmann::json(t.genus) : nlohmann::json(nullptr)},
                          {"consistently_oriented", t.consistently_oriented}};
    host.report({{"repair", report}});
    *output = result.release();
    host.progress(1, "done");
  });
}

} // namespace

const std::string kFullSchema = with_time_limit_parameter(repair_schema().dump().c_str());

const delone_operation_desc repair_operation = {
    sizeof(delone_operation_desc),
    "mesh.repair",
    "Repair mesh",
    "Turns a triangle soup into an oriented 2-manifold: welds vertices by position (exactly, or within a "
    "tolerance), removes faces with a repeated vertex, zero-area faces (splitting the neighbour across their "
    "long edge) and duplicate faces, cuts non-manifold edges and splits non-manifold vertices, orients each "
    "component consistently (outward when closed), drops unused vertices and optionally fills holes up to a "
    "size (refined and faired, as CGAL PMP). Every vertex and face attribute is kept; vertices on an "
    "attribute seam stay split so each side keeps its values. Reports each count and the topology "
    "(components, boundary loops, genus) of the welded result.",
    kFullSchema.c_str(),
    DELONE_OP_CONCURRENT | DELONE_OP_PRODUCES_MESH | DELONE_OP_NEEDS_TRIANGLES,
    1,
    1,
    run};

} // namespace delone::mesh
