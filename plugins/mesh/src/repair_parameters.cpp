#include "repair_parameters.hpp"

#include <delone_common/parameter_table.hpp>

namespace delone::mesh {
namespace {

using P = RepairParameters;

const ParameterTable<P>& table() {
  static const ParameterTable<P> rows = {
      {.key = "weld",
       .member = &P::weld,
       .title = "Weld vertices",
       .description = "Vertices at one position (or within weld_tolerance) become one."},
      {.key = "weld_tolerance",
       .member = &P::weld_tolerance,
       .title = "Weld tolerance",
       .description = "Largest distance welded, as a fraction of the bounding-box diagonal; 0: identical "
                      "positions only.",
       .minimum = 0,
       .maximum = 0.01,
       .unit = "diagonal"},
      {.key = "remove_zero_area",
       .member = &P::remove_zero_area,
       .title = "Remove zero-area faces",
       .description =
           "Faces with three collinear corners go; the face across their long edge is split, so the "
           "surface stays closed."},
      {.key = "split_non_manifold",
       .member = &P::split_non_manifold,
       .title = "Split non-manifold parts",
       .description = "Edges of three or more faces are cut (the best-matched pair stays joined); pinched "
                      "vertices get one copy per fan."},
      {.key = "orient",
       .member = &P::orient,
       .title = "Orient faces",
       .description = "Neighbours agree; closed components face outward, open ones keep the winding most of "
                      "their faces had."},
      {.key = "fill_holes",
       .member = &P::fill_holes,
       .title = "Fill holes up to (edges)",
       .description = "Boundary loops of at most this many edges are filled by a refined, faired "
                      "triangulation; 0: none.",
       .minimum = 0,
       .maximum = 100000},
      {.key = "seams",
       .member = &P::seams,
       .title = "Attribute seams",
       .description =
           "keep: a welded vertex whose sides differ in UVs, colours or normals stays one copy per "
           "side; merge: one vertex, the first side's values.",
       .choices = "keep|merge"},
  };
  return rows;
}

} // namespace

nlohmann::json repair_schema() {
  return parameter_schema("Repair mesh", table());
}

RepairParameters read_repair_parameters(const nlohmann::json& values) {
  return read_parameters(table(), values);
}

} // namespace delone::mesh
