// measure.hausdorff: the two one-sided Hausdorff distances between meshes A and B, each the
// maximum over a dense sampling of one mesh (its vertices plus area-uniform samples) of the
// distance to the other, found by the oracle's exact closest-point query.
#include "hausdorff_parameters.hpp"
#include "operations.hpp"

#include <delone_common/hausdorff_distance.hpp>
#include <delone_common/input_repair.hpp>

#include <algorithm>
#include <cmath>

namespace delone::measure {
namespace {

delone_status run(delone_context* ctx, const char* params_json, const delone_mesh* inputs, size_t input_count,
                  delone_mesh*) {
  return run_operation(services, ctx, params_json, [&](Host& host, const nlohmann::json& params) {
    const HausdorffParameters p = read_hausdorff_parameters(params);
    StageTimer timer(host, "hausdorff");
    delone_mesh a = inputs[0];
    delone_mesh b = input_count > 1 ? inputs[1] : nullptr;
    delone_mesh owned = nullptr;
    if (!b) {
      const std::string& ref = p.reference;
      if (ref.empty())
        throw PluginError(
            DELONE_ERROR_INVALID_ARGUMENT,
            "measure.hausdorff needs a second mesh: a second input or the 'reference' parameter");
      if (services->mesh_read(ref.c_str(), nullptr, &owned) != DELONE_OK)
        throw PluginError(DELONE_ERROR_BAD_INPUT, "cannot read reference mesh '" + ref + "'");
      b = owned;
    }
    const OwnedMesh destroy(host, owned);

    const SurfaceMesh ma = host.read(a), mb = host.read(b);
    const size_t samples = p.samples;
    const uint64_t seed = p.seed;
    if (mb.triangles.empty())
      throw PluginError(DELONE_ERROR_BAD_INPUT,
                        "measure.hausdorff: mesh B is a point set; it needs triangles");
    host.progress(0, "hausdorff");
    const OneSidedDistance ab = one_sided_distance(host, ma, b, samples, seed, 0.0, 0.5);
    nlohmann::json h;
    h["a_to_b"] = ab.to_json();
    double both = ab.max;
    if (!ma.triangles.empty()) {
      const OneSidedDistance ba = one_sided_distance(host, mb, a, samples, seed + 1, 0.5, 0.5);
      h["b_to_a"] = ba.to_json();
      both = std::max(both, ba.max);
    } else {
      h["b_to_a"] = nullptr; // A is a point set: only the distance from A's points to B
    }
    const double diag = mb.diagonal();
    h["max"] = both;
    h["diagonal"] = diag;
    h["relative"] = diag > 0 ? both / diag : 0.0;
    host.report({{"hausdorff", h}});
    host.progress(1, "hausdorff");
  });
}

} // namespace

const std::string kFullSchema = with_time_limit_parameter(hausdorff_schema().dump().c_str());

const delone_operation_desc hausdorff_operation = {
    sizeof(delone_operation_desc),
    "measure.hausdorff",
    "Hausdorff distance",
    "Two-sided Hausdorff distance between mesh A (first input) and mesh B (second input or the "
    "'reference' path): max, mean and RMS of each one-sided distance over the vertices plus "
    "area-uniform samples, absolute and relative to B's bounding-box diagonal. Exact closest points "
    "on the other surface through the Embree oracle; the sampled maximum is a lower bound of the true "
    "one that converges as samples grow.",
    kFullSchema.c_str(),
    DELONE_OP_CONCURRENT,
    1,
    2,
    run};

} // namespace delone::measure
