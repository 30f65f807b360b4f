#include "enet_parameters.hpp"

#include <delone_common/parameter_table.hpp>

namespace delone::remesh {
namespace {

using P = EnetParameters;

// The net: its metric and how many sites (a count or a covering radius).
ParameterTable<P> net_rows() {
  return {
      {.key = "metric",
       .member = &P::metric_name,
       .title = "Metric",
       .description = "What distance the net is even in: curvature spends vertices where the surface bends; "
                      "anisotropic and seg stretch triangles (no angle bound).",
       .choices = "euclidean|curvature|isophotic|graded|anisotropic|seg"},
      {.key = "vertices",
       .member = &P::vertices,
       .title = "Vertices",
       .description = "Target vertex count (repairs may add a few); ignored when epsilon is above 0.",
       .minimum = 4,
       .maximum = 50000000},
      {.key = "epsilon",
       .member = &P::epsilon,
       .title = "Epsilon",
       .description = "Target covering radius in the metric's units; 0 uses the vertex count.",
       .minimum = 0},
      {.key = "delta",
       .member = &P::delta,
       .title = "Delta",
       .description =
           "curvature: the convexification delta over the diagonal; larger spends more vertices on "
           "flat parts.",
       .minimum = 0,
       .maximum = 1000000,
       .exclusive_minimum = true},
      isophotic_scale_parameter<P>(&P::isophotic_scale),
      {.key = "max_anisotropy",
       .member = &P::max_anisotropy,
       .title = "Maximum anisotropy",
       .description = "Largest stretch of the metric's unit disk (1: isotropic); 0: 2, or 6 for anisotropic "
                      "and seg.",
       .minimum = 0,
       .maximum = 100},
      {.key = "seed",
       .member = &P::seed,
       .title = "Seed",
       .description = "Picks the first site; the same seed gives the same output.",
       .minimum = 0,
       .maximum = 4294967295.0,
       .advanced = true},
  };
}

// The fine sampling distances are measured on, and what it keeps.
ParameterTable<P> fine_surface_rows() {
  return {
      {.key = "resolution",
       .member = &P::resolution,
       .title = "Resolution",
       .description = "Fine sampling edges at most epsilon / resolution in the metric; 0: automatic (3, or 2 "
                      "on dense inputs).",
       .minimum = 0,
       .maximum = 64,
       .advanced = true},
      {.key = "max_samples",
       .member = &P::max_samples,
       .title = "Sample limit",
       .description = "Most vertices of the fine sampling (the report says when it was reached).",
       .minimum = 1000,
       .maximum = 200000000,
       .advanced = true},
      {.key = "preserve_boundary",
       .member = &P::preserve_boundary,
       .title = "Preserve boundary",
       .description = "Sample boundary loops along themselves, so the output keeps the input's boundary."},
      {.key = "feature_angle",
       .member = &P::feature_angle,
       .title = "Feature angle (degrees)",
       .description = "Creases whose faces' normals differ by more are kept as constraints; 0 keeps none.",
       .minimum = 0,
       .maximum = 180},
      {.key = "subdivision",
       .member = &P::subdivision,
       .title = "Subdivision",
       .description = "catmark or loop: the input is a control cage, remeshed on its limit surface "
                      "(OpenSubdiv).",
       .choices = "none|catmark|loop"},
      {.key = "curvature_neighbors",
       .member = &P::curvature_neighbors,
       .title = "Curvature neighbours",
       .description = "Nearest vertices in each curvature jet fit.",
       .minimum = 8,
       .maximum = 256,
       .advanced = true},
  };
}

// What improves the net and its dual after the greedy sampling, and the report.
ParameterTable<P> improvement_rows() {
  return {
      {.key = "repair_rounds",
       .member = &P::repair_rounds,
       .title = "Repair rounds",
       .description = "Rounds of site insertion that remove orphans and non-manifold parts of the dual.",
       .minimum = 0,
       .maximum = 10000,
       .advanced = true},
      {.key = "adapt",
       .member = &P::adapt,
       .title = "Error-driven sites",
       .description = "Place error_share of the vertex count where the net approximates worst; off: the pure "
                      "greedy net."},
      {.key = "error_share",
       .member = &P::error_share,
       .title = "Error share",
       .description = "With adapt: the share of the vertex count placed by error.",
       .minimum = 0,
       .maximum = 0.5,
       .advanced = true},
      {.key = "smoothing",
       .member = &P::smoothing,
       .title = "Lloyd steps",
       .description =
           "Steps moving each greedy site to its cell's centroid (rounder cells); 0: the greedy net "
           "as is.",
       .minimum = 0,
       .maximum = 50},
      {.key = "flip_angle",
       .member = &P::flip_angle,
       .title = "Flip angle (degrees)",
       .description = "Flip edges between faces this close to coplanar where that raises the smallest angle; "
                      "0: none.",
       .minimum = 0,
       .maximum = 60},
      {.key = "min_angle",
       .member = &P::min_angle,
       .title = "Minimum angle (degrees)",
       .description =
           "Triangles with a smaller angle are repaired by local operations; input corners sharper "
           "than it are exempt; 0: none.",
       .minimum = 0,
       .maximum = 35},
      {.key = "fit",
       .member = &P::fit,
       .title = "Fit vertices",
       .description = "Move vertices along their normals so the output lies on both sides of the input "
                      "(about half the chordal error)."},
      {.key = "hausdorff_samples",
       .member = &P::hausdorff_samples,
       .title = "Hausdorff samples",
       .description = "Samples per mesh for the reported Hausdorff distance; 0: not measured.",
       .minimum = 0,
       .maximum = 100000000,
       .advanced = true},
  };
}

const ParameterTable<P>& table() {
  static const ParameterTable<P> rows = concatenate({net_rows(), fine_surface_rows(), improvement_rows()});
  return rows;
}

} // namespace

nlohmann::json enet_schema() {
  return parameter_schema("Epsilon-net remesh", table());
}

EnetParameters read_enet_parameters(const nlohmann::json& values) {
  return read_parameters(table(), values);
}

} // namespace delone::remesh
