#include "hausdorff_parameters.hpp"

#include <delone_common/parameter_table.hpp>

namespace delone::measure {
namespace {

using P = HausdorffParameters;

const ParameterTable<P>& table() {
  static const ParameterTable<P> rows = {
      {.key = "reference",
       .member = &P::reference,
       .title = "Reference mesh",
       .description = "Path of mesh B when the run is given only mesh A (a second input takes precedence)."},
      {.key = "samples",
       .member = &P::samples,
       .title = "Samples per mesh",
       .description = "Area-uniform random samples on each mesh, in addition to its vertices.",
       .minimum = 0,
       .maximum = 100000000},
      {.key = "seed",
       .member = &P::seed,
       .title = "Seed",
       .description = "Seed of the sampling; the same seed gives the same result.",
       .minimum = 0,
       .maximum = 4294967295.0,
       .advanced = true},
  };
  return rows;
}

} // namespace

nlohmann::json hausdorff_schema() {
  return parameter_schema("Hausdorff distance", table());
}

HausdorffParameters read_hausdorff_parameters(const nlohmann::json& values) {
  return read_parameters(table(), values);
}

} // namespace delone::measure
