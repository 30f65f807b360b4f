#include "mesh_parameters.hpp"

#include <delone_common/parameter_table.hpp>

namespace delone::surface {
namespace {

using P = SurfaceParameters;

// What is meshed: the input mesh, or an implicit surface (named or an expression) in its ball.
ParameterTable<P> domain_rows() {
  return {
      {.key = "domain",
       .member = &P::domain,
       .title = "Domain",
       .description =
           "mesh: the input mesh (closed, or open with its boundaries kept); implicit: a surface or "
           "an expression; image: a 3D image; points: a point set.",
       .choices = "mesh|implicit|image|points"},
      {.key = "surface",
       .member = &P::surface,
       .title = "Implicit surface",
       .description =
           "domain implicit without an expression: a unit sphere, a torus, an ellipsoid, a genus-3 "
           "surface or a trefoil tube.",
       .choices = "sphere|torus|ellipsoid|genus3|trefoil"},
      {.key = "expression",
       .member = &P::expression,
       .title = "Expression f(x, y, z)",
       .description =
           "domain implicit: the surface f = 0, f < 0 inside (muparser, e.g. x^2 + y^2 + z^2 - 1), "
           "within the bounding ball."},
      {.key = "bounding_centre",
       .member = &P::bounding_centre,
       .title = "Bounding ball centre",
       .description = "With an expression: the centre of a ball containing the surface.",
       .length = 3},
      {.key = "bounding_radius",
       .member = &P::bounding_radius,
       .title = "Bounding ball radius",
       .description = "With an expression: the radius of a ball containing the surface.",
       .minimum = 0,
       .maximum = 1e12,
       .exclusive_minimum = true},
  };
}

// domain image: the 3D image and its isovalue.
ParameterTable<P> image_rows() {
  return {
      {.key = "image",
       .member = &P::image,
       .title = "3D image",
       .description = "domain image: a .nrrd / .nhdr (NRRD) or .vdb (OpenVDB float grid) file, trilinearly "
                      "interpolated."},
      {.key = "grid",
       .member = &P::grid,
       .title = "OpenVDB grid",
       .description = "With a .vdb image: the grid's name (default: the first float grid).",
       .advanced = true},
      {.key = "iso",
       .member = &P::iso,
       .title = "Iso value",
       .description = "domain image: the level of the surface."},
      {.key = "inside",
       .member = &P::inside,
       .title = "Inside",
       .description = "domain image: which values are inside; auto: below for OpenVDB level sets, above "
                      "otherwise (densities).",
       .choices = "auto|above|below"},
  };
}

// domain points: the surface a point set samples.
ParameterTable<P> point_rows() {
  return {
      {.key = "method",
       .member = &P::method,
       .title = "Point set surface",
       .description = "domain points: implicit (tangent planes blended by a partition of unity) or "
                      "distance_to_measure (robust to outliers).",
       .choices = "implicit|distance_to_measure"},
      {.key = "k",
       .member = &P::k,
       .title = "Neighbours",
       .description = "method implicit: points in each partition-of-unity neighbourhood.",
       .minimum = 2,
       .maximum = 256,
       .advanced = true},
      {.key = "mass",
       .member = &P::mass,
       .title = "Mass m0",
       .description = "method distance_to_measure: the fraction of the points each evaluation averages over.",
       .minimum = 0,
       .maximum = 1,
       .exclusive_minimum = true},
      {.key = "level",
       .member = &P::level,
       .title = "Level",
       .description =
           "method distance_to_measure: the offset distance over the diagonal; 0: twice the median "
           "distance to the measure.",
       .minimum = 0,
       .maximum = 1,
       .unit = "diagonal"},
  };
}

// The refinement criteria and its limits.
ParameterTable<P> criteria_rows() {
  return {
      {.key = "angle",
       .member = &P::angle,
       .title = "Minimum angle (degrees)",
       .description = "Facets with a smaller angle are refined; at most 30 so refinement terminates.",
       .minimum = 1,
       .maximum = 30},
      {.key = "size",
       .member = &P::size,
       .title = "Size",
       .description =
           "Largest surface Delaunay ball radius, over the diagonal (mesh, points) or the bounding "
           "ball's diameter (implicit, image).",
       .minimum = 0,
       .maximum = 10,
       .exclusive_minimum = true,
       .unit = "diagonal"},
      {.key = "size_attribute",
       .member = &P::size_attribute,
       .title = "Sizing attribute",
       .description = "domain mesh: a per-vertex float attribute giving the largest ball radius in model "
                      "units; the smaller of it and size applies."},
      {.key = "size_expression",
       .member = &P::size_expression,
       .title = "Sizing expression",
       .description =
           "A sizing field s(x, y, z) in model units (muparser), for every domain; the smaller of it "
           "and size applies."},
      {.key = "distance",
       .member = &P::distance,
       .title = "Distance",
       .description = "Largest distance between a facet's circumcentre and its surface Delaunay ball centre, "
                      "relative like size.",
       .minimum = 0,
       .maximum = 10,
       .exclusive_minimum = true,
       .unit = "diagonal"},
      {.key = "max_vertices",
       .member = &P::max_vertices,
       .title = "Vertex limit",
       .description = "Refinement stops here and reports not converged.",
       .minimum = 4,
       .maximum = 50000000,
       .advanced = true},
      {.key = "hausdorff_samples",
       .member = &P::hausdorff_samples,
       .title = "Hausdorff samples",
       .description =
           "domain mesh: samples per side of the reported Hausdorff distance to the input; 0 skips "
           "it.",
       .minimum = 0,
       .maximum = 100000000,
       .advanced = true},
  };
}

// What is protected, and the manifold phase.
ParameterTable<P> feature_rows() {
  return {
      {.key = "feature_angle",
       .member = &P::feature_angle,
       .title = "Feature angle (degrees)",
       .description =
           "domain mesh: edges whose faces' normals differ by more are creases, protected with their "
           "corners; 0: none (CGAL uses 60).",
       .minimum = 0,
       .maximum = 180},
      {.key = "feature_polylines",
       .member = &P::feature_polylines,
       .title = "Feature polylines",
       .description = "Curves on the surface to protect too, each a list of [x, y, z] points in model units "
                      "(closed when its last point is its first).",
       .item_schema = R"({"type": "array", "minItems": 2,
                          "items": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3}})"},
      {.key = "manifold",
       .member = &P::manifold,
       .title = "Manifold",
       .description = "Also refine facets on boundary or non-manifold edges until the output is a closed "
                      "2-manifold."},
  };
}

const ParameterTable<P>& table() {
  static const ParameterTable<P> rows =
      concatenate({domain_rows(), image_rows(), point_rows(), criteria_rows(), feature_rows()});
  return rows;
}

} // namespace

nlohmann::json surface_schema() {
  return parameter_schema("Surface mesh (restricted Delaunay)", table());
}

SurfaceParameters read_surface_parameters(const nlohmann::json& values) {
  return read_parameters(table(), values);
}

} // namespace delone::surface
