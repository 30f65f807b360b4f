#include <delone_common/edge_table.hpp>
#include <delone_common/farthest_point_sampling.hpp>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <thread>

namespace delone {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kNone = 0xffffffffu;
} // namespace

MetricGraph build_metric_graph(const SurfaceMesh& mesh, const std::vector<MetricTensor>& metric,
                               const std::vector<uint64_t>& constrained,
                               const std::function<void(double)>& progress) {
  const size_t n = mesh.vertex_count();
  const std::vector<uint32_t>& tri = mesh.triangles;
  // Mesh edges only: shortcuts across faces would shorten paths but let a cell jump over its
  // neighbour's vertices, making pieces the dual cannot see. Each vertex's neighbours through
  // its triangles, with repeats (an edge of two triangles is seen twice from each end), sorted
  // per vertex: the repeats count the edge's triangles. (An edge table sorted whole took 0.3 s
  // and 200 MB on 900k vertices.)
  std::vector<uint32_t> start(n + 1, 0);
  for (size_t c = 0; c < tri.size(); ++c) {
    const uint32_t a = tri[c], b = tri[next_corner(uint32_t(c))];
    if (a != b) ++start[a + 1], ++start[b + 1];
    tick(progress, c, 0);
  }
  for (size_t v = 0; v < n; ++v)
    start[v + 1] += start[v];
  std::vector<uint32_t> seen(start[n]);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t c = 0; c < tri.size(); ++c) {
      const uint32_t a = tri[c], b = tri[next_corner(uint32_t(c))];
      if (a != b) seen[fill[a]++] = b, seen[fill[b]++] = a;
      tick(progress, c, 0.1);
    }
  }
  if (progress) progress(0.3);
  MetricGraph g;
  g.offset.assign(n + 1, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v) {
      std::sort(seen.begin() + start[v], seen.begin() + start[v + 1]);
      uint32_t distinct = 0;
      for (uint32_t i = start[v]; i < start[v + 1]; ++i)
        distinct += i == start[v] || seen[i] != seen[i - 1];
      g.offset[v + 1] = distinct;
    }
  });
  for (size_t v = 0; v < n; ++v)
    g.offset[v + 1] += g.offset[v];
  if (progress) progress(0.5);
  const size_t entries = g.offset[n];
  g.target.resize(entries);
  g.weight.resize(entries);
  g.edge_constrained.assign(entries, 0);
  g.edge_boundary.assign(entries, 0);
  g.vertex_constrained.assign(n, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v) {
      uint32_t e = g.offset[v];
      for (uint32_t i = start[v]; i < start[v + 1];) {
        uint32_t j = i + 1;
        while (j < start[v + 1] && seen[j] == seen[i])
          ++j;
        const uint32_t w = seen[i], a = std::min(uint32_t(v), w), b = std::max(uint32_t(v), w);
        g.target[e] = w;
        g.edge_boundary[e] = j - i == 1; // seen once from each end: one triangle
        // In the same order from both ends, so the two directions weigh the same.
        g.weight[e] = metric_length(metric[a], metric[b], sub(mesh.vertex(a), mesh.vertex(b)));
        if (!constrained.empty() &&
            std::binary_search(constrained.begin(), constrained.end(), edge_key(a, b)))
          g.edge_constrained[e] = 1, g.vertex_constrained[v] = 1;
        ++e, i = j;
      }
    }
  });
  if (progress) progress(0.9);
  return g;
}

FarthestPointSampler::FarthestPointSampler(const MetricGraph& graph)
    : g_(graph), dist_(graph.vertex_count(), kInf), owner_(graph.vertex_count(), kNone),
      positive_weights_(
          std::all_of(graph.weight.begin(), graph.weight.end(), [](double w) { return w > 0; })) {
  rebuild_heap(); // every vertex, unreached, so components without a site are found first
}

