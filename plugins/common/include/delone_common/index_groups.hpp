// Indices grouped by a key, as a compressed table: the triangles around each vertex, the fine
// vertices of each Voronoi cell, the points nearest each triangle.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace delone {

// items[offset[k] .. offset[k + 1]) are, in increasing order, the i with keys[i] == k,
// divided by per_item (3: the triangles of corner keys). Keys >= key_count are left out.
struct IndexGroups {
  std::vector<uint32_t> offset, items;
  uint32_t begin(size_t k) const { return offset[k]; }
  uint32_t end(size_t k) const { return offset[k + 1]; }
};

inline IndexGroups group_indices(const std::vector<uint32_t>& keys, size_t key_count, uint32_t per_item = 1) {
  IndexGroups g;
  g.offset.assign(key_count + 1, 0);
  for (uint32_t k : keys)
    if (k < key_count) ++g.offset[k + 1];
  for (size_t k = 0; k < key_count; ++k)
    g.offset[k + 1] += g.offset[k];
  g.items.resize(g.offset[key_count]);
  std::vector<uint32_t> fill(g.offset.begin(), g.offset.end() - 1);
  for (size_t i = 0; i < keys.size(); ++i)
    if (keys[i] < key_count) g.items[fill[keys[i]]++] = uint32_t(i / per_item);
  return g;
}

} // namespace delone
