// The edges of a triangle mesh, each once, with the triangle corners that use it: the one
// static connectivity structure the plugins share (topology, feature edges, the metric graph,
// the metric refinement, the repair's edge joins). Its mutable counterpart, for local
// operations, is TriangleFans (triangle_fans.hpp).
//
// Corner c = 3 t + j of triangle t stands for the edge from its vertex j to vertex j + 1.
#pragma once

#include <delone_common/progress.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace delone {

inline constexpr uint32_t kNoEdge = 0xffffffffu;

// The undirected edge {a, b}, smaller vertex in the high half: keys sort by their first vertex.
inline uint64_t edge_key(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
}
inline uint32_t key_low(uint64_t key) {
  return uint32_t(key >> 32);
}
inline uint32_t key_high(uint64_t key) {
  return uint32_t(key & 0xffffffffu);
}

inline uint32_t next_corner(uint32_t c) {
  return c % 3 == 2 ? c - 2 : c + 1;
}
inline uint32_t prev_corner(uint32_t c) {
  return c % 3 == 0 ? c + 2 : c - 1;
}

struct EdgeTableOptions {
  bool skip_degenerate = false; // leave out triangles with a repeated vertex (they have no edges)
  bool corner_edges = false;    // also fill edge_of(corner)
  ProgressFn poll;              // ticked with `fraction` in the serial passes
  double fraction = 0;
};

class EdgeTable {
public:
  EdgeTable() = default;
  EdgeTable(const std::vector<uint32_t>& triangles, size_t vertex_count,
            const EdgeTableOptions& options = {}) {
    build(triangles, vertex_count, options);
  }
  // Rebuilds in place; the buffers are kept, so a table rebuilt every pass does not reallocate.
  void build(const std::vector<uint32_t>& triangles, size_t vertex_count,
             const EdgeTableOptions& options = {});

  size_t edge_count() const { return keys_.size(); }
  uint64_t key(size_t e) const { return keys_[e]; }
  const std::vector<uint64_t>& keys() const { return keys_; } // increasing
  uint32_t low(size_t e) const { return key_low(keys_[e]); }  // the smaller vertex
  uint32_t high(size_t e) const { return key_high(keys_[e]); }
  // Triangles using the edge: 1 on a boundary, 2 inside a manifold, more where it is not.
  size_t uses(size_t e) const { return start_[e + 1] - start_[e]; }
  // The corners on edge e, increasing (so their triangles are too).
  std::span<const uint32_t> corners(size_t e) const {
    return {corners_.data() + start_[e], corners_.data() + start_[e + 1]};
  }
  // The edge of corner c (built with corner_edges; kNoEdge for a skipped triangle's corners).
  uint32_t edge_of(uint32_t c) const { return edge_of_[c]; }
  // The edge {a, b} by binary search, kNoEdge when the mesh has none.
  uint32_t find(uint32_t a, uint32_t b) const;
  // Per corner (of `corner_count`), the other corner on its edge where the edge has exactly
  // two (a corner table's opposites over the manifold edges); kNoEdge elsewhere.
  std::vector<uint32_t> manifold_opposites(size_t corner_count) const;

private:
  std::vector<uint64_t> keys_;
  std::vector<uint32_t> start_, corners_, edge_of_;
  std::vector<std::pair<uint64_t, uint32_t>> pairs_, scratch_;
};

} // namespace delone
