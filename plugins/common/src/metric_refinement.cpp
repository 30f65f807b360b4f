#include <delone_common/metric_refinement.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace delone {
namespace {

constexpr uint32_t kNone = 0xffffffffu;

// Conforming longest-edge bisection (Rivara) in passes: the edges too long in the metric are
// marked, the marks closed (a triangle with a marked edge splits its longest edge too), the
// midpoints added and the triangles split.
//
// The connectivity is a corner table kept up to date through the splits, not rebuilt: corner
// c = 3 t + j stands for the edge from vertex j of triangle t to vertex j + 1, and ring_[c] is
// the next corner on the same edge (a cycle: two corners inside a manifold, one on a boundary,
// more at a non-manifold edge). A triangle none of whose edges is split is never looked at
// again (its edges were all short), so a pass costs what it splits: armadillo to 400k fine
// vertices took 0.85 s in five passes that rebuilt and sorted an edge table of the whole mesh
// each (the last two to split 2838 and 2 edges).
class MetricRefiner {
public:
  MetricRefiner(SurfaceMesh& mesh, std::vector<MetricTensor>& metric, std::vector<uint64_t>& constrained,
                double max_length, size_t max_vertices, const ProgressFn& progress,
                std::vector<uint32_t>* coarse, size_t coarse_vertices)
      : mesh_(mesh), tri_(mesh.triangles), metric_(metric), constrained_(constrained),
        max_length_(max_length), max_vertices_(max_vertices), progress_(progress), coarse_(coarse),
        coarse_vertices_(coarse_vertices) {}

  MetricRefinement run() {
    reserve_for_result();
    build_rings();
    fresh_.resize(tri_.size() / 3);
    for (uint32_t t = 0; t < fresh_.size(); ++t)
      fresh_[t] = t;
    if (coarse_) coarse_->clear();
    for (pass_ = 0; pass_ < 64; ++pass_) {
      if (coarse_ && mesh_.vertex_count() <= coarse_vertices_) *coarse_ = tri_;
      if (!mark_long_edges()) break;
      const size_t added = close_marks();
      if (mesh_.vertex_count() + added > max_vertices_) {
        r_.limited = true;
        break;
      }
      if (progress_) progress_(at(0.5));
      add_midpoints(added);
      r_.added_vertices += added;
      if (progress_) progress_(at(0.7));
      split_triangles();
      r_.passes = size_t(pass_ + 1);
      if (progress_) progress_(std::min(1.0, double(pass_ + 1) / 8));
    }
    if (pass_ == 64) mark_long_edges(); // the last pass's triangles measured
    // Every corner's length is that of its edge now: each was measured when its triangle was made.
    for (double l : length_)
      r_.longest = std::max(r_.longest, l);
    write_constrained();
    return r_;
  }

private:
  Vec3 vertex(uint32_t v) const { return mesh_.vertex(v); }
  // In a canonical order (the smaller vertex first), so both corners of an edge agree.
  double length(uint32_t a, uint32_t b) const {
    if (b < a) std::swap(a, b);
    return metric_length(metric_[a], metric_[b], sub(vertex(a), vertex(b)));
  }
  double euclid2(uint32_t a, uint32_t b) const {
    const Vec3 e = sub(vertex(a), vertex(b));
    return dot(e, e);
  }
  // Serial loops poll with the pass's fraction so far.
  double at(double part) const { return std::min(1.0, (double(pass_) + part) / 8); }

