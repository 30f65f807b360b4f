// measure.hausdorff: the two one-sided Hausdorff distances between meshes A and B, each the
// maximum over a dense sampling of one mesh (its vertices plus area-uniform samples) of the
// distance to the other, found by the oracle's exact closest-point query.
#include "operations.hpp"

#include <delone_common/plugin_host.hpp>
#include <delone_common/surface_sampling.hpp>

#include <algorithm>
#include <cmath>

namespace delone::measure {
namespace {

constexpr const char* kSchema = R"({
  "type": "object",
  "title": "Hausdorff distance",
  "properties": {
    "reference": {"type": "string", "default": "",
      "title": "Reference mesh",
      "description": "Path of mesh B when the run is given only mesh A (a second input takes precedence)."},
    "samples": {"type": "integer", "default": 200000, "minimum": 0, "maximum": 100000000,
      "title": "Samples per mesh",
      "description": "Area-uniform random samples on each mesh, in addition to its vertices."},
    "seed": {"type": "integer", "default": 1, "minimum": 0, "maximum": 4294967295,
      "title": "Seed", "description": "Seed of the sampling; the same seed gives the same result."}
  }
})";

struct OneSided {
  double max = 0, mean = 0, rms = 0;
  size_t samples = 0;
  double worst[3] = {0, 0, 0};
};

OneSided one_sided(const Host& host, const SurfaceMesh& from, delone_mesh to, size_t samples, uint64_t seed,
                   double progress_base) {
  const delone_services& s = host.services();
  delone_oracle* oracle = nullptr;
  host.check(s.oracle_acquire(host.context(), to, &oracle), "building the surface oracle");
  struct Release {
    const delone_services& s;
    delone_oracle* o;
    ~Release() { s.oracle_release(o); }
  } release{s, oracle};
  const std::vector<double> points = sample_surface(from, samples, seed);
  const size_t n = points.size() / 3;
  OneSided r;
  r.samples = n;
  std::vector<delone_closest> closest;
  const size_t chunk = 1 << 16;
  double sum = 0, sum2 = 0;
  for (size_t begin = 0; begin < n; begin += chunk) {
    const size_t count = std::min(chunk, n - begin);
    closest.resize(count);
    host.check(s.oracle_closest(oracle, points.data() + 3 * begin, count, closest.data()),
               "closest-point query");
    for (size_t i = 0; i < count; ++i) {
      const double d = closest[i].distance;
      sum += d;
      sum2 += d * d;
      if (d > r.max) {
        r.max = d;
        std::copy(points.begin() + 3 * (begin + i), points.begin() + 3 * (begin + i) + 3, r.worst);
      }
    }
    host.progress(progress_base + 0.5 * double(begin + count) / double(n), "hausdorff");
  }
  r.mean = n ? sum / n : 0;
  r.rms = n ? std::sqrt(sum2 / n) : 0;
  return r;
}

nlohmann::json to_json(const OneSided& r) {
  return {{"max", r.max},
          {"mean", r.mean},
          {"rms", r.rms},
          {"samples", r.samples},
          {"worst_point", {r.worst[0], r.worst[1], r.worst[2]}}};
}

delone_status run(delone_context* ctx, const char* params_json, const delone_mesh* inputs, size_t input_count,
                  delone_mesh*) {
  return run_operation(services, ctx, params_json, [&](Host& host, const nlohmann::json& p) {
    StageTimer timer(host, "hausdorff");
    delone_mesh a = inputs[0];
    delone_mesh b = input_count > 1 ? inputs[1] : nullptr;
    delone_mesh owned = nullptr;
    if (!b) {
      const std::string ref = p["reference"].get<std::string>();
      if (ref.empty())
        throw PluginError(
            DELONE_ERROR_INVALID_ARGUMENT,
            "measure.hausdorff needs a second mesh: a second input or the 'reference' parameter");
      if (services->mesh_read(ref.c_str(), nullptr, &owned) != DELONE_OK)
        throw PluginError(DELONE_ERROR_BAD_INPUT, "cannot read reference mesh '" + ref + "'");
      b = owned;
    }
    struct Destroy {
      delone_mesh m;
      ~Destroy() { services->mesh_destroy(m); }
    } destroy{owned};

    const SurfaceMesh ma = host.read(a), mb = host.read(b);
    const size_t samples = p["samples"].get<size_t>();
    const uint64_t seed = p["seed"].get<uint64_t>();
    if (mb.triangles.empty())
      throw PluginError(DELONE_ERROR_BAD_INPUT,
                        "measure.hausdorff: mesh B is a point set; it needs triangles");
    host.progress(0, "hausdorff");
    const OneSided ab = one_sided(host, ma, b, samples, seed, 0.0);
    nlohmann::json h;
    h["a_to_b"] = to_json(ab);
    double both = ab.max;
    if (!ma.triangles.empty()) {
      const OneSided ba = one_sided(host, mb, a, samples, seed + 1, 0.5);
      h["b_to_a"] = to_json(ba);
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

const delone_operation_desc hausdorff_operation = {
    sizeof(delone_operation_desc),
    "measure.hausdorff",
    "Hausdorff distance",
    "Two-sided Hausdorff distance between mesh A (first input) and mesh B (second input or the "
    "'reference' path): max, mean and RMS of each one-sided distance over the vertices plus "
    "area-uniform samples, absolute and relative to B's bounding-box diagonal. Exact closest points "
    "on the other surface through the Embree oracle; the sampled maximum is a lower bound of the true "
    "one that converges as samples grow.",
    kSchema,
    DELONE_OP_CONCURRENT,
    1,
    2,
    run};

} // namespace delone::measure
