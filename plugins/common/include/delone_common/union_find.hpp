// Disjoint sets over 0..n-1 with path halving; the smaller index is the representative, so
// results do not depend on the order of unions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace delone {

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n = 0) { reset(n); }
  void reset(size_t n) {
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0u);
  }
  uint32_t find(uint32_t x) {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  }
  // Returns false when a and b were already together.
  bool unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    if (a < b)
      parent[b] = a;
    else
      parent[a] = b;
    return true;
  }
};

} // namespace delone