  // Room for the result, from the metric area: the refinement ends with about 3.6 mu / h^2
  // vertices (armadillo to 229k and to 907k vertices: 3.6 both) and twice as many triangles.
  // Growing the arrays pass by pass copied all of them each time (a third of the refinement's
  // own time at 229k vertices); reserved pages that are never used are never touched.
  void reserve_for_result() {
    const double mu = metric_area(mesh_, metric_);
    const double wanted = double(mesh_.vertex_count()) + 4 * mu / (max_length_ * max_length_);
    if (!std::isfinite(wanted)) return;
    const size_t n = size_t(std::min(wanted, double(max_vertices_)));
    if (n <= mesh_.vertex_count()) return;
    mesh_.positions.reserve(3 * n);
    metric_.reserve(n);
    tri_.reserve(6 * n);
    for (auto* v : {&ring_, &mid_})
      v->reserve(6 * n);
    split_.reserve(6 * n), constrained_corner_.reserve(6 * n), length_.reserve(6 * n);
    longest_.reserve(2 * n), touched_mark_.reserve(2 * n), slot_.reserve(2 * n);
  }

  // The rings of the input's edges, from a sorted edge table (once), and the constrained corners.
  void build_rings() {
    const size_t nc = tri_.size();
    EdgeTableOptions polled;
    polled.poll = progress_, polled.fraction = 0;
    const EdgeTable table(tri_, mesh_.vertex_count(), polled);
    ring_.resize(nc);
    constrained_corner_.assign(nc, 0);
    for (size_t e = 0; e < table.edge_count(); ++e) {
      const auto c = table.corners(e);
      const bool fixed = std::binary_search(constrained_.begin(), constrained_.end(), table.key(e));
      for (size_t i = 0; i < c.size(); ++i) {
        ring_[c[i]] = c[(i + 1) % c.size()];
        constrained_corner_[c[i]] = fixed;
      }
      tick(progress_, e, 0);
    }
    split_.assign(nc, 0);
    mid_.assign(nc, kNone);
    length_.assign(nc, 0);
    longest_.assign(nc / 3, 0);
  }

  // The new triangles' edges measured and the long ones marked; false when none is.
  bool mark_long_edges() {
    std::atomic<bool> any{false};
    parallel_for_polled(fresh_.size(), 1024, progress_, at(0.1),
                        [&](const tbb::blocked_range<size_t>& range) {
                          bool found = false;
                          for (size_t i = range.begin(); i != range.end(); ++i) {
                            const uint32_t t = fresh_[i];
                            double longest = -1;
                            for (uint32_t j = 0; j < 3; ++j) {
                              const uint32_t c = 3 * t + j, a = tri_[c], b = tri_[next_corner(c)];
                              length_[c] = length(a, b);
                              if (length_[c] > max_length_) split_[c] = 1, found = true;
                              // The longest edge in euclidean length (the first of equal ones).
                              if (const double l = euclid2(a, b); l > longest)
                                longest = l, longest_[t] = uint8_t(j);
                            }
                          }
                          if (found) any = true;
                        });
    return any;
  }

  // Marks every corner of c's edge, queueing their triangles.
  void mark_edge(uint32_t c) {
    uint32_t x = c;
    do {
      if (!split_[x]) split_[x] = 1;
      work_.push_back(x / 3);
      x = ring_[x];
    } while (x != c);
  }

  // Closure: a triangle with a split edge splits its longest edge too (terminates: the marks
  // only move to longer edges). Collects the triangles to split (touched_, increasing) and
  // returns how many edges are split.
  size_t close_marks() {
    work_.clear();
    for (uint32_t t : fresh_)
      for (uint32_t c = 3 * t; c < 3 * t + 3; ++c)
        if (split_[c]) mark_edge(c); // its other corners too, if their triangles are old
    touched_.clear();
    for (size_t step = 0; !work_.empty(); ++step) {
      tick(progress_, step, at(0.3));
      const uint32_t t = work_.back();
      work_.pop_back();
      if (!is_touched(t)) touched_.push_back(t), touched_flag(t) = 1;
      const uint32_t e = 3 * t + longest_[t];
      if (!split_[e]) mark_edge(e);
    }
    std::sort(touched_.begin(), touched_.end());
    // Each edge once: at the ring's smallest corner.
    size_t added = 0;
    for (uint32_t t : touched_)
      for (uint32_t c = 3 * t; c < 3 * t + 3; ++c)
        if (split_[c] && leads(c)) ++added;
    return added;
  }

