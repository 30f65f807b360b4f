#include <delone_common/mesh_topology.hpp>

#include <algorithm>
#include <functional>
#include <numeric>
#include <unordered_map>

namespace delone {
namespace {

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
};

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

} // namespace

Topology compute_topology(const SurfaceMesh& mesh) {
  Topology t;
  const size_t nv = mesh.vertex_count(), nf = mesh.triangle_count();
  t.faces = nf;
  std::vector<char> used(nv, 0);
  // Edge -> incident (face, oriented direction) list.
  struct EdgeUse {
    uint32_t face;
    bool forward; // a < b in the face's orientation
  };
  std::unordered_map<uint64_t, std::vector<EdgeUse>> edges;
  edges.reserve(nf * 2);
  for (size_t f = 0; f < nf; ++f) {
    const auto tri = mesh.triangle(f);
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      ++t.degenerate_faces;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = tri[k], b = tri[(k + 1) % 3];
      used[a] = 1;
      edges[edge_key(a, b)].push_back({uint32_t(f), a < b});
    }
  }
  t.vertices = std::count(used.begin(), used.end(), 1);
  t.isolated_vertices = nv - t.vertices;
  t.edges = edges.size();

  // Components through shared edges, and orientation consistency on manifold edges.
  UnionFind faces(nf);
  std::vector<std::vector<std::pair<uint32_t, bool>>> adjacency(nf); // neighbour, same direction
  for (const auto& [key, uses] : edges) {
    if (uses.size() == 1) ++t.boundary_edges;
    if (uses.size() > 2) ++t.non_manifold_edges;
    for (size_t i = 1; i < uses.size(); ++i)
      faces.unite(uses[0].face, uses[i].face);
    if (uses.size() == 2) {
      const bool same = uses[0].forward == uses[1].forward;
      if (same) t.consistently_oriented = false;
      adjacency[uses[0].face].push_back({uses[1].face, same});
      adjacency[uses[1].face].push_back({uses[0].face, same});
    }
  }
  // Orientability: 2-colour faces by "flipped or not"; a conflict means a Moebius-like band.
  std::vector<int8_t> flip(nf, -1);
  for (size_t s = 0; s < nf; ++s) {
    if (flip[s] >= 0) continue;
    flip[s] = 0;
    std::vector<uint32_t> stack{uint32_t(s)};
    while (!stack.empty()) {
      const uint32_t f = stack.back();
      stack.pop_back();
      for (auto [g, same] : adjacency[f]) {
        const int8_t want = int8_t(flip[f] ^ (same ? 1 : 0));
        if (flip[g] < 0) {
          flip[g] = want;
          stack.push_back(g);
        } else if (flip[g] != want) {
          t.orientable = false;
        }
      }
    }
  }

  // Non-manifold vertices: the faces around a vertex, linked through its manifold edges,
  // must form a single fan.
  {
    std::vector<std::vector<uint32_t>> vertex_faces(nv);
    for (size_t f = 0; f < nf; ++f) {
      const auto tri = mesh.triangle(f);
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
      for (uint32_t v : tri)
        vertex_faces[v].push_back(uint32_t(f));
    }
    for (size_t v = 0; v < nv; ++v) {
      const auto& fs = vertex_faces[v];
      if (fs.size() <= 1) continue;
      // Union faces of the fan sharing an edge incident to v.
      std::unordered_map<uint32_t, uint32_t> local;
      for (uint32_t i = 0; i < fs.size(); ++i)
        local[fs[i]] = i;
      UnionFind fan(fs.size());
      for (uint32_t f : fs) {
        const auto tri = mesh.triangle(f);
        for (uint32_t w : tri) {
          if (w == v) continue;
          auto it = edges.find(edge_key(uint32_t(v), w));
          if (it == edges.end() || it->second.size() != 2) continue;
          fan.unite(local[it->second[0].face], local[it->second[1].face]);
        }
      }
      size_t groups = 0;
      for (uint32_t i = 0; i < fs.size(); ++i)
        groups += fan.find(i) == i;
      if (groups > 1) ++t.non_manifold_vertices;
    }
  }

  // Boundary loops: walk boundary edges (only meaningful where the boundary is manifold).
  {
    std::unordered_map<uint32_t, std::vector<uint32_t>> next;
    UnionFind loops(nv);
    std::vector<char> on_boundary(nv, 0);
    for (const auto& [key, uses] : edges)
      if (uses.size() == 1) {
        const uint32_t a = uint32_t(key >> 32), b = uint32_t(key & 0xffffffffu);
        loops.unite(a, b);
        on_boundary[a] = on_boundary[b] = 1;
      }
    for (size_t v = 0; v < nv; ++v)
      t.boundary_loops += on_boundary[v] && loops.find(uint32_t(v)) == v;
  }

  // Components (by faces) and the Euler characteristic.
  std::vector<char> root(nf, 0);
  for (size_t f = 0; f < nf; ++f) {
    const auto tri = mesh.triangle(f);
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
    root[faces.find(uint32_t(f))] = 1;
  }
  t.components = std::count(root.begin(), root.end(), 1);
  t.euler = long(t.vertices) - long(t.edges) + long(nf - t.degenerate_faces);
  // For an orientable manifold surface: chi = 2C - 2g - B.
  if (t.manifold() && t.orientable) {
    const long twice_g = 2 * long(t.components) - t.euler - long(t.boundary_loops);
    t.genus = twice_g >= 0 && twice_g % 2 == 0 ? twice_g / 2 : -1;
  }
  return t;
}

std::vector<uint32_t> face_components(const SurfaceMesh& mesh) {
  const size_t nf = mesh.triangle_count();
  UnionFind uf(nf);
  std::unordered_map<uint64_t, uint32_t> first;
  first.reserve(nf * 2);
  for (size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t key = edge_key(mesh.triangles[3 * f + k], mesh.triangles[3 * f + (k + 1) % 3]);
      auto [it, fresh] = first.emplace(key, uint32_t(f));
      if (!fresh) uf.unite(uint32_t(f), it->second);
    }
  std::vector<uint32_t> label(nf), id(nf, UINT32_MAX);
  uint32_t next = 0;
  for (size_t f = 0; f < nf; ++f) {
    const uint32_t r = uf.find(uint32_t(f));
    if (id[r] == UINT32_MAX) id[r] = next++;
    label[f] = id[r];
  }
  return label;
}

size_t boundary_edge_count(const SurfaceMesh& mesh) {
  std::vector<uint64_t> keys;
  keys.reserve(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) keys.push_back(edge_key(mesh.triangles[3 * f + k], mesh.triangles[3 * f + (k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  size_t boundary = 0;
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    boundary += (j - i) == 1;
    i = j;
  }
  return boundary;
}

} // namespace delone
