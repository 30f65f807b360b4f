#include <delone_common/morton_order.hpp>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>

namespace delone {

std::vector<uint32_t> morton_order(const std::vector<double>& xyz) {
  const size_t n = xyz.size() / 3;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < xyz.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], xyz[i]), hi[i % 3] = std::max(hi[i % 3], xyz[i]);
  // (code, index) pairs: sorting them orders equal codes by index.
  std::vector<std::pair<uint64_t, uint32_t>> key(n);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double extent = hi[k] - lo[k];
      const uint64_t q =
          extent > 0 ? std::min<uint64_t>(uint64_t((xyz[3 * i + k] - lo[k]) / extent * 2097151.0), 2097151)
                     : 0;
      for (int b = 0; b < 21; ++b)
        code |= ((q >> b) & 1ull) << (3 * b + k);
    }
    key[i] = {code, uint32_t(i)};
  });
  tbb::parallel_sort(key.begin(), key.end());
  std::vector<uint32_t> order(n);
  for (size_t i = 0; i < n; ++i)
    order[i] = key[i].second;
  return order;
}

} // namespace delone
