#include <delone_common/metric_refinement.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

namespace delone {
namespace {

constexpr uint32_t kNone = 0xffffffffu;

// Conforming longest-edge bisection (Rivara) in passes: the edges too long in the metric are
// marked, the marks closed (a triangle with a marked edge splits its longest edge too), the
// midpoints added and the triangles split. The buffers live across passes: fresh ones per pass
// spent most of the refinement in page faults on large inputs.
class MetricRefiner {
public:
  MetricRefiner(SurfaceMesh& mesh, std::vector<MetricTensor>& metric, std::vector<uint64_t>& constrained,
                double max_length, size_t max_vertices, const ProgressFn& progress)
      : mesh_(mesh), metric_(metric), constrained_(constrained), max_length_(max_length),
        max_vertices_(max_vertices), progress_(progress) {}

  MetricRefinement run() {
    for (pass_ = 0; pass_ < 64; ++pass_) {
      const size_t nt = mesh_.triangle_count();
      size_t marked = mark_long_edges();
      if (marked == 0) {
        r_.longest = edge_length_.empty() ? 0 : *std::max_element(edge_length_.begin(), edge_length_.end());
        return r_;
      }
      marked += close_marks(nt);
      if (mesh_.vertex_count() + marked > max_vertices_) {
        r_.limited = true;
        break;
      }
      if (progress_) progress_(at(0.6));
      add_midpoints(marked);
      r_.added_vertices += marked;
      // The edges that stay: all at most max_length.
      double kept = 0;
      for (size_t e = 0; e < edges_.edge_count(); ++e)
        if (!split_[e]) kept = std::max(kept, edge_length_[e]);
      if (progress_) progress_(at(0.8));
      split_triangles(nt);
      r_.passes = size_t(pass_ + 1);
      if (progress_) progress_(std::min(1.0, double(pass_ + 1) / 8));
      // Only the new triangles' edges can still be too long: when none is, no further pass
      // (which would sort every edge again only to find nothing to split).
      const double made = longest_new_edge();
      if (made <= max_length_) {
        r_.longest = std::max(kept, made);
        return r_;
      }
    }
    // Stopped by the vertex limit or the pass limit: the longest edge left.
    for (size_t t = 0; t < mesh_.triangle_count(); ++t)
      for (int j = 0; j < 3; ++j)
        r_.longest =
            std::max(r_.longest, length(mesh_.triangles[3 * t + j], mesh_.triangles[3 * t + (j + 1) % 3]));
    return r_;
  }

private:
  double length(uint32_t a, uint32_t b) const {
    return metric_length(metric_[a], metric_[b], sub(mesh_.vertex(a), mesh_.vertex(b)));
  }
  double euclid2(uint32_t a, uint32_t b) const {
    const Vec3 e = sub(mesh_.vertex(a), mesh_.vertex(b));
    return dot(e, e);
  }
  // Serial loops poll with the pass's fraction so far.
  double at(double part) const { return std::min(1.0, (double(pass_) + part) / 8); }
  uint32_t edge(size_t t, int j) const { return edges_.edge_of(uint32_t(3 * t + size_t(j))); }

  // This pass's edges (a pass over a large mesh takes about a second: its steps report), the
  // long ones marked; returns how many.
  size_t mark_long_edges() {
    EdgeTableOptions with_corners;
    with_corners.corner_edges = true, with_corners.poll = progress_, with_corners.fraction = at(0.1);
    edges_.build(mesh_.triangles, mesh_.vertex_count(), with_corners);
    if (progress_) progress_(at(0.3));
    const size_t ne = edges_.edge_count();
    split_.assign(ne, 0);
    edge_length_.resize(ne);
    parallel_for_polled(ne, 4096, progress_, at(0.3), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t e = range.begin(); e != range.end(); ++e) {
        edge_length_[e] = length(edges_.low(e), edges_.high(e));
        split_[e] = edge_length_[e] > max_length_;
      }
    });
    return size_t(std::count(split_.begin(), split_.end(), uint8_t(1)));
  }

  // Closure: a triangle with a split edge splits its longest edge too (terminates: the marks
  // only move to longer edges). Returns how many edges it marked.
  size_t close_marks(size_t nt) {
    longest_.resize(nt);
    for (size_t t = 0; t < nt; ++t) {
      double bl = -1;
      for (int j = 0; j < 3; ++j) {
        const double l = euclid2(mesh_.triangles[3 * t + j], mesh_.triangles[3 * t + (j + 1) % 3]);
        if (l > bl) bl = l, longest_[t] = uint8_t(j);
      }
      tick(progress_, t, at(0.4));
    }
    work_.clear();
    for (size_t t = 0; t < nt; ++t) {
      if (split_[edge(t, 0)] || split_[edge(t, 1)] || split_[edge(t, 2)]) work_.push_back(uint32_t(t));
      tick(progress_, t, at(0.5));
    }
    size_t marked = 0;
    for (size_t step = 0; !work_.empty(); ++step) {
      tick(progress_, step, at(0.5));
      const uint32_t t = work_.back();
      work_.pop_back();
      const uint32_t e = edge(t, longest_[t]);
      if (split_[e]) continue;
      split_[e] = 1, ++marked;
      for (uint32_t c : edges_.corners(e))
        work_.push_back(c / 3);
    }
    return marked;
  }

