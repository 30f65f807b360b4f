// Points in Morton (Z-curve) order of their quantised coordinates: neighbours in space become
// neighbours in memory, so walks over a mesh or a point cloud stay in cache.
#pragma once

#include <cstdint>
#include <vector>

namespace delone {

// The permutation order[i] = index of the i-th point along the curve (xyz: 3 per point).
// Ties (equal codes) keep the input order, so the result is deterministic.
std::vector<uint32_t> morton_order(const std::vector<double>& xyz);

} // namespace delone