  // Room for `more` elements, growing geometrically: an exact reserve per pass copies the
  // whole array each pass.
  template <class Vector> static void grow(Vector& v, size_t more) {
    if (v.size() + more > v.capacity()) v.reserve(std::max(v.size() + more, v.capacity() + v.capacity() / 2));
  }

  bool leads(uint32_t c) const {
    for (uint32_t x = ring_[c]; x != c; x = ring_[x])
      if (x < c) return false;
    return true;
  }
  bool is_touched(uint32_t t) const { return t < touched_mark_.size() && touched_mark_[t]; }
  uint8_t& touched_flag(uint32_t t) {
    if (touched_mark_.size() <= t) touched_mark_.resize(tri_.size() / 3, 0);
    return touched_mark_[t];
  }

  // Midpoints in the order of the triangles split, with the average tensor of the edge's ends.
  void add_midpoints(size_t added) {
    grow(mesh_.positions, 3 * added);
    grow(metric_, added);
    for (size_t i = 0; i < touched_.size(); ++i) {
      tick(progress_, i, at(0.5));
      for (uint32_t c = 3 * touched_[i]; c < 3 * touched_[i] + 3; ++c) {
        if (!split_[c] || mid_[c] != kNone) continue;
        const uint32_t a = tri_[c], b = tri_[next_corner(c)], m = uint32_t(mesh_.vertex_count());
        const Vec3 p = scale(0.5, add(vertex(a), vertex(b)));
        mesh_.positions.insert(mesh_.positions.end(), p.begin(), p.end());
        MetricTensor tensor;
        for (size_t k = 0; k < 6; ++k)
          tensor[k] = 0.5 * (metric_[a][k] + metric_[b][k]);
        metric_.push_back(tensor);
        uint32_t x = c;
        do {
          mid_[x] = m;
          x = ring_[x];
        } while (x != c);
      }
    }
  }