namespace {
// Vertices on kept curves are reached only along them: cells never cross a crease.
bool walkable(const MetricGraph& g, uint32_t e) {
  return !g.vertex_constrained[g.target[e]] || g.edge_constrained[e];
}

// Dijkstra's loop over what queue holds: pops, skips stale entries, and relaxes the walkable
// edges to vertices keep(w) accepts, handing the cell on.
template <class Keep>
void settle(const MetricGraph& g, RadixHeap& queue, std::vector<double>& dist, std::vector<uint32_t>& owner,
            Keep keep, const std::function<void()>& poll = {}) {
  for (size_t step = 0; !queue.empty(); ++step) {
    if (poll && (step & kTickMask) == kTickMask) poll();
    const auto [d, u] = queue.pop();
    if (d > dist[u]) continue;
    for (uint32_t e = g.offset[u]; e < g.offset[u + 1]; ++e) {
      const uint32_t w = g.target[e];
      if (!keep(w) || !walkable(g, e)) continue;
      const double nd = d + g.weight[e];
      if (nd < dist[w]) {
        dist[w] = nd, owner[w] = owner[u];
        queue.push(nd, w);
      }
    }
  }
}
constexpr auto every_vertex = [](uint32_t) { return true; };
} // namespace

bool FarthestPointSampler::relax(uint32_t u, double d) {
  bool peak = true;
  for (uint32_t e = g_.offset[u]; e < g_.offset[u + 1]; ++e) {
    const uint32_t w = g_.target[e];
    // With positive weights a neighbour farther than u now stays farther (any later path to it
    // is longer than d), and one not farther never becomes so: u's final neighbourhood is
    // known here, without a second pass over it.
    if (dist_[w] > d && (!mask_ || (*mask_)[w])) peak = false;
    if (!walkable(g_, e)) continue;
    const double nd = d + g_.weight[e];
    if (nd < dist_[w]) {
      dist_[w] = nd;
      owner_[w] = owner_[u];
      queue_.push(nd, w);
    }
  }
  return peak && positive_weights_;
}

size_t FarthestPointSampler::insert(uint32_t v) {
  const uint32_t site = uint32_t(sites_.size());
  insertion_radius_.push_back(dist_[v]);
  sites_.push_back(v);
  size_t changed = 0;
  queue_.clear();
  settled_.clear();
  peak_.clear();
  dist_[v] = 0;
  owner_[v] = site;
  queue_.push(0.0, v);
  while (!queue_.empty()) {
    const auto [d, u] = queue_.pop();
    if (d > dist_[u] || owner_[u] != site) continue;
    ++changed;
    settled_.push_back(u);
    peak_.push_back(relax(u, d));
    if (poll_ && (changed & 0xFFFF) == 0) poll_();
  }
  // The farthest vertex is a local maximum of the distance field, and only the new cell and
  // its rim can have become one: only those enter the lazy max-heap (far fewer than all the
  // settled vertices).
  auto offer = [&](uint32_t u) {
    if ((!mask_ || (*mask_)[u]) && local_max(u)) {
      far_.push_back({dist_[u], u});
      std::push_heap(far_.begin(), far_.end());
    }
  };
  for (size_t i = 0; i < settled_.size(); ++i) {
    const uint32_t u = settled_[i];
    if (poll_ && (i & kTickMask) == kTickMask) poll_();
    // Known a peak during the Dijkstra; else (zero weights) measured now.
    if (peak_[i] || !positive_weights_) offer(u);
    for (uint32_t e = g_.offset[u]; e < g_.offset[u + 1]; ++e)
      if (owner_[g_.target[e]] != site) offer(g_.target[e]);
  }
  if (far_.size() > 4 * dist_.size() + 1024) rebuild_heap();
  return changed;
}

