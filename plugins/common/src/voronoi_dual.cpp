#include <delone_common/union_find.hpp>
#include <delone_common/voronoi_dual.hpp>

#include <algorithm>
#include <array>
#include <numeric>
#include <unordered_map>

namespace delone {
namespace {

uint64_t key(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
}

} // namespace

VoronoiDual voronoi_dual(const SurfaceMesh& fine, const MetricGraph& graph,
                         const std::vector<uint32_t>& owner, const std::vector<double>& distance,
                         const std::vector<uint32_t>& sites, const ProgressFn& poll) {
  VoronoiDual d;
  const size_t n = fine.vertex_count(), ns = sites.size(), nt = fine.triangle_count();
  // Cells: pieces through same-owner edges, and their Euler characteristics V - E + F.
  UnionFind pieces(n);
  std::vector<long> euler(ns, 0);
  for (size_t v = 0; v < n; ++v)
    if (owner[v] < ns) ++euler[owner[v]];
  std::vector<uint64_t> boundary_dual; // dual edges along the fine mesh's boundary
  std::vector<uint64_t> adjacent;      // pairs of cells sharing a fine edge (Voronoi edges)
  for (uint32_t a = 0; a < n; ++a)
    for (uint32_t e = graph.offset[a]; e < graph.offset[a + 1]; ++e) {
      tick(poll, e, 0);
      const uint32_t b = graph.target[e];
      if (b < a) continue; // each edge once
      if (owner[a] == owner[b] && owner[a] < ns) {
        pieces.unite(a, b);
        --euler[owner[a]];
      } else if (owner[a] < ns && owner[b] < ns) {
        adjacent.push_back(key(owner[a], owner[b]));
        if (graph.edge_boundary[e]) boundary_dual.push_back(key(owner[a], owner[b]));
      }
    }
  std::sort(boundary_dual.begin(), boundary_dual.end());
  boundary_dual.erase(std::unique(boundary_dual.begin(), boundary_dual.end()), boundary_dual.end());
  std::sort(adjacent.begin(), adjacent.end());
  adjacent.erase(std::unique(adjacent.begin(), adjacent.end()), adjacent.end());

  std::vector<std::array<uint32_t, 3>> tris;
  for (size_t t = 0; t < nt; ++t) {
    tick(poll, t, 0);
    std::array<uint32_t, 3> o = {owner[fine.triangles[3 * t]], owner[fine.triangles[3 * t + 1]],
                                 owner[fine.triangles[3 * t + 2]]};
    if (o[0] >= ns || o[1] >= ns || o[2] >= ns) continue;
    if (o[0] == o[1] && o[1] == o[2]) {
      ++euler[o[0]];
    } else if (o[0] != o[1] && o[1] != o[2] && o[2] != o[0]) {
      std::rotate(o.begin(), std::min_element(o.begin(), o.end()), o.end());
      tris.push_back(o);
    }
  }
  std::sort(tris.begin(), tris.end());
  tris.erase(std::unique(tris.begin(), tris.end()), tris.end());

  std::vector<uint8_t> bad_cell(ns, 0);
  // Orphans: every piece not holding its site gets its farthest vertex as a new site.
  {
    std::vector<uint32_t> best(n, 0xffffffffu); // per piece root: farthest vertex
    for (uint32_t v = 0; v < n; ++v) {
      tick(poll, v, 0);
      if (owner[v] >= ns) continue;
      const uint32_t r = pieces.find(v);
      if (best[r] == 0xffffffffu || distance[v] > distance[best[r]]) best[r] = v;
    }
    for (uint32_t v = 0; v < n; ++v) {
      tick(poll, v, 0);
      if (owner[v] >= ns || pieces.find(v) != v) continue;
      if (pieces.find(sites[owner[v]]) == v) continue; // the site's own piece
      ++d.orphan_pieces;
      d.repairs.push_back(best[v]);
      bad_cell[owner[v]] = 2; // repaired by its orphan pieces
    }
  }
  for (size_t s = 0; s < ns; ++s)
    if (!bad_cell[s] && euler[s] != 1) {
      ++d.non_disk_cells;
      bad_cell[s] = 1;
    }

  std::vector<double> radius(ns, 0); // farthest distance within each cell
  for (size_t v = 0; v < n; ++v)
    if (owner[v] < ns) radius[owner[v]] = std::max(radius[owner[v]], distance[v]);

  // Dual edges: two triangles of opposite orientations, or one along the boundary.
  std::vector<std::pair<uint64_t, int>> directed; // (undirected key, +1 if a < b else -1)
  directed.reserve(3 * tris.size());
  for (const auto& t : tris)
    for (int j = 0; j < 3; ++j) {
      const uint32_t a = t[size_t(j)], b = t[size_t(j + 1) % 3];
      directed.push_back({key(a, b), a < b ? 1 : -1});
    }
  std::sort(directed.begin(), directed.end());
  for (size_t i = 0; i < directed.size();) {
    size_t j = i;
    int sum = 0;
    while (j < directed.size() && directed[j].first == directed[i].first)
      sum += directed[j++].second;
    const size_t count = j - i;
    const uint64_t k = directed[i].first;
    const uint32_t a = uint32_t(k >> 32), b = uint32_t(k & 0xffffffffu);
    const bool on_boundary = std::binary_search(boundary_dual.begin(), boundary_dual.end(), k);
    const bool ok = on_boundary ? count == 1 : (count == 2 && sum == 0);
    if (!ok) {
      ++d.non_manifold_edges;
      // Split the larger of the two cells (unless one is being repaired already).
      if (!bad_cell[a] && !bad_cell[b]) bad_cell[radius[a] >= radius[b] ? a : b] = 1;
    }
    i = j;
  }

  // Voronoi edges without a dual edge: a Voronoi edge ends at Voronoi vertices (dual
  // triangles) unless it closes on itself or runs from boundary to boundary across a strip one
  // cell wide; there the dual misses a piece of the surface and splits its component in two.
  {
    std::vector<uint64_t> dual_edges;
    dual_edges.reserve(directed.size());
    for (const auto& [k, sign] : directed)
      if (dual_edges.empty() || dual_edges.back() != k) dual_edges.push_back(k);
    for (const uint64_t k : adjacent) {
      if (std::binary_search(dual_edges.begin(), dual_edges.end(), k)) continue;
      ++d.missing_dual_edges;
      const uint32_t a = uint32_t(k >> 32), b = uint32_t(k & 0xffffffffu);
      if (!bad_cell[a] && !bad_cell[b]) bad_cell[radius[a] >= radius[b] ? a : b] = 1;
    }
  }

  // Boundary loops met by fewer than three cells: the dual cannot keep such a hole (two sites
  // on it make one dual edge, one site none), so its vertex farthest from its site is added.
  {
    UnionFind loops(n);
    std::vector<uint8_t> on_boundary(n, 0);
    for (uint32_t a = 0; a < n; ++a)
      for (uint32_t e = graph.offset[a]; e < graph.offset[a + 1]; ++e)
        if (tick(poll, e, 0); graph.edge_boundary[e])
          loops.unite(a, graph.target[e]), on_boundary[a] = on_boundary[graph.target[e]] = 1;
    struct Loop {
      uint32_t owners[3] = {0xffffffffu, 0xffffffffu, 0xffffffffu};
      uint32_t count = 0, farthest = 0xffffffffu;
    };
    std::unordered_map<uint32_t, Loop> seen;
    for (uint32_t v = 0; v < n; ++v) {
      if (!on_boundary[v] || owner[v] >= ns) continue;
      Loop& l = seen[loops.find(v)];
      if (l.count < 3 && std::find(l.owners, l.owners + l.count, owner[v]) == l.owners + l.count)
        l.owners[l.count++] = owner[v];
      if (l.farthest == 0xffffffffu || distance[v] > distance[l.farthest]) l.farthest = v;
    }
    for (const auto& [root, l] : seen)
      if (l.count < 3 && l.farthest != 0xffffffffu && distance[l.farthest] > 0) {
        ++d.thin_boundary_loops;
        d.repairs.push_back(l.farthest);
      }
  }

  // Vertex links: the triangles around each site form one fan.
  {
    std::vector<uint32_t> offset(ns + 1, 0), incident(3 * tris.size());
    for (const auto& t : tris)
      for (uint32_t v : t)
        ++offset[v + 1];
    for (size_t s = 0; s < ns; ++s)
      offset[s + 1] += offset[s];
    std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
    for (uint32_t i = 0; i < tris.size(); ++i)
      for (uint32_t v : tris[i])
        incident[fill[v]++] = i;
    std::vector<std::pair<uint32_t, uint32_t>> link;
    std::vector<uint32_t> verts;
    UnionFind linked;
    for (uint32_t s = 0; s < ns; ++s) {
      if (offset[s] == offset[s + 1]) {
        ++d.lonely_sites;
        if (!bad_cell[s]) bad_cell[s] = 1;
        continue;
      }
      link.clear();
      verts.clear();
      for (uint32_t e = offset[s]; e < offset[s + 1]; ++e) {
        const auto& t = tris[incident[e]];
        const int at = t[0] == s ? 0 : (t[1] == s ? 1 : 2);
        const uint32_t b = t[size_t(at + 1) % 3], c = t[size_t(at + 2) % 3];
        link.push_back({b, c});
        verts.push_back(b);
        verts.push_back(c);
      }
      std::sort(verts.begin(), verts.end());
      verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
      linked.reset(verts.size());
      auto idx = [&](uint32_t v) {
        return uint32_t(std::lower_bound(verts.begin(), verts.end(), v) - verts.begin());
      };
      size_t components = verts.size();
      for (const auto& [b, c] : link)
        components -= linked.unite(idx(b), idx(c));
      // One fan: connected, and a cycle (as many link edges as vertices) or a path.
      const bool fan = components == 1 && (link.size() == verts.size() || link.size() + 1 == verts.size());
      if (!fan) {
        ++d.non_manifold_vertices;
        if (!bad_cell[s]) bad_cell[s] = 1;
      }
    }
  }

  // One new site per offending cell (orphan pieces were queued above): its farthest vertex.
  {
    std::vector<uint32_t> best(ns, 0xffffffffu);
    for (uint32_t v = 0; v < n; ++v) {
      tick(poll, v, 0);
      const uint32_t s = owner[v];
      if (s >= ns || bad_cell[s] != 1) continue;
      if (best[s] == 0xffffffffu || distance[v] > distance[best[s]]) best[s] = v;
    }
    for (size_t s = 0; s < ns; ++s)
      if (bad_cell[s] == 1 && best[s] != 0xffffffffu && best[s] != sites[s]) d.repairs.push_back(best[s]);
  }
  std::sort(d.repairs.begin(), d.repairs.end());
  d.repairs.erase(std::unique(d.repairs.begin(), d.repairs.end()), d.repairs.end());
  d.triangles.reserve(3 * tris.size());
  for (const auto& t : tris)
    d.triangles.insert(d.triangles.end(), t.begin(), t.end());
  return d;
}

} // namespace delone
