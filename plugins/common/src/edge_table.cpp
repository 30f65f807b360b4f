#include <delone_common/edge_sort.hpp>
#include <delone_common/edge_table.hpp>

#include <algorithm>

namespace delone {

void EdgeTable::build(const std::vector<uint32_t>& triangles, size_t vertex_count,
                      const EdgeTableOptions& o) {
  const size_t nt = triangles.size() / 3;
  auto pair_of = [&](size_t c) {
    return std::pair<uint64_t, uint32_t>{edge_key(triangles[c], triangles[next_corner(uint32_t(c))]),
                                         uint32_t(c)};
  };
  if (o.skip_degenerate) {
    pairs_.clear();
    pairs_.reserve(3 * nt);
    for (size_t t = 0; t < nt; ++t) {
      const uint32_t* v = &triangles[3 * t];
      if (v[0] != v[1] && v[1] != v[2] && v[0] != v[2])
        for (size_t c = 3 * t; c < 3 * t + 3; ++c)
          pairs_.push_back(pair_of(c));
      tick(o.poll, t, o.fraction);
    }
  } else {
    fresh_resize(pairs_, 3 * nt, o.poll, o.fraction);
    parallel_for_polled(nt, 4096, o.poll, o.fraction, [&](const tbb::blocked_range<size_t>& r) {
      for (size_t c = 3 * r.begin(); c != 3 * r.end(); ++c)
        pairs_[c] = pair_of(c);
    });
  }
  // A counting sort by the smaller vertex, then each bucket whole: exactly std::sort's order,
  // so an edge's corners come increasing.
  sort_edge_pairs(pairs_, vertex_count, o.poll, o.fraction, &scratch_);
  keys_.clear();
  start_.clear();
  fresh_resize(corners_, pairs_.size(), o.poll, o.fraction);
  if (o.corner_edges) {
    edge_of_.clear();
    edge_of_.resize(3 * nt, kNoEdge);
  }
  for (size_t i = 0; i < pairs_.size(); ++i) {
    if (i == 0 || pairs_[i].first != pairs_[i - 1].first) {
      keys_.push_back(pairs_[i].first);
      start_.push_back(uint32_t(i));
    }
    corners_[i] = pairs_[i].second;
    if (o.corner_edges) edge_of_[pairs_[i].second] = uint32_t(keys_.size() - 1);
    tick(o.poll, i, o.fraction);
  }
  start_.push_back(uint32_t(pairs_.size()));
}

uint32_t EdgeTable::find(uint32_t a, uint32_t b) const {
  const uint64_t k = edge_key(a, b);
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
  return it != keys_.end() && *it == k ? uint32_t(it - keys_.begin()) : kNoEdge;
}

std::vector<uint32_t> EdgeTable::manifold_opposites(size_t corner_count) const {
  std::vector<uint32_t> opposite(corner_count, kNoEdge);
  for (size_t e = 0; e < edge_count(); ++e)
    if (uses(e) == 2) {
      const std::span<const uint32_t> c = corners(e);
      opposite[c[0]] = c[1], opposite[c[1]] = c[0];
    }
  return opposite;
}

} // namespace delone
