#include <delone_common/edge_table.hpp>
#include <delone_common/union_find.hpp>
#include <delone_common/voronoi_dual.hpp>

#include <algorithm>
#include <array>
#include <numeric>
#include <unordered_map>

namespace delone {
namespace {

constexpr uint32_t kNone = 0xffffffffu;

// The dual of a labelling and the checks that it is a 2-manifold (paper 002 section 5), each
// a pass of its own; the checks run in order, since a cell found bad by one is repaired once
// and not blamed again by the next.
class DualBuilder {
public:
  DualBuilder(const SurfaceMesh& fine, const MetricGraph& graph, const std::vector<uint32_t>& owner,
              const std::vector<double>& distance, const std::vector<uint32_t>& sites, const ProgressFn& poll)
      : fine_(fine), graph_(graph), owner_(owner), distance_(distance), sites_(sites), poll_(poll),
        n_(fine.vertex_count()), ns_(sites.size()), pieces_(n_), euler_(ns_, 0), bad_cell_(ns_, 0),
        radius_(ns_, 0) {}

  VoronoiDual run() {
    cells_and_neighbours();
    dual_triangles();
    orphans();
    for (size_t s = 0; s < ns_; ++s)
      if (!bad_cell_[s] && euler_[s] != 1) {
        ++d_.non_disk_cells;
        bad_cell_[s] = 1;
      }
    for (size_t v = 0; v < n_; ++v) // the farthest distance within each cell
      if (owner_[v] < ns_) radius_[owner_[v]] = std::max(radius_[owner_[v]], distance_[v]);
    dual_edges();
    missing_dual_edges();
    thin_boundary_loops();
    vertex_links();
    repair_bad_cells();
    std::sort(d_.repairs.begin(), d_.repairs.end());
    d_.repairs.erase(std::unique(d_.repairs.begin(), d_.repairs.end()), d_.repairs.end());
    d_.triangles.reserve(3 * tris_.size());
    for (const auto& t : tris_)
      d_.triangles.insert(d_.triangles.end(), t.begin(), t.end());
    return std::move(d_);
  }

private:
  // Cells: pieces through same-owner edges, and their Euler characteristics V - E + F; the
  // pairs of cells sharing a fine edge (Voronoi edges), those along the boundary apart.
  void cells_and_neighbours() {
    for (size_t v = 0; v < n_; ++v)
      if (owner_[v] < ns_) ++euler_[owner_[v]];
    for (uint32_t a = 0; a < n_; ++a)
      for (uint32_t e = graph_.offset[a]; e < graph_.offset[a + 1]; ++e) {
        tick(poll_, e, 0);
        const uint32_t b = graph_.target[e];
        if (b < a) continue; // each edge once
        if (owner_[a] == owner_[b] && owner_[a] < ns_) {
          pieces_.unite(a, b);
          --euler_[owner_[a]];
        } else if (owner_[a] < ns_ && owner_[b] < ns_) {
          // A Voronoi edge is crossed by many fine edges in a row: repeats of the last two
          // keys are left out before the sort.
          const uint64_t k = edge_key(owner_[a], owner_[b]);
          const size_t m = adjacent_.size();
          if (!(m > 0 && adjacent_[m - 1] == k) && !(m > 1 && adjacent_[m - 2] == k)) adjacent_.push_back(k);
          if (graph_.edge_boundary[e]) boundary_dual_.push_back(k);
        }
      }
    for (std::vector<uint64_t>* keys : {&boundary_dual_, &adjacent_}) {
      std::sort(keys->begin(), keys->end());
      keys->erase(std::unique(keys->begin(), keys->end()), keys->end());
    }
  }

  // A dual triangle for each fine triangle with three owners.
  void dual_triangles() {
    for (size_t t = 0; t < fine_.triangle_count(); ++t) {
      tick(poll_, t, 0);
      std::array<uint32_t, 3> o = {owner_[fine_.triangles[3 * t]], owner_[fine_.triangles[3 * t + 1]],
                                   owner_[fine_.triangles[3 * t + 2]]};
      if (o[0] >= ns_ || o[1] >= ns_ || o[2] >= ns_) continue;
      if (o[0] == o[1] && o[1] == o[2]) {
        ++euler_[o[0]];
      } else if (o[0] != o[1] && o[1] != o[2] && o[2] != o[0]) {
        std::rotate(o.begin(), std::min_element(o.begin(), o.end()), o.end());
        tris_.push_back(o);
      }
    }
    std::sort(tris_.begin(), tris_.end());
    tris_.erase(std::unique(tris_.begin(), tris_.end()), tris_.end());
  }

