// Memory for the refinement's Delaunay cells: 2 MB-aligned chunks advised as transparent huge
// pages. The cells are the bulk of the refinement's memory, touched once each when created;
// on 4 KB pages their page faults were ~8% of a run on this kind of machine (a run with
// glibc's malloc on huge pages was 10% faster). CGAL's Compact_container allocates cells in
// blocks through std::allocator<Cell>, so that allocator is specialised for RefinementCell
// (allowed for program-defined types) and draws on the arena of the refinement running on
// the thread, if any; blocks are released with the arena.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include <sys/mman.h>

namespace delone {

class RefinementArena {
public:
  RefinementArena() : previous_(current_) { current_ = this; }
  ~RefinementArena() {
    current_ = previous_;
    for (const Chunk& c : chunks_)
      std::free(c.base);
  }
  RefinementArena(const RefinementArena&) = delete;
  RefinementArena& operator=(const RefinementArena&) = delete;

  void* allocate(size_t bytes) {
    bytes = (bytes + 63) & ~size_t(63);
    if (chunks_.empty() || chunks_.back().used + bytes > chunks_.back().size) {
      const size_t size = std::max(kChunk, (bytes + kHuge - 1) / kHuge * kHuge);
      char* base = static_cast<char*>(std::aligned_alloc(kHuge, size));
      if (!base) throw std::bad_alloc();
      madvise(base, size, MADV_HUGEPAGE); // advice only: without it, 4 KB pages
      chunks_.push_back({base, size, 0});
    }
    Chunk& c = chunks_.back();
    void* p = c.base + c.used;
    c.used += bytes;
    return p;
  }
  bool owns(const void* p) const {
    for (const Chunk& c : chunks_)
      if (p >= c.base && p < c.base + c.size) return true;
    return false;
  }
  static RefinementArena* current() { return current_; }

private:
  static constexpr size_t kHuge = size_t(2) << 20, kChunk = size_t(32) << 20;
  struct Chunk {
    char* base;
    size_t size, used;
  };
  std::vector<Chunk> chunks_;
  RefinementArena* previous_;
  static inline thread_local RefinementArena* current_ = nullptr;
};

template <typename Gt, typename Cb> class RefinementCell;

} // namespace delone

namespace std {
template <typename Gt, typename Cb> class allocator<delone::RefinementCell<Gt, Cb>> {
public:
  using value_type = delone::RefinementCell<Gt, Cb>;
  using size_type = std::size_t;
  using difference_type = std::ptrdiff_t;
  using propagate_on_container_move_assignment = std::true_type;
  using is_always_equal = std::true_type;

  allocator() noexcept = default;
  allocator(const allocator&) noexcept = default;
  template <class U> allocator(const allocator<U>&) noexcept {}

  value_type* allocate(size_type n) {
    if (delone::RefinementArena* arena = delone::RefinementArena::current())
      return static_cast<value_type*>(arena->allocate(n * sizeof(value_type)));
    return static_cast<value_type*>(::operator new(n * sizeof(value_type)));
  }
  void deallocate(value_type* p, size_type) noexcept {
    const delone::RefinementArena* arena = delone::RefinementArena::current();
    if (arena && arena->owns(p)) return;
    ::operator delete(p);
  }
  template <class U> bool operator==(const allocator<U>&) const noexcept { return true; }
  template <class U> bool operator!=(const allocator<U>&) const noexcept { return false; }
};
} // namespace std