  // Each touched triangle: halved at its longest edge's midpoint, each half split again at its
  // marked original edge, the winding kept; the first child takes the parent's place, the others
  // are appended. Then the rings: of the halves of each split edge (the half at each end of an
  // edge pairs with the other corners' halves at that end), of the kept edges (to their
  // triangles' new corners) and of the edges inside the parents.
  void split_triangles() {
    const size_t nt = tri_.size() / 3;
    // Per touched triangle: its old vertices and corners' edges (rewritten in place below).
    old_.resize(3 * touched_.size());
    old_ring_.resize(3 * touched_.size());
    old_constrained_.resize(3 * touched_.size());
    slot_.resize(nt, kNone);
    for (size_t i = 0; i < touched_.size(); ++i) {
      const uint32_t t = touched_[i];
      slot_[t] = uint32_t(i);
      for (uint32_t j = 0; j < 3; ++j) {
        old_[3 * i + j] = tri_[3 * t + j];
        old_ring_[3 * i + j] = ring_[3 * t + j];
        old_constrained_[3 * i + j] = constrained_corner_[3 * t + j];
      }
    }
    first_half_.resize(3 * touched_.size());
    second_half_.resize(3 * touched_.size());
    inner_.clear();
    fresh_.clear();
    grow(tri_, 9 * touched_.size()); // at most three more triangles each
    inner_.reserve(3 * touched_.size());
    fresh_.reserve(4 * touched_.size());
    auto emit = [&](uint32_t parent, bool first, uint32_t a, uint32_t b, uint32_t c) {
      uint32_t t = parent;
      if (!first) {
        t = uint32_t(tri_.size() / 3);
        tri_.insert(tri_.end(), {a, b, c});
      } else {
        tri_[3 * t] = a, tri_[3 * t + 1] = b, tri_[3 * t + 2] = c;
      }
      fresh_.push_back(t);
      return 3 * t;
    };
    for (size_t i = 0; i < touched_.size(); ++i) {
      tick(progress_, i, at(0.7));
      const uint32_t t = touched_[i];
      const int j = longest_[t];
      const uint32_t cj = 3 * t + uint32_t(j), c1 = 3 * t + uint32_t(j + 1) % 3,
                     c2 = 3 * t + uint32_t(j + 2) % 3;
      const uint32_t v0 = tri_[cj], v1 = tri_[c1], v2 = tri_[c2];
      const uint32_t m = mid_[cj], m12 = mid_[c1], m20 = mid_[c2];
      // Slots of the old corners' halves: [0] at the corner's start vertex, [1] at its end.
      uint32_t* half_j[2] = {&first_half_[3 * i + uint32_t(j)], &second_half_[3 * i + uint32_t(j)]};
      uint32_t* half_1[2] = {&first_half_[3 * i + uint32_t(j + 1) % 3],
                             &second_half_[3 * i + uint32_t(j + 1) % 3]};
      uint32_t* half_2[2] = {&first_half_[3 * i + uint32_t(j + 2) % 3],
                             &second_half_[3 * i + uint32_t(j + 2) % 3]};
      uint32_t to_v2 = kNone; // the corner m -> v2 (on the side of v0), paired with v2 -> m below
      if (m20 != kNone) {
        const uint32_t a = emit(t, true, v0, m, m20);  // v0->m, m->m20, m20->v0
        const uint32_t b = emit(t, false, m, v2, m20); // m->v2, v2->m20, m20->m
        *half_j[0] = a, *half_2[1] = a + 2, *half_2[0] = b + 1;
        inner_.push_back({a + 1, b + 2});
        to_v2 = b;
      } else {
        const uint32_t a = emit(t, true, v0, m, v2); // v0->m, m->v2, v2->v0
        *half_j[0] = a, *half_2[0] = *half_2[1] = a + 2;
        to_v2 = a + 1;
      }
      if (m12 != kNone) {
        const uint32_t c = emit(t, false, m, v1, m12); // m->v1, v1->m12, m12->m
        const uint32_t d = emit(t, false, m, m12, v2); // m->m12, m12->v2, v2->m
        *half_j[1] = c, *half_1[0] = c + 1, *half_1[1] = d + 1;
        inner_.push_back({c + 2, d});
        inner_.push_back({to_v2, d + 2});
      } else {
        const uint32_t c = emit(t, false, m, v1, v2); // m->v1, v1->v2, v2->m
        *half_j[1] = c, *half_1[0] = *half_1[1] = c + 1;
        inner_.push_back({to_v2, c + 2});
      }
    }
    const size_t nc = tri_.size();
    // The halves' new rings, computed from the old ones before any is overwritten.
    auto old_vertex = [&](uint32_t c) {
      const uint32_t s = slot_[c / 3];
      return s == kNone ? tri_[c] : old_[3 * s + c % 3];
    };
    auto old_end = [&](uint32_t c) { // the vertex corner c's edge ends at
      const uint32_t n = next_corner(c), s = slot_[c / 3];
      return s == kNone ? tri_[n] : old_[3 * s + n % 3];
    };
    auto at_vertex = [&](uint32_t c, uint32_t v) { // c's part of its edge touching v
      const uint32_t s = slot_[c / 3];
      if (s == kNone) return c;
      const uint32_t k = 3 * s + c % 3;
      return old_vertex(c) == v ? first_half_[k] : second_half_[k];
    };
    auto old_ring = [&](uint32_t c) {
      const uint32_t s = slot_[c / 3];
      return s == kNone ? ring_[c] : old_ring_[3 * s + c % 3];
    };
    ring_.resize(nc);
    // An edge of one or two triangles (all but non-manifold ones): written at once, each
    // corner's halves from its own walk, and an untouched partner (its edge not split) from the
    // touched one's, whose old rings are read from the copy above. Larger rings are walked from
    // each touched corner and written after all reads.
    updates_.clear();
    for (size_t i = 0; i < touched_.size(); ++i)
      for (uint32_t c = 3 * touched_[i]; c < 3 * touched_[i] + 3; ++c) {
        const uint32_t y = old_ring(c), a = old_vertex(c), b = old_end(c);
        if (y == c || old_ring(y) == c) {
          ring_[at_vertex(c, a)] = at_vertex(y, a);
          ring_[at_vertex(c, b)] = at_vertex(y, b);
          if (slot_[y / 3] == kNone && y != c) ring_[y] = at_vertex(c, a);
          continue;
        }
        uint32_t x = c;
        do {
          const uint32_t z = old_ring(x), xa = old_vertex(x), xb = old_end(x);
          updates_.push_back({at_vertex(x, xa), at_vertex(z, xa)});
          updates_.push_back({at_vertex(x, xb), at_vertex(z, xb)});
          x = z;
        } while (x != c);
      }
    // The new corners' constrained flags: the halves of a constrained edge are constrained.
    constrained_corner_.resize(nc, 0);
    for (uint32_t t : touched_)
      std::fill_n(constrained_corner_.begin() + 3 * t, 3, 0);
    for (size_t i = 0; i < touched_.size(); ++i)
      for (uint32_t j = 0; j < 3; ++j)
        if (old_constrained_[3 * i + j])
          constrained_corner_[first_half_[3 * i + j]] = constrained_corner_[second_half_[3 * i + j]] = 1;
    for (const auto& [from, to] : updates_)
      ring_[from] = to;
    for (const auto& [a, b] : inner_)
      ring_[a] = b, ring_[b] = a;
    split_.resize(nc, 0);
    mid_.resize(nc, kNone);
    length_.resize(nc, 0);
    longest_.resize(nc / 3, 0);
    for (uint32_t t : touched_) {
      slot_[t] = kNone, touched_mark_[t] = 0;
      for (uint32_t c = 3 * t; c < 3 * t + 3; ++c)
        split_[c] = 0, mid_[c] = kNone;
    }
  }

