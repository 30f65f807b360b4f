// Disjoint sets: the smallest index represents its set whatever the order of unions.
#include <delone_common/union_find.hpp>

#include <gtest/gtest.h>

namespace delone {
namespace {

TEST(UnionFind, SmallestIndexRepresentsItsSetInAnyUnionOrder) {
  UnionFind a(6), b(6);
  EXPECT_TRUE(a.unite(4, 2));
  EXPECT_TRUE(a.unite(2, 5));
  EXPECT_FALSE(a.unite(5, 4));
  EXPECT_TRUE(b.unite(5, 2));
  EXPECT_TRUE(b.unite(4, 5));
  for (uint32_t v = 0; v < 6; ++v)
    EXPECT_EQ(a.find(v), b.find(v));
  EXPECT_EQ(a.find(5), 2u);
  EXPECT_EQ(a.find(0), 0u);
  EXPECT_EQ(a.find(3), 3u);
}

} // namespace
} // namespace delone
