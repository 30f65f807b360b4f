// Progress from inside the algorithms: a callback with the fraction done, which throws to
// cancel the run. Long serial loops call it every kTickMask + 1 iterations (a few
// milliseconds of work) with an unchanged fraction, as a cancellation poll: the engine keeps
// the host informed by itself, and a cancel waits only for the next poll.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <functional>

namespace delone {

// Called with the fraction done; may throw to cancel. Called on the thread of the algorithm
// that takes it, never from its parallel workers.
using ProgressFn = std::function<void(double)>;

inline constexpr size_t kTickMask = 0xFFFF;

// In a serial loop over i: a poll every kTickMask + 1 iterations.
inline void tick(const ProgressFn& progress, size_t i, double fraction) {
  if (progress && (i & kTickMask) == kTickMask) progress(fraction);
}

// tbb::parallel_for over [0, n) with `grain`, in blocks of `block` items (a few milliseconds
// of work) with a poll between them on this thread (progress is not called from the workers).
template <class Body>
void parallel_for_polled(size_t n, size_t grain, const ProgressFn& progress, double fraction,
                         const Body& body, size_t block = kTickMask + 1) {
  if (!progress) block = std::max<size_t>(n, 1);
  for (size_t lo = 0; lo < n; lo += block) {
    tbb::parallel_for(tbb::blocked_range<size_t>(lo, std::min(n, lo + block), grain), body);
    if (progress && lo + block < n) progress(fraction);
  }
}

// v.clear() then v.resize(n), in steps of a million elements with a poll between: filling
// hundreds of megabytes of fresh pages takes longer than a poll may wait. The capacity is kept
// (reserved to n first), so buffers reused across passes are not reallocated.
template <class Vector> void fresh_resize(Vector& v, size_t n, const ProgressFn& progress, double fraction) {
  v.clear();
  v.reserve(n);
  constexpr size_t step = size_t(1) << 20;
  for (size_t size = 0; size < n;) {
    size = std::min(n, size + step);
    v.resize(size);
    if (progress && size < n) progress(fraction);
  }
}

} // namespace delone