  void write_constrained() {
    constrained_.clear();
    for (uint32_t c = 0; c < tri_.size(); ++c)
      if (constrained_corner_[c]) constrained_.push_back(edge_key(tri_[c], tri_[next_corner(c)]));
    std::sort(constrained_.begin(), constrained_.end());
    constrained_.erase(std::unique(constrained_.begin(), constrained_.end()), constrained_.end());
  }

  SurfaceMesh& mesh_;
  std::vector<uint32_t>& tri_;
  std::vector<MetricTensor>& metric_;
  std::vector<uint64_t>& constrained_;
  const double max_length_;
  const size_t max_vertices_;
  const ProgressFn& progress_;
  std::vector<uint32_t>* coarse_;
  const size_t coarse_vertices_;
  int pass_ = 0;
  MetricRefinement r_;
  std::vector<uint32_t> ring_, mid_;                // per corner
  std::vector<uint8_t> split_, constrained_corner_; // per corner
  std::vector<double> length_;                      // per corner, in the metric
  std::vector<uint8_t> longest_, touched_mark_;     // per triangle
  std::vector<uint32_t> slot_;                      // per triangle: its place in touched_
  std::vector<uint32_t> fresh_, work_, touched_;    // triangles
  std::vector<uint32_t> old_, old_ring_, first_half_, second_half_;
  std::vector<uint8_t> old_constrained_;
  std::vector<std::pair<uint32_t, uint32_t>> inner_, updates_;
};

} // namespace

MetricRefinement refine_to_metric(SurfaceMesh& mesh, std::vector<MetricTensor>& metric,
                                  std::vector<uint64_t>& constrained, double max_length, size_t max_vertices,
                                  const ProgressFn& progress, std::vector<uint32_t>* coarse,
                                  size_t coarse_vertices) {
  return MetricRefiner(mesh, metric, constrained, max_length, max_vertices, progress, coarse, coarse_vertices)
      .run();
}

} // namespace delone
