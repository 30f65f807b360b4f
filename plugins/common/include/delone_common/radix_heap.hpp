// A monotone priority queue for Dijkstra (Ahuja, Mehlhorn, Orlin and Tarjan 1990): keys are
// non-negative doubles compared by their bits, no key pushed is below the last one popped, so
// an entry moves down the 65 buckets at most 64 times (a binary heap's sift per push and pop
// was most of the farthest-point stage).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace delone {

class RadixHeap {
public:
  bool empty() const { return size_ == 0; }
  void clear() {
    for (auto& b : buckets_)
      b.clear();
    size_ = 0, last_ = 0;
  }
  // key >= the last popped key (and >= 0).
  void push(double key, uint32_t value) {
    const uint64_t k = bits(key);
    buckets_[bucket(k)].push_back({k, value});
    ++size_;
  }
  // The smallest key and its value; among equal keys, the last pushed first.
  std::pair<double, uint32_t> pop() {
    if (buckets_[0].empty()) {
      size_t i = 1;
      while (buckets_[i].empty())
        ++i;
      uint64_t smallest = buckets_[i][0].first;
      for (const auto& e : buckets_[i])
        smallest = std::min(smallest, e.first);
      last_ = smallest;
      for (const auto& e : buckets_[i])
        buckets_[bucket(e.first)].push_back(e);
      buckets_[i].clear();
    }
    const auto [k, v] = buckets_[0].back();
    buckets_[0].pop_back();
    --size_;
    double key;
    std::memcpy(&key, &k, sizeof key);
    return {key, v};
  }

private:
  static uint64_t bits(double key) { // order-preserving for key >= 0
    uint64_t k;
    std::memcpy(&k, &key, sizeof k);
    return k;
  }
  size_t bucket(uint64_t k) const { return k == last_ ? 0 : size_t(64 - __builtin_clzll(k ^ last_)); }

  std::array<std::vector<std::pair<uint64_t, uint32_t>>, 65> buckets_;
  uint64_t last_ = 0;
  size_t size_ = 0;
};

} // namespace delone