  // Midpoints in edge order (sorted keys: deterministic), with the average tensor of the
  // edge's ends; both halves of a split constrained edge are constrained.
  void add_midpoints(size_t marked) {
    const size_t ne = edges_.edge_count();
    mesh_.positions.reserve(mesh_.positions.size() + 3 * marked);
    metric_.reserve(metric_.size() + marked);
    mid_.assign(ne, kNone);
    fixed_next_.clear();
    fixed_next_.reserve(constrained_.size() + marked);
    for (size_t e = 0; e < ne; ++e) {
      tick(progress_, e, at(0.6));
      const bool c = std::binary_search(constrained_.begin(), constrained_.end(), edges_.key(e));
      const uint32_t a = edges_.low(e), b = edges_.high(e);
      if (!split_[e]) {
        if (c) fixed_next_.push_back(edges_.key(e));
        continue;
      }
      const uint32_t m = uint32_t(mesh_.vertex_count());
      const Vec3 p = scale(0.5, add(mesh_.vertex(a), mesh_.vertex(b)));
      mesh_.positions.insert(mesh_.positions.end(), p.begin(), p.end());
      MetricTensor t;
      for (size_t c6 = 0; c6 < 6; ++c6)
        t[c6] = 0.5 * (metric_[a][c6] + metric_[b][c6]);
      metric_.push_back(t);
      mid_[e] = m;
      if (c) {
        fixed_next_.push_back(edge_key(a, m));
        fixed_next_.push_back(edge_key(m, b));
      }
    }
    std::sort(fixed_next_.begin(), fixed_next_.end());
    constrained_.swap(fixed_next_);
  }

  // Each triangle with a split edge: halved at its longest edge's midpoint, each half split
  // again at its marked original edge. The winding is kept.
  void split_triangles(size_t nt) {
    out_.clear();
    out_.reserve(mesh_.triangles.size() * 2);
    fresh_.clear();
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) { out_.insert(out_.end(), {a, b, c}); };
    for (size_t t = 0; t < nt; ++t) {
      tick(progress_, t, at(0.8));
      const uint32_t* v = &mesh_.triangles[3 * t];
      const uint32_t e[3] = {edge(t, 0), edge(t, 1), edge(t, 2)};
      if (!split_[e[0]] && !split_[e[1]] && !split_[e[2]]) {
        emit(v[0], v[1], v[2]);
        continue;
      }
      const uint32_t first = uint32_t(out_.size() / 3);
      const int j = longest_[t];
      const uint32_t v0 = v[j], v1 = v[(j + 1) % 3], v2 = v[(j + 2) % 3];
      const uint32_t m = mid_[e[j]];
      // Halves (v0, m, v2) and (m, v1, v2).
      const uint32_t m12 = mid_[e[(j + 1) % 3]], m20 = mid_[e[(j + 2) % 3]];
      if (m20 != kNone) {
        emit(v0, m, m20);
        emit(m, v2, m20);
      } else {
        emit(v0, m, v2);
      }
      if (m12 != kNone) {
        emit(m, v1, m12);
        emit(m, m12, v2);
      } else {
        emit(m, v1, v2);
      }
      for (uint32_t f = first; f < out_.size() / 3; ++f)
        fresh_.push_back(f);
    }
    mesh_.triangles.swap(out_);
  }

  // The longest edge of this pass's new triangles, in the metric.
  double longest_new_edge() const {
    double made = 0;
    for (size_t lo = 0; lo < fresh_.size(); lo += kTickMask + 1) {
      made = std::max(
          made, tbb::parallel_reduce(
                    tbb::blocked_range<size_t>(lo, std::min(fresh_.size(), lo + kTickMask + 1), 4096), 0.0,
                    [&](const tbb::blocked_range<size_t>& range, double m) {
                      for (size_t i = range.begin(); i != range.end(); ++i)
                        for (int j = 0; j < 3; ++j)
                          m = std::max(m, length(mesh_.triangles[3 * fresh_[i] + j],
                                                 mesh_.triangles[3 * fresh_[i] + (j + 1) % 3]));
                      return m;
                    },
                    [](double a, double b) { return std::max(a, b); }));
      if (progress_) progress_(at(1));
    }
    return made;
  }

  SurfaceMesh& mesh_;
  std::vector<MetricTensor>& metric_;
  std::vector<uint64_t>& constrained_;
  const double max_length_;
  const size_t max_vertices_;
  const ProgressFn& progress_;
  int pass_ = 0;
  MetricRefinement r_;
  EdgeTable edges_;
  std::vector<uint32_t> work_, mid_, out_;
  std::vector<uint64_t> fixed_next_;
  std::vector<uint8_t> split_, longest_;
  std::vector<double> edge_length_;
  std::vector<uint32_t> fresh_; // triangles made by this pass's splits
};

} // namespace

MetricRefinement refine_to_metric(SurfaceMesh& mesh, std::vector<MetricTensor>& metric,
                                  std::vector<uint64_t>& constrained, double max_length, size_t max_vertices,
                                  const ProgressFn& progress) {
  return MetricRefiner(mesh, metric, constrained, max_length, max_vertices, progress).run();
}

} // namespace delone
