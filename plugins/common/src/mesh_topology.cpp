#include <delone_common/edge_sort.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/union_find.hpp>

#include <algorithm>
#include <array>
#include <functional>
#include <numeric>
#include <unordered_map>

namespace delone {
namespace {

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

} // namespace

Topology compute_topology(const SurfaceMesh& mesh) {
  Topology t;
  const size_t nv = mesh.vertex_count(), nf = mesh.triangle_count();
  t.faces = nf;
  std::vector<char> used(nv, 0), degenerate(nf, 0);
  // Half-edges sorted by edge: (edge, 3 face + corner of the edge's first vertex in the face).
  std::vector<std::pair<uint64_t, uint32_t>> half;
  half.reserve(3 * nf);
  for (size_t f = 0; f < nf; ++f) {
    const auto tri = mesh.triangle(f);
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      ++t.degenerate_faces;
      degenerate[f] = 1;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      used[tri[k]] = 1;
      half.push_back({edge_key(tri[k], tri[(k + 1) % 3]), uint32_t(3 * f + k)});
    }
  }
  sort_edge_pairs(half, nv);
  t.vertices = std::count(used.begin(), used.end(), 1);
  t.isolated_vertices = nv - t.vertices;

  // Per edge: components through shared edges, orientation on manifold edges, and the fans
  // around vertices (corners united across each manifold edge at both its ends).
  UnionFind faces(nf), corners(3 * nf);
  std::vector<std::array<std::pair<uint32_t, bool>, 3>> adjacency(nf); // per corner edge: neighbour, same
  for (auto& a : adjacency)
    a.fill({UINT32_MAX, false});
  UnionFind loops(nv);
  std::vector<char> on_boundary(nv, 0);
  auto corner_of = [&](uint32_t f, uint32_t v) {
    for (uint32_t k = 0; k < 3; ++k)
      if (mesh.triangles[3 * f + k] == v) return 3 * f + k;
    return 3 * f;
  };
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    while (j < half.size() && half[j].first == half[i].first)
      ++j;
    ++t.edges;
    const size_t uses = j - i;
    const uint32_t a = uint32_t(half[i].first >> 32), b = uint32_t(half[i].first & 0xffffffffu);
    if (uses == 1) {
      ++t.boundary_edges;
      loops.unite(a, b);
      on_boundary[a] = on_boundary[b] = 1;
    }
    if (uses > 2) ++t.non_manifold_edges;
    for (size_t k = i + 1; k < j; ++k)
      faces.unite(half[i].second / 3, half[k].second / 3);
    if (uses == 2) {
      const uint32_t c0 = half[i].second, c1 = half[i + 1].second, f0 = c0 / 3, f1 = c1 / 3;
      // Forward: the face walks the edge from its smaller vertex to its larger.
      const bool fw0 = mesh.triangles[c0] == a, fw1 = mesh.triangles[c1] == a;
      const bool same = fw0 == fw1;
      if (same) t.consistently_oriented = false;
      adjacency[f0][c0 % 3] = {f1, same};
      adjacency[f1][c1 % 3] = {f0, same};
      corners.unite(corner_of(f0, a), corner_of(f1, a));
      corners.unite(corner_of(f0, b), corner_of(f1, b));
    }
    i = j;
  }
  // Orientability: 2-colour faces by "flipped or not"; a conflict means a Moebius-like band.
  std::vector<int8_t> flip(nf, -1);
  std::vector<uint32_t> stack;
  for (size_t s = 0; s < nf; ++s) {
    if (flip[s] >= 0 || degenerate[s]) continue;
    flip[s] = 0;
    stack.assign(1, uint32_t(s));
    while (!stack.empty()) {
      const uint32_t f = stack.back();
      stack.pop_back();
      for (auto [g, same] : adjacency[f]) {
        if (g == UINT32_MAX) continue;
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
  // Non-manifold vertices: the corners at a vertex must form a single fan.
  {
    std::vector<uint32_t> fan_root(nv, UINT32_MAX);
    std::vector<char> counted(nv, 0);
    for (size_t f = 0; f < nf; ++f) {
      if (degenerate[f]) continue;
      for (uint32_t k = 0; k < 3; ++k) {
        const uint32_t v = mesh.triangles[3 * f + k], r = corners.find(uint32_t(3 * f + k));
        if (fan_root[v] == UINT32_MAX) {
          fan_root[v] = r;
        } else if (fan_root[v] != r && !counted[v]) {
          counted[v] = 1;
          ++t.non_manifold_vertices;
        }
      }
    }
  }
  for (size_t v = 0; v < nv; ++v)
    t.boundary_loops += on_boundary[v] && loops.find(uint32_t(v)) == v;

  // Components (by faces) and the Euler characteristic.
  std::vector<char> root(nf, 0);
  for (size_t f = 0; f < nf; ++f)
    if (!degenerate[f]) root[faces.find(uint32_t(f))] = 1;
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
  // Faces united across shared edges, found by sorting (a hash map took 3x longer).
  std::vector<std::pair<uint64_t, uint32_t>> edges;
  edges.reserve(3 * nf);
  for (size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      edges.emplace_back(edge_key(mesh.triangles[3 * f + k], mesh.triangles[3 * f + (k + 1) % 3]),
                         uint32_t(f));
  sort_edge_pairs(edges, mesh.vertex_count());
  for (size_t i = 1; i < edges.size(); ++i)
    if (edges[i].first == edges[i - 1].first) uf.unite(edges[i].second, edges[i - 1].second);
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
    for (int k = 0; k < 3; ++k)
      keys.push_back(edge_key(mesh.triangles[3 * f + k], mesh.triangles[3 * f + (k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  size_t boundary = 0;
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j] == keys[i])
      ++j;
    boundary += (j - i) == 1;
    i = j;
  }
  return boundary;
}

} // namespace delone
