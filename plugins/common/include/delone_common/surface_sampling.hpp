// Deterministic sampling of a triangle surface: the vertices, then points drawn uniformly by
// area (the "dense sampling" behind Hausdorff measurements and fine samplings of surfaces).
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace delone {

// Returns 3 doubles per sample: every vertex of a triangle first (of a point set: every
// point), then `random_samples` points uniform by area, from a generator seeded with `seed`
// (same seed, same points). `poll`, if set, is called every 65536 samples (it may throw to stop).
std::vector<double> sample_surface(const SurfaceMesh& mesh, size_t random_samples, uint64_t seed,
                                   const std::function<void()>& poll = {});

} // namespace delone