  // Orphans: every piece not holding its site gets its farthest vertex as a new site.
  void orphans() {
    std::vector<uint32_t> best(n_, kNone); // per piece root: farthest vertex
    for (uint32_t v = 0; v < n_; ++v) {
      tick(poll_, v, 0);
      if (owner_[v] >= ns_) continue;
      const uint32_t r = pieces_.find(v);
      if (best[r] == kNone || distance_[v] > distance_[best[r]]) best[r] = v;
    }
    for (uint32_t v = 0; v < n_; ++v) {
      tick(poll_, v, 0);
      if (owner_[v] >= ns_ || pieces_.find(v) != v) continue;
      if (pieces_.find(sites_[owner_[v]]) == v) continue; // the site's own piece
      ++d_.orphan_pieces;
      d_.repairs.push_back(best[v]);
      bad_cell_[owner_[v]] = 2; // repaired by its orphan pieces
    }
  }

  // Blames the larger of two cells (unless one is being repaired already).
  void blame_larger(uint32_t a, uint32_t b) {
    if (!bad_cell_[a] && !bad_cell_[b]) bad_cell_[radius_[a] >= radius_[b] ? a : b] = 1;
  }

  // Dual edges: two triangles of opposite orientations, or one along the boundary.
  void dual_edges() {
    std::vector<std::pair<uint64_t, int>> directed; // (undirected key, +1 if a < b else -1)
    directed.reserve(3 * tris_.size());
    for (const auto& t : tris_)
      for (int j = 0; j < 3; ++j) {
        const uint32_t a = t[size_t(j)], b = t[size_t(j + 1) % 3];
        directed.push_back({edge_key(a, b), a < b ? 1 : -1});
      }
    std::sort(directed.begin(), directed.end());
    for (size_t i = 0; i < directed.size();) {
      size_t j = i;
      int sum = 0;
      while (j < directed.size() && directed[j].first == directed[i].first)
        sum += directed[j++].second;
      const uint64_t k = directed[i].first;
      const bool on_boundary = std::binary_search(boundary_dual_.begin(), boundary_dual_.end(), k);
      const bool ok = on_boundary ? j - i == 1 : (j - i == 2 && sum == 0);
      if (!ok) {
        ++d_.non_manifold_edges;
        blame_larger(key_low(k), key_high(k));
      }
      dual_edges_.push_back(k);
      i = j;
    }
  }

  // Voronoi edges without a dual edge: a Voronoi edge ends at Voronoi vertices (dual
  // triangles) unless it closes on itself or runs from boundary to boundary across a strip one
  // cell wide; there the dual misses a piece of the surface and splits its component in two.
  void missing_dual_edges() {
    for (const uint64_t k : adjacent_) {
      if (std::binary_search(dual_edges_.begin(), dual_edges_.end(), k)) continue;
      ++d_.missing_dual_edges;
      blame_larger(key_low(k), key_high(k));
    }
  }

  // Boundary loops met by fewer than three cells: the dual cannot keep such a hole (two sites
  // on it make one dual edge, one site none), so its vertex farthest from its site is added.
  void thin_boundary_loops() {
    if (std::find(graph_.edge_boundary.begin(), graph_.edge_boundary.end(), 1) == graph_.edge_boundary.end())
      return; // a closed surface
    UnionFind loops(n_);
    std::vector<uint8_t> on_boundary(n_, 0);
    for (uint32_t a = 0; a < n_; ++a)
      for (uint32_t e = graph_.offset[a]; e < graph_.offset[a + 1]; ++e)
        if (tick(poll_, e, 0); graph_.edge_boundary[e])
          loops.unite(a, graph_.target[e]), on_boundary[a] = on_boundary[graph_.target[e]] = 1;
    struct Loop {
      uint32_t owners[3] = {kNone, kNone, kNone};
      uint32_t count = 0, farthest = kNone;
    };
    std::unordered_map<uint32_t, Loop> seen;
    for (uint32_t v = 0; v < n_; ++v) {
      if (!on_boundary[v] || owner_[v] >= ns_) continue;
      Loop& l = seen[loops.find(v)];
      if (l.count < 3 && std::find(l.owners, l.owners + l.count, owner_[v]) == l.owners + l.count)
        l.owners[l.count++] = owner_[v];
      if (l.farthest == kNone || distance_[v] > distance_[l.farthest]) l.farthest = v;
    }
    for (const auto& [root, l] : seen)
      if (l.count < 3 && l.farthest != kNone && distance_[l.farthest] > 0) {
        ++d_.thin_boundary_loops;
        d_.repairs.push_back(l.farthest);
      }
  }

