// Hashing points by the exact bits of their coordinates, for memoising oracle answers at
// points the refinement computes again and again (circumcentres, dual edges).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

namespace delone {

struct CoordinateHash {
  template <size_t N> size_t operator()(const std::array<double, N>& p) const {
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (double x : p) {
      // -0.0 and 0.0 compare equal, so they must hash alike.
      const uint64_t b = x == 0 ? 0 : std::bit_cast<uint64_t>(x);
      h ^= b + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    return size_t(h);
  }
};

} // namespace delone
