#include <delone_common/edge_table.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/union_find.hpp>

#include <algorithm>
#include <array>
#include <functional>
#include <numeric>
#include <unordered_map>

namespace delone {
namespace {

bool degenerate_triangle(const SurfaceMesh& mesh, size_t f) {
  const auto tri = mesh.triangle(f);
  return tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
}

// Across each manifold edge: the neighbour of each corner's edge and whether the two run the
// edge the same way (an inconsistent orientation).
using Adjacency = std::vector<std::array<std::pair<uint32_t, bool>, 3>>;

// Orientability: 2-colour faces by "flipped or not"; a conflict means a Moebius-like band.
bool orientable(const Adjacency& adjacency, const std::vector<char>& degenerate) {
  const size_t nf = adjacency.size();
  std::vector<int8_t> flip(nf, -1);
  std::vector<uint32_t> stack;
  bool ok = true;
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
          ok = false;
        }
      }
    }
  }
  return ok;
}

// Non-manifold vertices: the corners at a vertex (united across manifold edges) must form a
// single fan.
size_t non_manifold_vertices(const SurfaceMesh& mesh, UnionFind& corners,
                             const std::vector<char>& degenerate) {
  std::vector<uint32_t> fan_root(mesh.vertex_count(), UINT32_MAX);
  std::vector<char> counted(mesh.vertex_count(), 0);
  size_t count = 0;
  for (size_t f = 0; f < mesh.triangle_count(); ++f) {
    if (degenerate[f]) continue;
    for (uint32_t k = 0; k < 3; ++k) {
      const uint32_t v = mesh.triangles[3 * f + k], r = corners.find(uint32_t(3 * f + k));
      if (fan_root[v] == UINT32_MAX) {
        fan_root[v] = r;
      } else if (fan_root[v] != r && !counted[v]) {
        counted[v] = 1;
        ++count;
      }
    }
  }
  return count;
}

size_t roots(UnionFind& sets, const std::vector<char>& member) {
  std::vector<char> root(member.size(), 0);
  for (size_t i = 0; i < member.size(); ++i)
    if (member[i]) root[sets.find(uint32_t(i))] = 1;
  return size_t(std::count(root.begin(), root.end(), 1));
}

} // namespace

Topology compute_topology(const SurfaceMesh& mesh) {
  Topology t;
  const size_t nv = mesh.vertex_count(), nf = mesh.triangle_count();
  t.faces = nf;
  std::vector<char> used(nv, 0), degenerate(nf, 0), face(nf, 0);
  for (size_t f = 0; f < nf; ++f) {
    degenerate[f] = degenerate_triangle(mesh, f);
    face[f] = !degenerate[f];
    t.degenerate_faces += size_t(degenerate[f]);
    for (uint32_t v : mesh.triangle(f))
      used[v] |= face[f];
  }
  t.vertices = size_t(std::count(used.begin(), used.end(), 1));
  t.isolated_vertices = nv - t.vertices;

  // Per edge: components through shared edges, orientation on manifold edges, and the fans
  // around vertices (corners united across each manifold edge at both its ends).
  EdgeTableOptions no_degenerate;
  no_degenerate.skip_degenerate = true;
  const EdgeTable edges(mesh.triangles, nv, no_degenerate);
  t.edges = edges.edge_count();
  UnionFind faces(nf), corners(3 * nf), loops(nv);
  Adjacency adjacency(nf);
  for (auto& a : adjacency)
    a.fill({UINT32_MAX, false});
  std::vector<char> on_boundary(nv, 0);
  auto corner_of = [&](uint32_t f, uint32_t v) {
    for (uint32_t k = 0; k < 3; ++k)
      if (mesh.triangles[3 * f + k] == v) return 3 * f + k;
    return 3 * f;
  };
  for (size_t e = 0; e < edges.edge_count(); ++e) {
    const std::span<const uint32_t> c = edges.corners(e);
    const uint32_t a = edges.low(e), b = edges.high(e);
    if (c.size() == 1) {
      ++t.boundary_edges;
      loops.unite(a, b);
      on_boundary[a] = on_boundary[b] = 1;
    }
    if (c.size() > 2) ++t.non_manifold_edges;
    for (size_t k = 1; k < c.size(); ++k)
      faces.unite(c[0] / 3, c[k] / 3);
    if (c.size() == 2) {
      const uint32_t f0 = c[0] / 3, f1 = c[1] / 3;
      // Forward: the face walks the edge from its smaller vertex to its larger.
      const bool same = (mesh.triangles[c[0]] == a) == (mesh.triangles[c[1]] == a);
      if (same) t.consistently_oriented = false;
      adjacency[f0][c[0] % 3] = {f1, same};
      adjacency[f1][c[1] % 3] = {f0, same};
      corners.unite(corner_of(f0, a), corner_of(f1, a));
      corners.unite(corner_of(f0, b), corner_of(f1, b));
    }
  }
  t.orientable = orientable(adjacency, degenerate);
  t.non_manifold_vertices = non_manifold_vertices(mesh, corners, degenerate);
  t.boundary_loops = roots(loops, on_boundary);
  t.components = roots(faces, face);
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
  const EdgeTable edges(mesh.triangles, mesh.vertex_count());
  for (size_t e = 0; e < edges.edge_count(); ++e) {
    const std::span<const uint32_t> c = edges.corners(e);
    for (size_t k = 1; k < c.size(); ++k)
      uf.unite(c[k] / 3, c[k - 1] / 3);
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
  const EdgeTable edges(mesh.triangles, mesh.vertex_count());
  size_t boundary = 0;
  for (size_t e = 0; e < edges.edge_count(); ++e)
    boundary += edges.uses(e) == 1;
  return boundary;
}

} // namespace delone
