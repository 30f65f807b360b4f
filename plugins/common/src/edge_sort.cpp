#include <delone_common/edge_sort.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace delone {

void sort_edge_pairs(std::vector<std::pair<uint64_t, uint32_t>>& pairs, size_t vertex_count,
                     const ProgressFn& poll, double fraction,
                     std::vector<std::pair<uint64_t, uint32_t>>* scratch) {
  std::vector<uint32_t> start(vertex_count + 1, 0);
  for (size_t i = 0; i < pairs.size(); ++i) {
    ++start[(pairs[i].first >> 32) + 1];
    tick(poll, i, fraction);
  }
  for (size_t v = 0; v < vertex_count; ++v)
    start[v + 1] += start[v];
  std::vector<std::pair<uint64_t, uint32_t>> own;
  std::vector<std::pair<uint64_t, uint32_t>>& sorted = scratch ? *scratch : own;
  fresh_resize(sorted, pairs.size(), poll, fraction);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < pairs.size(); ++i) {
    sorted[fill[pairs[i].first >> 32]++] = pairs[i];
    tick(poll, i, fraction);
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, vertex_count, 8192),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t v = r.begin(); v != r.end(); ++v)
                        if (start[v + 1] - start[v] > 1)
                          std::sort(sorted.begin() + start[v], sorted.begin() + start[v + 1]);
                    });
  pairs.swap(sorted);
}

} // namespace delone
