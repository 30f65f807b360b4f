// surface.mesh: restricted Delaunay refinement of a closed mesh (Embree oracle) or a named
// implicit surface (bipolar oracle), with the guarantees measured in the report.
#include "domains.hpp"

#include <delone_common/mesh_topology.hpp>
#include <delone_common/surface_sampling.hpp>
#include <delone_common/triangle_quality.hpp>

#include <cmath>

namespace delone::surface {
namespace {

constexpr const char* kSchema = R"json({
  "type": "object",
  "title": "Surface mesh (restricted Delaunay)",
  "properties": {
    "domain": {"type": "string", "enum": ["mesh", "implicit"], "default": "mesh",
      "title": "Domain", "description": "mesh: the input, a closed triangle mesh; implicit: a named implicit surface (no input needed)."},
    "surface": {"type": "string", "enum": ["sphere", "torus", "ellipsoid", "genus3"], "default": "sphere",
      "title": "Implicit surface", "description": "With domain = implicit: the unit sphere, a torus (R 1, r 0.4), an ellipsoid (2, 1, 0.5), a genus-3 surface."},
    "angle": {"type": "number", "default": 30, "minimum": 1, "maximum": 30,
      "title": "Minimum angle (degrees)", "description": "Facets with a smaller angle are refined; at most 30 so refinement terminates."},
    "size": {"type": "number", "default": 0.05, "exclusiveMinimum": 0, "maximum": 10,
      "title": "Size", "description": "Largest surface Delaunay ball radius, relative to the bounding-box diagonal (domain ball diameter for implicits)."},
    "distance": {"type": "number", "default": 0.005, "exclusiveMinimum": 0, "maximum": 10,
      "title": "Distance", "description": "Largest distance between a facet's circumcentre and its surface Delaunay ball centre, relative like size."},
    "max_vertices": {"type": "integer", "default": 1000000, "minimum": 4, "maximum": 50000000,
      "title": "Vertex limit", "description": "Refinement stops here and reports not converged."},
    "manifold": {"type": "boolean", "default": true,
      "title": "Manifold", "description": "Also refine facets on boundary or non-manifold edges until the output is a closed 2-manifold."}
  }
})json";

delone_status run(delone_context* ctx, const char* params_json, const delone_mesh* inputs, size_t input_count,
                  delone_mesh* output) {
  return run_operation(services, ctx, params_json, [&](Host& host, const nlohmann::json& p) {
    const std::string kind = p["domain"];
    std::unique_ptr<SurfaceDomain> domain;
    {
      StageTimer t(host, "initialise");
      if (kind == "mesh") {
        if (input_count < 1 || services->mesh_triangle_count(inputs[0]) == 0)
          throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                            "surface.mesh with domain 'mesh' needs a closed triangle mesh as input");
        domain = make_mesh_domain(host, inputs[0], 24);
      } else {
        domain = make_implicit_domain(named_implicit(p["surface"]));
      }
    }
    const double scale = 2 * domain->radius() / 1.05; // the bounding-box diagonal (ball diameter)
    RefinementCriteria c;
    c.angle_degrees = p["angle"];
    c.size = p["size"].get<double>() * scale;
    c.distance = p["distance"].get<double>() * scale;
    c.max_points = p["max_vertices"];
    // Below a tenth of the size bound the angle bound is not enforced: a mesh input's creases
    // would otherwise make it cascade (the report's min_angle shows what remains).
    if (kind == "mesh") c.angle_min_radius = 0.1 * c.size;
    c.manifold = p["manifold"];
    host.progress(0, "refine");
    RefinementResult r;
    {
      StageTimer t(host, "refine");
      r = refine_restricted_delaunay(*domain, c, [&](double f) { host.progress(0.9 * f, "refine"); });
    }
    if (r.mesh.triangle_count() == 0)
      throw PluginError(DELONE_ERROR_OPERATION_FAILED,
                        "surface.mesh found no restricted facet (is the surface inside its domain?)");
    const Topology t = compute_topology(r.mesh);
    const QualitySummary q = summarize_quality(r.mesh);
    nlohmann::json report = {
        {"domain", kind},
        {"vertices", r.mesh.vertex_count()},
        {"triangles", r.mesh.triangle_count()},
        {"delaunay_vertices", r.points},
        {"refinement_steps", r.steps},
        {"manifold_steps", r.manifold_steps},
        {"converged", r.converged},
        {"min_angle", q.min_angle},
        {"angle_bound", c.angle_degrees},
        {"max_ball_radius", r.max_radius},
        {"size_bound", c.size},
        {"max_centre_distance", r.max_distance},
        {"distance_bound", c.distance},
        {"closed", t.closed()},
        {"manifold", t.manifold()},
        {"components", t.components},
        {"genus", t.genus >= 0 ? nlohmann::json(t.genus) : nlohmann::json(nullptr)},
    };
    if (kind == "implicit") {
      // Distance of the facets to the surface, to first order: |f| / |grad f| at facet samples.
      const ImplicitFunction f = named_implicit(p["surface"]);
      const std::vector<double> s = sample_surface(r.mesh, 20000, 1);
      double worst = 0;
      for (size_t i = 0; i < s.size(); i += 3) {
        const Vec3 x = {s[i], s[i + 1], s[i + 2]};
        const double h = 1e-6 * scale;
        const Vec3 g = {(f.f(add(x, {h, 0, 0})) - f.f(add(x, {-h, 0, 0}))) / (2 * h),
                        (f.f(add(x, {0, h, 0})) - f.f(add(x, {0, -h, 0}))) / (2 * h),
                        (f.f(add(x, {0, 0, h})) - f.f(add(x, {0, 0, -h}))) / (2 * h)};
        worst = std::max(worst, std::abs(f.f(x)) / std::max(norm(g), 1e-300));
      }
      report["max_distance_to_surface"] = worst;
    }
    host.report({{"surface", report}});
    *output = host.create(r.mesh);
    host.progress(1, "done");
  });
}

} // namespace

const delone_operation_desc mesh_operation = {
    sizeof(delone_operation_desc),
    "surface.mesh",
    "Surface mesh (restricted Delaunay)",
    "Meshes a surface by Delaunay refinement of its restricted Delaunay triangulation (Boissonnat-Oudot): "
    "facets "
    "whose smallest angle, surface Delaunay ball radius or centre distance exceed the bounds are refined by "
    "inserting "
    "the ball's centre, then facets at boundary or non-manifold edges, so the output is a closed 2-manifold. "
    "Domains: "
    "a closed triangle mesh (Embree oracle) or a named implicit surface (bipolar oracle).",
    kSchema,
    DELONE_OP_CONCURRENT | DELONE_OP_PRODUCES_MESH,
    0,
    1,
    run};

} // namespace delone::surface
