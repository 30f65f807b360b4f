// Sorting (edge key, payload) pairs, the step every edge table of a triangle mesh starts
// with: a counting sort on the key's smaller vertex, then each small bucket sorted whole.
// The order is exactly std::sort's on the pairs; on meshes (a few edges per vertex) it is
// several times faster than a comparison sort of millions of pairs.
#pragma once

#include <delone_common/progress.hpp>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace delone {

// keys: edge_key(a, b) (smaller vertex in the high half); vertex_count: above every vertex.
// `poll` (optional) is ticked with `fraction` in the serial passes; `scratch` (optional) is a
// buffer reused across calls (it ends holding the unsorted pairs' storage).
void sort_edge_pairs(std::vector<std::pair<uint64_t, uint32_t>>& pairs, size_t vertex_count,
                     const ProgressFn& poll = {}, double fraction = 0,
                     std::vector<std::pair<uint64_t, uint32_t>>* scratch = nullptr);

} // namespace delone
