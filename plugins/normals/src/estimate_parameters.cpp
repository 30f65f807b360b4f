#include "estimate_parameters.hpp"

#include <delone_common/parameter_table.hpp>

namespace delone::normals {
namespace {

using P = EstimateParameters;

const ParameterTable<P>& table() {
  static const ParameterTable<P> rows = {
      {.key = "method",
       .member = &P::method,
       .title = "Method",
       .description =
           "adaptive (k chosen from the data), pca, jet, poles, robust or vcm for points and vertices; "
           "faces from triangles. auto: faces for meshes, adaptive for points.",
       // New choices go last: MeshLab scripts store an enum as its index.
       .choices = "auto|pca|jet|poles|robust|vcm|faces|adaptive"},
      {.key = "k",
       .member = &P::k,
       .title = "Neighbours",
       .description = "Number of nearest neighbours besides the point itself (as CGAL counts them).",
       .minimum = 3,
       .maximum = 512},
      {.key = "max_k",
       .member = &P::max_k,
       .title = "Largest neighbourhood",
       .description = "method adaptive: the most neighbours it may choose; 0: 64 up to 250k points, "
                      "falling to 32 at a million (where larger queries cost more than the fit gains).",
       .minimum = 0,
       .maximum = 512,
       .advanced = true},
      {.key = "radius",
       .member = &P::radius,
       .title = "Radius",
       .description =
           "Above 0: only neighbours this close count (at most k, at least 6); 0 uses the k nearest.",
       .minimum = 0,
       .unit = "length"},
      {.key = "jet_degree",
       .member = &P::jet_degree,
       .title = "Jet degree",
       .description = "Degree of the polynomial fitted by the jet method.",
       .minimum = 1,
       .maximum = 4},
      {.key = "iterations",
       .member = &P::iterations,
       .title = "Robust iterations",
       .description = "Reweighting passes of the robust method.",
       .minimum = 0,
       .maximum = 20,
       .advanced = true},
      {.key = "vcm_offset",
       .member = &P::vcm_offset,
       .title = "VCM offset radius (spacings)",
       .description =
           "method vcm: the ball each Voronoi cell is cut to, in average spacings (to the 6 nearest, "
           "as CGAL measures them); about the smallest feature size.",
       .minimum = 0.1,
       .maximum = 100},
      {.key = "vcm_convolution",
       .member = &P::vcm_convolution,
       .title = "VCM convolution radius (spacings)",
       .description =
           "method vcm: the cells of the points this close are summed, in average spacings; about the "
           "noise's amplitude; 0 keeps each point's own cell.",
       .minimum = 0,
       .maximum = 100},
      {.key = "dtm_k",
       .member = &P::dtm_k,
       .title = "VCM distance-to-measure neighbours",
       .description = "method vcm: above 0, cells of the distance to the measure of this many nearest points "
                      "(robust to noise); 0, the points' cells (as CGAL's vcm_estimate_normals).",
       .minimum = 0,
       .maximum = 512},
      {.key = "orientation",
       .member = &P::orientation,
       .title = "Orientation",
       .description =
           "mst (Hoppe), towards the viewpoint, outward of a closed mesh, or none; auto: outward for "
           "closed meshes, the winding for open ones, mst for points.",
       .choices = "auto|mst|viewpoint|outward|none"},
      {.key = "viewpoint",
       .member = &P::viewpoint,
       .title = "Viewpoint",
       .description = "Scanner position for orientation viewpoint; with mst, each component's seed faces it.",
       .length = 3},
      {.key = "weighting",
       .member = &P::weighting,
       .title = "Face weighting",
       .description = "How the faces around a vertex are weighted (method faces).",
       .choices = "angle|area|uniform"},
      {.key = "feature_angle",
       .member = &P::feature_angle,
       .title = "Feature angle (degrees)",
       .description =
           "method faces: split vertices where adjacent faces differ by more; 0 keeps one normal per "
           "vertex.",
       .minimum = 0,
       .maximum = 180},
      {.key = "reference",
       .member = &P::reference,
       .title = "Reference attribute",
       .description =
           "A float x3 vertex attribute the report compares the estimate with, if the input has it.",
       .advanced = true},
  };
  return rows;
}

} // namespace

nlohmann::json estimate_schema() {
  return parameter_schema("Estimate normals", table());
}

EstimateParameters read_estimate_parameters(const nlohmann::json& values) {
  return read_parameters(table(), values);
}

} // namespace delone::normals