  // Whether the link of s (the opposite edges of its triangles, given as incident[from, to))
  // is one fan: connected, and a cycle (as many link edges as vertices) or a path.
  bool one_fan(uint32_t s, const std::vector<uint32_t>& incident, uint32_t from, uint32_t to) {
    link_.clear();
    verts_.clear();
    for (uint32_t e = from; e < to; ++e) {
      const auto& t = tris_[incident[e]];
      const int at = t[0] == s ? 0 : (t[1] == s ? 1 : 2);
      const uint32_t b = t[size_t(at + 1) % 3], c = t[size_t(at + 2) % 3];
      link_.push_back({b, c});
      verts_.push_back(b);
      verts_.push_back(c);
    }
    std::sort(verts_.begin(), verts_.end());
    verts_.erase(std::unique(verts_.begin(), verts_.end()), verts_.end());
    linked_.reset(verts_.size());
    auto idx = [&](uint32_t v) {
      return uint32_t(std::lower_bound(verts_.begin(), verts_.end(), v) - verts_.begin());
    };
    size_t components = verts_.size();
    for (const auto& [b, c] : link_)
      components -= linked_.unite(idx(b), idx(c));
    return components == 1 && (link_.size() == verts_.size() || link_.size() + 1 == verts_.size());
  }

  // Vertex links: the triangles around each site form one fan.
  void vertex_links() {
    std::vector<uint32_t> offset(ns_ + 1, 0), incident(3 * tris_.size());
    for (const auto& t : tris_)
      for (uint32_t v : t)
        ++offset[v + 1];
    for (size_t s = 0; s < ns_; ++s)
      offset[s + 1] += offset[s];
    std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
    for (uint32_t i = 0; i < tris_.size(); ++i)
      for (uint32_t v : tris_[i])
        incident[fill[v]++] = i;
    for (uint32_t s = 0; s < ns_; ++s) {
      if (offset[s] == offset[s + 1]) {
        ++d_.lonely_sites;
        if (!bad_cell_[s]) bad_cell_[s] = 1;
      } else if (!one_fan(s, incident, offset[s], offset[s + 1])) {
        ++d_.non_manifold_vertices;
        if (!bad_cell_[s]) bad_cell_[s] = 1;
      }
    }
  }

  // One new site per offending cell (orphan pieces were queued already): its farthest vertex.
  void repair_bad_cells() {
    std::vector<uint32_t> best(ns_, kNone);
    for (uint32_t v = 0; v < n_; ++v) {
      tick(poll_, v, 0);
      const uint32_t s = owner_[v];
      if (s >= ns_ || bad_cell_[s] != 1) continue;
      if (best[s] == kNone || distance_[v] > distance_[best[s]]) best[s] = v;
    }
    for (size_t s = 0; s < ns_; ++s)
      if (bad_cell_[s] == 1 && best[s] != kNone && best[s] != sites_[s]) d_.repairs.push_back(best[s]);
  }

  const SurfaceMesh& fine_;
  const MetricGraph& graph_;
  const std::vector<uint32_t>& owner_;
  const std::vector<double>& distance_;
  const std::vector<uint32_t>& sites_;
  const ProgressFn& poll_;
  const size_t n_, ns_;
  VoronoiDual d_;
  UnionFind pieces_;
  std::vector<long> euler_;
  std::vector<uint8_t> bad_cell_; // 1: gets a site at its farthest vertex; 2: its orphans do
  std::vector<double> radius_;
  std::vector<uint64_t> boundary_dual_, adjacent_, dual_edges_; // sorted edge keys over sites
  std::vector<std::array<uint32_t, 3>> tris_;
  // The link check's buffers, reused across sites.
  std::vector<std::pair<uint32_t, uint32_t>> link_;
  std::vector<uint32_t> verts_;
  UnionFind linked_;
};

} // namespace

VoronoiDual voronoi_dual(const SurfaceMesh& fine, const MetricGraph& graph,
                         const std::vector<uint32_t>& owner, const std::vector<double>& distance,
                         const std::vector<uint32_t>& sites, const ProgressFn& poll) {
  return DualBuilder(fine, graph, owner, distance, sites, poll).run();
}

} // namespace delone
