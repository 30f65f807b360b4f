#include <delone_common/metric_refinement.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

namespace delone {

MetricRefinement refine_to_metric(SurfaceMesh& mesh, std::vector<MetricTensor>& metric,
                                  std::vector<uint64_t>& constrained, double max_length, size_t max_vertices,
                                  const ProgressFn& progress) {
  MetricRefinement r;
  auto length = [&](uint32_t a, uint32_t b) {
    return metric_length(metric[a], metric[b], sub(mesh.vertex(a), mesh.vertex(b)));
  };
  auto euclid2 = [&](uint32_t a, uint32_t b) {
    const Vec3 e = sub(mesh.vertex(a), mesh.vertex(b));
    return dot(e, e);
  };
  // The buffers live across passes: fresh ones per pass spent most of the refinement in
  // page faults on large inputs.
  EdgeTable edges;
  std::vector<uint32_t> work, mid, out;
  std::vector<uint64_t> fixed_next;
  std::vector<uint8_t> split, longest;
  std::vector<double> edge_length;
  std::vector<uint32_t> fresh; // triangles made by this pass's splits
  for (int pass = 0; pass < 64; ++pass) {
    const size_t nt = mesh.triangle_count();
    // Serial loops poll with the pass's fraction so far.
    auto at = [&](double part) { return std::min(1.0, (double(pass) + part) / 8); };
    // The edges of this pass (a pass over a large mesh takes about a second: its steps report).
    EdgeTableOptions with_corners;
    with_corners.corner_edges = true, with_corners.poll = progress, with_corners.fraction = at(0.1);
    edges.build(mesh.triangles, mesh.vertex_count(), with_corners);
    if (progress) progress(at(0.3));
    const size_t ne = edges.edge_count();
    split.assign(ne, 0);
    edge_length.resize(ne);
    parallel_for_polled(ne, 4096, progress, at(0.3), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t e = range.begin(); e != range.end(); ++e) {
        edge_length[e] = length(edges.low(e), edges.high(e));
        split[e] = edge_length[e] > max_length;
      }
    });
    size_t marked = size_t(std::count(split.begin(), split.end(), uint8_t(1)));
    if (marked == 0) {
      r.longest = *std::max_element(edge_length.begin(), edge_length.end());
      return r;
    }
    // Closure: a triangle with a split edge splits its longest edge too (terminates: the marks
    // only move to longer edges).
    longest.resize(nt);
    for (size_t t = 0; t < nt; ++t) {
      double bl = -1;
      for (int j = 0; j < 3; ++j) {
        const double l = euclid2(mesh.triangles[3 * t + j], mesh.triangles[3 * t + (j + 1) % 3]);
        if (l > bl) bl = l, longest[t] = uint8_t(j);
      }
      tick(progress, t, at(0.4));
    }
    work.clear();
    for (size_t t = 0; t < nt; ++t) {
      if (split[edges.edge_of(uint32_t(3 * t))] || split[edges.edge_of(uint32_t(3 * t + 1))] ||
          split[edges.edge_of(uint32_t(3 * t + 2))])
        work.push_back(uint32_t(t));
      tick(progress, t, at(0.5));
    }
    for (size_t step = 0; !work.empty(); ++step) {
      tick(progress, step, at(0.5));
      const uint32_t t = work.back();
      work.pop_back();
      const uint32_t e = edges.edge_of(3 * t + longest[t]);
      if (split[e]) continue;
      split[e] = 1, ++marked;
      for (uint32_t c : edges.corners(e))
        work.push_back(c / 3);
    }
    if (mesh.vertex_count() + marked > max_vertices) {
      r.limited = true;
      break;
    }
    if (progress) progress(at(0.6));
    // Midpoints in edge order (sorted keys: deterministic).
    mesh.positions.reserve(mesh.positions.size() + 3 * marked);
    metric.reserve(metric.size() + marked);
    mid.assign(ne, 0xffffffffu);
    fixed_next.clear();
    fixed_next.reserve(constrained.size() + marked);
    for (size_t e = 0; e < ne; ++e) {
      tick(progress, e, at(0.6));
      const bool c = std::binary_search(constrained.begin(), constrained.end(), edges.key(e));
      const uint32_t a = edges.low(e), b = edges.high(e);
      if (!split[e]) {
        if (c) fixed_next.push_back(edges.key(e));
        continue;
      }
      const uint32_t m = uint32_t(mesh.vertex_count());
      const Vec3 p = scale(0.5, add(mesh.vertex(a), mesh.vertex(b)));
      mesh.positions.insert(mesh.positions.end(), p.begin(), p.end());
      MetricTensor t;
      for (size_t c6 = 0; c6 < 6; ++c6)
        t[c6] = 0.5 * (metric[a][c6] + metric[b][c6]);
      metric.push_back(t);
      mid[e] = m;
      if (c) {
        fixed_next.push_back(edge_key(a, m));
        fixed_next.push_back(edge_key(m, b));
      }
    }
    std::sort(fixed_next.begin(), fixed_next.end());
    constrained.swap(fixed_next);
    r.added_vertices += marked;
    // The edges that stay: all at most max_length.
    double kept = 0;
    for (size_t e = 0; e < ne; ++e)
      if (!split[e]) kept = std::max(kept, edge_length[e]);
    if (progress) progress(at(0.8));
    out.clear();
    out.reserve(mesh.triangles.size() * 2);
    fresh.clear();
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) { out.insert(out.end(), {a, b, c}); };
    for (size_t t = 0; t < nt; ++t) {
      tick(progress, t, at(0.8));
      const uint32_t* v = &mesh.triangles[3 * t];
      const uint32_t e[3] = {edges.edge_of(uint32_t(3 * t)), edges.edge_of(uint32_t(3 * t + 1)),
                             edges.edge_of(uint32_t(3 * t + 2))};
      if (!split[e[0]] && !split[e[1]] && !split[e[2]]) {
        emit(v[0], v[1], v[2]);
        continue;
      }
      const uint32_t first = uint32_t(out.size() / 3);
      const int j = longest[t];
      const uint32_t v0 = v[j], v1 = v[(j + 1) % 3], v2 = v[(j + 2) % 3];
      const uint32_t m = mid[e[j]];
      // Halves (v0, m, v2) and (m, v1, v2); each splits again at its marked original edge.
      const uint32_t m12 = mid[e[(j + 1) % 3]], m20 = mid[e[(j + 2) % 3]];
      if (m20 != 0xffffffffu) {
        emit(v0, m, m20);
        emit(m, v2, m20);
      } else {
        emit(v0, m, v2);
      }
      if (m12 != 0xffffffffu) {
        emit(m, v1, m12);
        emit(m, m12, v2);
      } else {
        emit(m, v1, v2);
      }
      for (uint32_t f = first; f < out.size() / 3; ++f)
        fresh.push_back(f);
    }
    mesh.triangles.swap(out);
    r.passes = size_t(pass + 1);
    if (progress) progress(std::min(1.0, double(pass + 1) / 8));
    // Only the new triangles' edges can still be too long: when none is, no further pass
    // (which would sort every edge again only to find nothing to split).
    double made = 0;
    for (size_t lo = 0; lo < fresh.size(); lo += kTickMask + 1) {
      made = std::max(
          made, tbb::parallel_reduce(
                    tbb::blocked_range<size_t>(lo, std::min(fresh.size(), lo + kTickMask + 1), 4096), 0.0,
                    [&](const tbb::blocked_range<size_t>& range, double m) {
                      for (size_t i = range.begin(); i != range.end(); ++i)
                        for (int j = 0; j < 3; ++j)
                          m = std::max(m, length(mesh.triangles[3 * fresh[i] + j],
                                                 mesh.triangles[3 * fresh[i] + (j + 1) % 3]));
                      return m;
                    },
                    [](double a, double b) { return std::max(a, b); }));
      if (progress) progress(at(1));
    }
    if (made <= max_length) {
      r.longest = std::max(kept, made);
      return r;
    }
  }
  // Stopped by the vertex limit or the pass limit: the longest edge left.
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j)
      r.longest = std::max(r.longest, length(mesh.triangles[3 * t + j], mesh.triangles[3 * t + (j + 1) % 3]));
  return r;
}

} // namespace delone
