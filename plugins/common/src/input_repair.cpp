#include <delone_common/input_repair.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/triangle_quality.hpp>

#include <numeric>

namespace delone {

std::string with_time_limit_parameter(const char* schema) {
  nlohmann::json s = nlohmann::json::parse(schema);
  s["properties"]["time_limit"] = {
      {"type", "number"},
      {"default", 0},
      {"minimum", 0},
      {"maximum", 1000000},
      {"title", "Time limit (s)"},
      {"description", "The run stops with an error past this many seconds, writing nothing; 0: none."}};
  return s.dump();
}

std::string with_input_repair_parameters(const char* schema) {
  nlohmann::json s = nlohmann::json::parse(with_time_limit_parameter(schema));
  s["properties"]["repair"] = {
      {"type", "string"},
      {"enum", {"auto", "none"}},
      {"default", "auto"},
      {"title", "Repair input"},
      {"description",
       "auto: weld, drop bad faces, split non-manifold parts and orient first (as mesh.repair; counts in the "
       "report); none: refuse a mesh that needs it."}};
  s["properties"]["allow_partial"] = {
      {"type", "boolean"},
      {"default", false},
      {"title", "Allow a partial result"},
      {"description",
       "Write the output even where a guarantee in this help does not hold, saying what on stderr and in the "
       "report; off: fail (CLI exit 4) and write nothing."}};
  return s.dump();
}

namespace {

RepairedMesh as_given(SurfaceMesh mesh) {
  RepairedMesh r;
  r.corner_source = mesh.triangles;
  r.vertex_source.resize(mesh.vertex_count());
  std::iota(r.vertex_source.begin(), r.vertex_source.end(), 0u);
  r.face_source.resize(mesh.triangle_count());
  std::iota(r.face_source.begin(), r.face_source.end(), 0u);
  r.counts.input_vertices = r.counts.output_vertices = mesh.vertex_count();
  r.counts.input_triangles = r.counts.output_triangles = mesh.triangle_count();
  r.mesh = std::move(mesh);
  return r;
}

std::string summary(const RepairCounts& c) {
  std::string s;
  auto add = [&](size_t n, const char* what) {
    if (n) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(c.welded_vertices, "vertices welded");
  add(c.repeated_vertex_faces, "repeated-vertex faces removed");
  add(c.zero_area_faces, "zero-area faces removed");
  add(c.duplicate_faces, "duplicate faces removed");
  add(c.non_manifold_edges, "non-manifold edges cut");
  add(c.non_orientable_cuts, "edges cut to orient");
  add(c.split_vertices, "vertices split");
  add(c.flipped_faces, "faces flipped");
  add(c.unused_vertices, "unused vertices dropped");
  return s;
}

} // namespace

RepairedMesh prepare_surface(const Host& host, delone_mesh input, const nlohmann::json& params,
                             const std::string& op) {
  SurfaceMesh mesh = host.read(input);
  if (mesh.triangle_count() == 0)
    throw PluginError(DELONE_ERROR_BAD_INPUT, op + " needs a triangle mesh; the input has no triangles");
  const std::string mode = params.value("repair", std::string("auto"));
  if (mode == "none") {
    const Topology t = compute_topology(mesh);
    size_t zero_area = 0;
    for (size_t f = 0; f < mesh.triangle_count(); ++f) {
      const auto v = mesh.triangle(f);
      zero_area += triangle_area(mesh.vertex(v[0]), mesh.vertex(v[1]), mesh.vertex(v[2])) == 0;
    }
    std::string problems;
    auto add = [&](size_t n, const char* what) {
      if (n) problems += (problems.empty() ? "" : ", ") + std::to_string(n) + " " + what;
    };
    add(t.degenerate_faces, "faces with a repeated vertex");
    add(zero_area, "zero-area faces");
    add(t.non_manifold_edges, "non-manifold edges");
    add(t.non_manifold_vertices, "non-manifold vertices");
    if (!t.consistently_oriented)
      problems += (problems.empty() ? "" : ", ") + std::string("inconsistent winding");
    if (!problems.empty())
      throw PluginError(DELONE_ERROR_BAD_INPUT, op + ": the input is not a clean 2-manifold (" + problems +
                                                    "); set repair=auto or run mesh.repair");
    return as_given(std::move(mesh));
  }
  RepairedMesh r = repair_mesh(mesh, RepairOptions{});
  if (r.mesh.triangle_count() == 0)
    throw PluginError(DELONE_ERROR_BAD_INPUT,
                      op + ": no triangle is left after repair (" + summary(r.counts) + ")");
  if (r.counts.changed()) host.log(DELONE_LOG_INFO, op + ": repaired the input: " + summary(r.counts));
  host.report({{"input_repair", r.counts.to_json()}});
  return r;
}

void check_guarantee(const Host& host, const nlohmann::json& params, bool holds, const std::string& problem) {
  if (holds) return;
  if (params.value("allow_partial", false)) {
    host.log(DELONE_LOG_WARNING, problem + " (allow_partial: the output is written anyway)");
    return;
  }
  throw PluginError(DELONE_ERROR_OPERATION_FAILED,
                    problem + "; nothing was written (allow_partial=true writes it anyway)");
}

} // namespace delone
