#include "fit_parameters.hpp"

#include <delone_common/parameter_table.hpp>

namespace delone::voronoi {
namespace {

using P = FitParameters;

// The distance graph to fit (the plane's, or over a surface's vertex ids).
ParameterTable<P> graph_rows() {
  return {
      {.key = "graph",
       .member = &P::graph,
       .title = "Distance graph edges",
       .description = "Edges [a, b, L]: point indices and target lengths (with graph_points).",
       .item_schema = R"({"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3})"},
      {.key = "graph_points",
       .member = &P::graph_points,
       .title = "Distance graph points",
       .description = "The graph's points [u, v], in [0, 1]^2.",
       .item_schema = R"({"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2})"},
      {.key = "graph_file",
       .member = &P::graph_file,
       .title = "Distance graph file",
       .description =
           "A JSON file {\"points\": [[u, v], ...], \"edges\": [[a, b, L], ...]} (instead of graph and "
           "graph_points)."},
  };
}

// The fit: the embedding's dimension, the spline map on the plane, the solver.
ParameterTable<P> spline_rows() {
  return {
      {.key = "dimension",
       .member = &P::dimension,
       .title = "Dimension m",
       .description = "Dimension of the embedding: two linear coordinates and m - 2 cubic B-spline ones.",
       .minimum = 3,
       .maximum = 18},
      {.key = "control",
       .member = &P::control,
       .title = "Control points",
       .description = "Control points per direction of each spline coordinate.",
       .minimum = 4,
       .maximum = 32},
      {.key = "c1",
       .member = &P::c1,
       .title = "Linear factor c1",
       .description = "x1 = c1 u (with x2 = c2 v: the embedding is injective).",
       .minimum = 0,
       .maximum = 1000,
       .exclusive_minimum = true},
      {.key = "c2",
       .member = &P::c2,
       .title = "Linear factor c2",
       .description = "x2 = c2 v.",
       .minimum = 0,
       .maximum = 1000,
       .exclusive_minimum = true},
      {.key = "tikhonov",
       .member = &P::tikhonov,
       .title = "Tikhonov weight",
       .description = "w in each Gauss-Newton step's w |c - c0|^2 (raised where a step would not lower the "
                      "error).",
       .minimum = 0,
       .maximum = 1000,
       .exclusive_minimum = true,
       .advanced = true},
      {.key = "iterations",
       .member = &P::iterations,
       .title = "Iterations",
       .description = "Gauss-Newton steps at most, per start.",
       .minimum = 1,
       .maximum = 100000,
       .advanced = true},
      {.key = "starts",
       .member = &P::starts,
       .title = "Starts",
       .description = "Random starts (spline coefficients uniform in [-0.1, 0.1]); the best fit is kept.",
       .minimum = 1,
       .maximum = 1000,
       .advanced = true},
      {.key = "seed",
       .member = &P::seed,
       .title = "Seed",
       .description = "Seed of the starts.",
       .minimum = 0,
       .maximum = 4294967295.0,
       .advanced = true},
      {.key = "resolution",
       .member = &P::resolution,
       .title = "Square resolution",
       .description = "The output square is a resolution x resolution grid of triangle pairs.",
       .minimum = 2,
       .maximum = 2048},
  };
}

// On a surface: target lengths from a density, and the position's weight.
ParameterTable<P> surface_rows() {
  return {
      {.key = "length_attribute",
       .member = &P::length_attribute,
       .title = "Length density attribute",
       .description = "With a surface and no graph: a float vertex attribute rho; an edge's target length is "
                      "its length times its ends' mean rho."},
      {.key = "position_scale",
       .member = &P::position_scale,
       .title = "Position scale",
       .description =
           "With a surface input: s in x(p) = (s p, y(p)); the fitted fields y add to s times each "
           "edge's length.",
       .minimum = 0,
       .maximum = 1000},
  };
}

const ParameterTable<P>& table() {
  static const ParameterTable<P> rows = concatenate({graph_rows(), spline_rows(), surface_rows()});
  return rows;
}

} // namespace

nlohmann::json fit_schema() {
  return parameter_schema("Fit an SEG embedding", table());
}

FitParameters read_fit_parameters(const nlohmann::json& values) {
  return read_parameters(table(), values);
}

} // namespace delone::voronoi