void FarthestPointSampler::reset(const std::vector<uint32_t>& sites) {
  std::fill(dist_.begin(), dist_.end(), kInf);
  std::fill(owner_.begin(), owner_.end(), kNone);
  sites_ = sites;
  insertion_radius_.assign(sites.size(), kInf);
  // Two halves of the vertex numbering (spatially coherent: the fine vertices are in Morton
  // order), each a multi-source Dijkstra of its own sites on its own core, restricted to its
  // half; then one Dijkstra from every edge across the cut that shortens a path, which
  // reaches only the vertices near the cut whose nearest site is on the other side. Exact:
  // a shortest path's first crossing starts from an exact distance, and each later stretch
  // within a half is either already there or relaxed again. (The Lloyd step's full reset on
  // 1M triangles: the smoothing stage 0.31 -> 0.20 s.)
  const uint32_t n = uint32_t(dist_.size()), cut = n / 2;
  // The poll may be called on this thread only: the half this thread settles polls.
  const std::thread::id caller = std::this_thread::get_id();
  const std::function<void()> poll_here = [&] {
    if (poll_ && std::this_thread::get_id() == caller) poll_();
  };
  auto half = [&](uint32_t lo, uint32_t hi) {
    RadixHeap queue;
    // Pushed last first: the first site comes out first among the zero keys.
    for (uint32_t s = uint32_t(sites.size()); s-- > 0;)
      if (sites[s] >= lo && sites[s] < hi) {
        dist_[sites[s]] = 0;
        owner_[sites[s]] = s;
        queue.push(0.0, sites[s]);
      }
    settle(
        g_, queue, dist_, owner_, [&](uint32_t w) { return w >= lo && w < hi; }, poll_here);
  };
  tbb::parallel_invoke([&] { half(0, cut); }, [&] { half(cut, n); });
  if (poll_) poll_();
  queue_.clear();
  for (uint32_t u = 0; u < n; ++u) {
    if (poll_ && (u & kTickMask) == kTickMask) poll_();
    if (dist_[u] == kInf) continue;
    for (uint32_t e = g_.offset[u]; e < g_.offset[u + 1]; ++e) {
      const uint32_t w = g_.target[e];
      if ((u < cut) == (w < cut) || !walkable(g_, e)) continue;
      const double nd = dist_[u] + g_.weight[e];
      if (nd < dist_[w]) {
        dist_[w] = nd;
        owner_[w] = owner_[u];
        queue_.push(nd, w);
      }
    }
  }
  settle(g_, queue_, dist_, owner_, every_vertex, poll_);
  rebuild_heap();
}

void update_cells(const MetricGraph& g, const std::vector<uint32_t>& sites, const std::vector<uint8_t>& dirty,
                  std::vector<uint32_t>& owner, std::vector<double>& distance) {
  const size_t n = g.vertex_count();
  for (size_t v = 0; v < n; ++v)
    if (owner[v] >= sites.size() || dirty[owner[v]]) owner[v] = kNone, distance[v] = kInf;
  // Seeds: the dirty sites, and the clean vertices beside a cleared one at their (exact)
  // distances; all pushed before the first pop, as the radix heap needs.
  RadixHeap queue;
  for (uint32_t v = 0; v < n; ++v) {
    if (owner[v] == kNone) continue;
    for (uint32_t e = g.offset[v]; e < g.offset[v + 1]; ++e)
      if (owner[g.target[e]] == kNone) {
        queue.push(distance[v], v);
        break;
      }
  }
  for (uint32_t s = uint32_t(sites.size()); s-- > 0;)
    if (dirty[s]) {
      distance[sites[s]] = 0, owner[sites[s]] = s;
      queue.push(0.0, sites[s]);
    }
  settle(g, queue, distance, owner, every_vertex);
}

bool FarthestPointSampler::local_max(uint32_t u) const { // among the candidates
  for (uint32_t e = g_.offset[u]; e < g_.offset[u + 1]; ++e) {
    const uint32_t w = g_.target[e];
    if (dist_[w] > dist_[u] && (!mask_ || (*mask_)[w])) return false;
  }
  return true;
}

