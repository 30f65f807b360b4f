// Morton order: a permutation, deterministic on ties, and the Z-curve's nesting of octants.
#include <delone_common/morton_order.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace delone {
namespace {

std::vector<double> shuffled_grid(int n, std::vector<std::array<int, 3>>& cells, unsigned seed) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        cells.push_back({i, j, k});
  std::shuffle(cells.begin(), cells.end(), std::mt19937(seed));
  std::vector<double> xyz;
  for (const auto& c : cells)
    xyz.insert(xyz.end(), {double(c[0]), double(c[1]), double(c[2])});
  return xyz;
}

TEST(MortonOrder, IsAPermutationWhoseOctantsComeWhole) {
  // On a 4x4x4 grid the curve visits each 2x2x2 octant block in one run of 8 points, and
  // within a run the points share their octant.
  std::vector<std::array<int, 3>> cells;
  const std::vector<double> xyz = shuffled_grid(4, cells, 3);
  const std::vector<uint32_t> order = morton_order(xyz);
  ASSERT_EQ(order.size(), 64u);
  std::vector<uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (uint32_t i = 0; i < 64; ++i)
    ASSERT_EQ(sorted[i], i);
  for (size_t run = 0; run < 8; ++run) {
    const auto& first = cells[order[8 * run]];
    for (size_t i = 8 * run; i < 8 * run + 8; ++i)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(cells[order[i]][size_t(k)] / 2, first[size_t(k)] / 2)
            << "point " << i << " left its octant";
  }
}

TEST(MortonOrder, SortsPointsOnALineAndKeepsInputOrderOnTies) {
  const std::vector<double> line = {3, 0, 0, 1, 0, 0, 2, 0, 0, 0, 0, 0};
  EXPECT_EQ(morton_order(line), (std::vector<uint32_t>{3, 1, 2, 0}));
  const std::vector<double> same = {1, 1, 1, 0, 0, 0, 1, 1, 1, 1, 1, 1, 0, 0, 0};
  EXPECT_EQ(morton_order(same), (std::vector<uint32_t>{1, 4, 0, 2, 3}));
  EXPECT_TRUE(morton_order({}).empty());
  EXPECT_EQ(morton_order({5, 5, 5}), (std::vector<uint32_t>{0}));
}

} // namespace
} // namespace delone
