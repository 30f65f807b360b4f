// One-sided Hausdorff distance from a mesh to another: the maximum, over a dense sampling of
// the first (its vertices plus area-uniform samples), of the exact closest-point distance to
// the second through the engine's Embree oracle. Shared by measure.hausdorff and the reports
// of the operations that approximate their input.
#pragma once

#include <delone_common/plugin_host.hpp>

#include <nlohmann/json.hpp>

namespace delone {

struct OneSidedDistance {
  double max = 0, mean = 0, rms = 0;
  size_t samples = 0;
  Vec3 worst{0, 0, 0};
  nlohmann::json to_json() const;
};

// Progress is reported from progress_base to progress_base + progress_span under `stage`.
OneSidedDistance one_sided_distance(const Host& host, const SurfaceMesh& from, delone_mesh to, size_t samples,
                                    uint64_t seed, double progress_base = 0, double progress_span = 0,
                                    const char* stage = "hausdorff");

} // namespace delone