void FarthestPointSampler::rebuild_heap() {
  // The local maxima only: after a reset a few per cell, not every vertex to be popped stale.
  far_.clear();
  for (uint32_t i = 0; i < dist_.size(); ++i) {
    if ((!mask_ || (*mask_)[i]) && local_max(i)) far_.push_back({dist_[i], i});
    if (poll_ && (i & kTickMask) == kTickMask) poll_();
  }
  std::make_heap(far_.begin(), far_.end());
}

void FarthestPointSampler::set_candidates(const std::vector<uint8_t>* mask) {
  mask_ = mask;
  rebuild_heap();
}

uint32_t FarthestPointSampler::farthest() {
  if (dist_.empty()) return 0;
  // Unreached vertices (another component, a constraint curve without a site) come first.
  for (size_t step = 0;; ++step) {
    if (far_.empty()) return 0; // no candidate at all
    const auto [d, u] = far_.front();
    if (d == dist_[u]) return u;
    if (poll_ && (step & kTickMask) == kTickMask) poll_(); // after an insertion swept most of the graph
    std::pop_heap(far_.begin(), far_.end());
    far_.pop_back();
  }
}

std::vector<double> nearest_site_distances(const MetricGraph& g, const std::vector<uint32_t>& sites,
                                           const ProgressFn& poll) {
  const size_t n = g.vertex_count();
  std::vector<int32_t> site_of(n, -1);
  for (size_t s = 0; s < sites.size(); ++s)
    site_of[sites[s]] = int32_t(s);
  std::vector<double> result(sites.size(), kInf);
  tbb::enumerable_thread_specific<std::vector<double>> scratch;
  parallel_for_polled(
      sites.size(), 64, poll, 0,
      [&](const tbb::blocked_range<size_t>& r) {
        // One distance array per thread, reset sparsely after each site.
        std::vector<double>& dist = scratch.local();
        if (dist.size() != n) dist.assign(n, kInf);
        RadixHeap queue;
        for (size_t s = r.begin(); s != r.end(); ++s) {
          queue.clear();
          std::vector<uint32_t> seen;
          dist[sites[s]] = 0;
          seen.push_back(sites[s]);
          queue.push(0.0, sites[s]);
          while (!queue.empty()) {
            const auto [d, u] = queue.pop();
            if (d > dist[u]) continue;
            if (site_of[u] >= 0 && size_t(site_of[u]) != s) {
              result[s] = d;
              break;
            }
            for (uint32_t e = g.offset[u]; e < g.offset[u + 1]; ++e) {
              const uint32_t w = g.target[e];
              if (!walkable(g, e)) continue;
              const double nd = d + g.weight[e];
              if (nd < dist[w]) {
                if (dist[w] == kInf) seen.push_back(w);
                dist[w] = nd;
                queue.push(nd, w);
              }
            }
          }
          for (uint32_t u : seen)
            dist[u] = kInf;
        }
      },
      1024);
  return result;
}

double packing_distance(const MetricGraph& g, const std::vector<uint32_t>& sites,
                        const std::vector<uint32_t>& owner, const std::vector<double>& distance,
                        const ProgressFn& poll) {
  if (std::any_of(g.vertex_constrained.begin(), g.vertex_constrained.end(),
                  [](uint8_t c) { return c != 0; })) {
    const std::vector<double> nearest = nearest_site_distances(g, sites, poll);
    return nearest.empty() ? kInf : *std::min_element(nearest.begin(), nearest.end());
  }
  const size_t n = g.vertex_count();
  double best = kInf;
  for (uint32_t u = 0; u < n; ++u) {
    tick(poll, u, 0);
    if (owner[u] >= sites.size()) continue;
    for (uint32_t e = g.offset[u]; e < g.offset[u + 1]; ++e) {
      const uint32_t w = g.target[e];
      if (w > u && owner[w] < sites.size() && owner[w] != owner[u])
        best = std::min(best, distance[u] + g.weight[e] + distance[w]);
    }
  }
  return best;
}

} // namespace delone
