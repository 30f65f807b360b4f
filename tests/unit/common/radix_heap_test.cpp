// The radix heap against std::priority_queue on the monotone sequences Dijkstra produces.
#include <delone_common/radix_heap.hpp>

#include <gtest/gtest.h>

#include <map>
#include <queue>
#include <random>

namespace delone {
namespace {

TEST(RadixHeap, PopsWhatAPriorityQueuePopsOnMonotoneSequences) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> step(0, 3);
  for (int trial = 0; trial < 20; ++trial) {
    RadixHeap heap;
    std::priority_queue<double, std::vector<double>, std::greater<>> reference;
    std::multimap<double, uint32_t> values; // what is in, to check each popped pair exists
    double last = 0;
    uint32_t next = 0;
    for (int op = 0; op < 4000; ++op) {
      if (reference.empty() || rng() % 3 != 0) {
        // Keys at or above the last popped one, some exactly equal to it (ties), some equal to
        // each other, spanning many binary exponents.
        const double key = rng() % 7 == 0 ? last : last + std::ldexp(step(rng), int(rng() % 40) - 20);
        heap.push(key, next);
        reference.push(key);
        values.emplace(key, next++);
      } else {
        const auto [key, value] = heap.pop();
        ASSERT_EQ(key, reference.top()) << "trial " << trial << " operation " << op;
        reference.pop();
        auto range = values.equal_range(key);
        auto it = std::find_if(range.first, range.second, [&](const auto& e) { return e.second == value; });
        ASSERT_NE(it, range.second) << "popped value " << value << " was not pushed with key " << key;
        values.erase(it);
        last = key;
      }
      ASSERT_EQ(heap.empty(), reference.empty());
    }
  }
}

TEST(RadixHeap, EqualKeysComeLastPushedFirstAndZeroIsAKey) {
  RadixHeap heap;
  heap.push(0, 1);
  heap.push(2.5, 2);
  heap.push(2.5, 3);
  heap.push(1, 4);
  EXPECT_EQ(heap.pop(), std::make_pair(0.0, 1u));
  EXPECT_EQ(heap.pop(), std::make_pair(1.0, 4u));
  EXPECT_EQ(heap.pop(), std::make_pair(2.5, 3u));
  EXPECT_EQ(heap.pop(), std::make_pair(2.5, 2u));
  EXPECT_TRUE(heap.empty());
  heap.push(7, 9);
  heap.clear();
  EXPECT_TRUE(heap.empty());
  heap.push(0.5, 5); // after clear, keys below the old last pop are allowed again
  EXPECT_EQ(heap.pop(), std::make_pair(0.5, 5u));
}

} // namespace
} // namespace delone
