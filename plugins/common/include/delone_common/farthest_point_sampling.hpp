// Greedy farthest-point sampling (Gonzalez 1985; paper 001 section 2) over the vertices of a
// fine mesh, with distances geodesic in a metric: Dijkstra over the mesh's edges weighted by
// their metric length.
#pragma once

#include <delone_common/metric_refinement.hpp>
#include <delone_common/radix_heap.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace delone {

// The fine mesh's edge graph in compressed rows, both directions. Constrained vertices (on a
// boundary or a kept crease) are reached only along constrained edges, so the constraint
// curves are sampled by distances measured along them and no cell crosses a crease.
struct MetricGraph {
  std::vector<uint32_t> offset; // vertex count + 1
  std::vector<uint32_t> target;
  std::vector<double> weight;
  std::vector<uint8_t> edge_constrained;   // per entry of target
  std::vector<uint8_t> edge_boundary;      // per entry: the edge has one triangle
  std::vector<uint8_t> vertex_constrained; // per vertex
  size_t vertex_count() const { return offset.empty() ? 0 : offset.size() - 1; }
};

// `progress`, if set, hears the fraction done between the build's steps (it may throw).
MetricGraph build_metric_graph(const SurfaceMesh& mesh, const std::vector<MetricTensor>& metric,
                               const std::vector<uint64_t>& constrained,
                               const std::function<void(double)>& progress = {});

// Incremental multi-source Dijkstra: inserting a site relaxes only the vertices it is now the
// nearest site of, and a lazy max-heap of settled distances yields the farthest vertex.
class FarthestPointSampler {
public:
  explicit FarthestPointSampler(const MetricGraph& graph);

  // Makes vertex v a site; returns the number of vertices whose nearest site changed.
  size_t insert(uint32_t v);
  // Replaces all sites at once (one multi-source Dijkstra; a Lloyd step's new sites).
  void reset(const std::vector<uint32_t>& sites);
  // The candidate vertex farthest from every site (infinite where no site reaches).
  uint32_t farthest();
  // Restricts farthest() to vertices with mask[v] != 0 (nullptr: every vertex); the mask must
  // outlive its use.
  void set_candidates(const std::vector<uint8_t>* mask);
  // Called every 65536 vertices an insertion settles (one insertion can sweep the whole
  // graph); it may throw to stop the sampler, which is then not to be used again.
  void set_poll(std::function<void()> poll) { poll_ = std::move(poll); }
  double covering_radius() { return dist_[farthest()]; }

  const std::vector<uint32_t>& sites() const { return sites_; }
  const std::vector<uint32_t>& owner() const { return owner_; } // site index per vertex
  const std::vector<double>& distance() const { return dist_; }
  // Distance of each site, when it was inserted, to the sites before it.
  const std::vector<double>& insertion_radius() const { return insertion_radius_; }

private:
  void rebuild_heap();
  bool local_max(uint32_t u) const; // no candidate neighbour is farther
  // Dijkstra's step from settled vertex u, at distance d; true if u is a local maximum among
  // the candidates (known then when every weight is positive).
  bool relax(uint32_t u, double d);
  const MetricGraph& g_;
  const std::vector<uint8_t>* mask_ = nullptr;
  std::vector<double> dist_;
  std::vector<uint32_t> owner_;
  std::vector<uint32_t> sites_;
  std::vector<double> insertion_radius_;
  RadixHeap queue_;                              // Dijkstra's queue, reused
  std::vector<std::pair<double, uint32_t>> far_; // lazy max-heap of (distance, vertex)
  std::vector<uint32_t> settled_;                // the last insertion's new cell
  std::vector<uint8_t> peak_;                    // per settled_ vertex: a local maximum
  bool positive_weights_ = true;
  std::function<void()> poll_;
};

// The Voronoi cells (owner, distance) of `sites` after some of them changed: dirty[s] for a
// site that moved, is new, or whose cell took in a removed site's. On entry owner holds every
// vertex's cell and distance is exact for the vertices of clean cells; on return both are what
// FarthestPointSampler::reset(sites) gives (up to ties), by a Dijkstra over the dirty cells
// and the clean vertices a dirty site is nearer to only.
void update_cells(const MetricGraph& graph, const std::vector<uint32_t>& sites,
                  const std::vector<uint8_t>& dirty, std::vector<uint32_t>& owner,
                  std::vector<double>& distance);

// Distance from each site to the nearest other site (Dijkstra from the site, stopped at the
// first other site it settles): the packing radius is the minimum. Infinite for a lone site.
std::vector<double> nearest_site_distances(const MetricGraph& graph, const std::vector<uint32_t>& sites,
                                           const ProgressFn& poll = {});

// The smallest distance between two sites, from their exact Voronoi cells (owner, distance):
// the shortest path of the closest pair runs through their two cells only, so it is the least
// distance[u] + |uw| + distance[w] over the edges between cells, one pass over the edges. Kept
// curves make paths one-way (a curve vertex is entered only along its curve) and the sum then
// need not be a path: there, and only there, the minimum of nearest_site_distances.
double packing_distance(const MetricGraph& graph, const std::vector<uint32_t>& sites,
                        const std::vector<uint32_t>& owner, const std::vector<double>& distance,
                        const ProgressFn& poll = {});

} // namespace delone
