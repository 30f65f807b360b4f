#include "diagram_parameters.hpp"

#include <delone_common/parameter_table.hpp>

namespace delone::voronoi {
namespace {

using P = DiagramParameters;

// The metric, the sites (given or sampled) and the orphans' repair.
ParameterTable<P> site_rows() {
  return {
      {.key = "metric",
       .member = &P::metric,
       .title = "Metric",
       .description = "Geodesic (euclidean, curvature, isophotic, riemannian), per-site tensors "
                      "(labelle_shewchuk) or an SEG embedding's distance (seg).",
       .choices = "euclidean|curvature|isophotic|riemannian|labelle_shewchuk|seg"},
      {.key = "sites",
       .member = &P::sites,
       .title = "Site vertices",
       .description =
           "Vertex ids to use as sites; empty: the second input's points (at their nearest vertices), "
           "else site_count sampled.",
       .item_schema = R"({"type": "integer", "minimum": 0})"},
      {.key = "site_count",
       .member = &P::site_count,
       .title = "Sites",
       .description = "Sites sampled when none are given.",
       .minimum = 1,
       .maximum = 10000000},
      {.key = "sampling",
       .member = &P::sampling,
       .title = "Site sampling",
       .description =
           "enet: greedy farthest-point (Gonzalez) in geodesic arc length; uniform: random by area.",
       .choices = "enet|uniform"},
      {.key = "seed",
       .member = &P::seed,
       .title = "Seed",
       .description = "The sampling's seed; the same seed gives the same sites.",
       .minimum = 0,
       .maximum = 4294967295.0,
       .advanced = true},
      {.key = "repair_orphans",
       .member = &P::repair_orphans,
       .title = "Repair orphans",
       .description =
           "Add a site in every orphan (a cell's piece away from its site) until none remain; fail "
           "if some remain after repair_rounds."},
      {.key = "repair_rounds",
       .member = &P::repair_rounds,
       .title = "Repair rounds",
       .description = "Rounds of orphan repair.",
       .minimum = 1,
       .maximum = 1000,
       .advanced = true},
  };
}

// The surface the cells are computed on, and the metric's scales.
ParameterTable<P> surface_rows() {
  return {
      {.key = "resolution",
       .member = &P::resolution,
       .title = "Resolution",
       .description =
           "Geodesic metrics: the fine sampling's edges are at most the sites' spacing over this, in "
           "the metric.",
       .minimum = 1,
       .maximum = 64,
       .advanced = true},
      {.key = "max_samples",
       .member = &P::max_samples,
       .title = "Sample limit",
       .description = "Geodesic metrics: most vertices of the fine sampling.",
       .minimum = 1000,
       .maximum = 200000000,
       .advanced = true},
      {.key = "delta",
       .member = &P::delta,
       .title = "Delta",
       .description =
           "curvature, riemannian, labelle_shewchuk: the convexification delta over the bounding-box "
           "diagonal.",
       .minimum = 0,
       .maximum = 1000000,
       .exclusive_minimum = true},
      isophotic_scale_parameter<P>(&P::isophotic_scale),
      {.key = "max_anisotropy",
       .member = &P::max_anisotropy,
       .title = "Maximum anisotropy",
       .description = "Largest stretch of a tensor's unit disk; 0: 10 for riemannian and labelle_shewchuk, 2 "
                      "for curvature and isophotic.",
       .minimum = 0,
       .maximum = 100},
      {.key = "boundary_refinement",
       .member = &P::boundary_refinement,
       .title = "Boundary refinement",
       .description =
           "labelle_shewchuk, seg: times the edges crossing a cell boundary are halved, so thin parts "
           "of cells are caught.",
       .minimum = 0,
       .maximum = 8,
       .advanced = true},
      {.key = "curvature_neighbors",
       .member = &P::curvature_neighbors,
       .title = "Curvature neighbours",
       .description = "Nearest vertices in each jet fit (the curvature tensors).",
       .minimum = 8,
       .maximum = 256,
       .advanced = true},
  };
}

const ParameterTable<P>& table() {
  static const ParameterTable<P> rows = concatenate({site_rows(), surface_rows()});
  return rows;
}

} // namespace

nlohmann::json diagram_schema() {
  return parameter_schema("Voronoi diagram", table());
}

DiagramParameters read_diagram_parameters(const nlohmann::json& values) {
  return read_parameters(table(), values);
}

} // namespace delone::voronoi
