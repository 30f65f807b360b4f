#include <delone_common/edge_table.hpp>
#include <delone_common/mesh_invariants.hpp>
#include <delone_common/mesh_repair.hpp>
#include <delone_common/union_find.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace delone {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr uint32_t kNone = kNoSource;

// The mesh between passes: triangles with, per corner, the input vertex it was.
struct Soup {
  // Vertex ids below the input's count are input vertices (read in place, not copied: on a
  // million-triangle soup the copy cost a quarter of the time); copies from splits follow.
  const std::vector<double>* input_positions = nullptr;
  std::vector<double> extra_positions;
  size_t vertex_count() const { return input_positions->size() / 3 + extra_positions.size() / 3; }
  double coordinate(uint32_t v, int k) const {
    const size_t n = input_positions->size() / 3;
    return v < n ? (*input_positions)[3 * size_t(v) + k] : extra_positions[3 * (size_t(v) - n) + k];
  }
  void add_copy(uint32_t v) {
    const double c[3] = {coordinate(v, 0), coordinate(v, 1), coordinate(v, 2)};
    extra_positions.insert(extra_positions.end(), c, c + 3);
  }
  std::vector<uint32_t> triangles, corner_source, face_source;
  std::vector<uint8_t> flipped; // per triangle, against its input winding (set by orientation)
  size_t triangle_count() const { return triangles.size() / 3; }
  Kernel::Point_3 point(uint32_t v) const { return {coordinate(v, 0), coordinate(v, 1), coordinate(v, 2)}; }
  // Keeps the triangles whose flag is 0.
  void erase_flagged(const std::vector<uint8_t>& flag) {
    size_t out = 0;
    for (size_t t = 0; t < triangle_count(); ++t) {
      if (flag[t]) continue;
      for (int k = 0; k < 3; ++k) {
        triangles[3 * out + k] = triangles[3 * t + k];
        corner_source[3 * out + k] = corner_source[3 * t + k];
      }
      face_source[out++] = face_source[t];
    }
    triangles.resize(3 * out), corner_source.resize(3 * out), face_source.resize(out);
  }
};

// Each vertex's representative: itself, or the vertex it is welded to (the smallest index of
// its group, so the result does not depend on the order of the input).
std::vector<uint32_t> weld_exact(const SurfaceMesh& in) {
  const uint32_t n = static_cast<uint32_t>(in.vertex_count());
  const double* p = in.positions.data();
  // Sorting (hash of the coordinates, index) pairs keeps the sort in cache; equal positions
  // have equal hashes, and the few colliding ones are told apart by their coordinates.
  std::vector<std::pair<uint64_t, uint32_t>> keys(n);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 16384), [&](const tbb::blocked_range<uint32_t>& r) {
    for (uint32_t v = r.begin(); v != r.end(); ++v) {
      uint64_t h = 0x9e3779b97f4a7c15ull;
      for (int k = 0; k < 3; ++k) {
        const double x = p[3 * size_t(v) + k];
        const uint64_t b = x == 0 ? 0 : std::bit_cast<uint64_t>(x); // -0 and +0 weld
        h = (h ^ b) * 0xff51afd7ed558ccdull;
        h ^= h >> 32;
      }
      keys[v] = {h, v};
    }
  });
  tbb::parallel_sort(keys.begin(), keys.end());
  auto same = [p](uint32_t a, uint32_t b) {
    return p[3 * size_t(a)] == p[3 * size_t(b)] && p[3 * size_t(a) + 1] == p[3 * size_t(b) + 1] &&
           p[3 * size_t(a) + 2] == p[3 * size_t(b) + 2];
  };
  std::vector<uint32_t> rep(n);
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && keys[j].first == keys[i].first)
      ++j;
    // Within one hash, each vertex joins the first (smallest index) at its position.
    for (size_t a = i; a < j; ++a) {
      rep[keys[a].second] = keys[a].second;
      for (size_t b = i; b < a; ++b)
        if (rep[keys[b].second] == keys[b].second && same(keys[a].second, keys[b].second)) {
          rep[keys[a].second] = keys[b].second;
          break;
        }
    }
    i = j;
  }
  return rep;
}

std::vector<uint32_t> weld_within(const SurfaceMesh& in, double tolerance) {
  const uint32_t n = static_cast<uint32_t>(in.vertex_count());
  struct CellHash {
    size_t operator()(const std::array<int64_t, 3>& c) const {
      return size_t(c[0] * 73856093ll ^ c[1] * 19349663ll ^ c[2] * 83492791ll);
    }
  };
  std::unordered_map<std::array<int64_t, 3>, std::vector<uint32_t>, CellHash> grid;
  auto cell = [&](uint32_t v) {
    std::array<int64_t, 3> c;
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<int64_t>(std::floor(in.positions[3 * v + k] / tolerance));
    return c;
  };
  for (uint32_t v = 0; v < n; ++v)
    grid[cell(v)].push_back(v);
  UnionFind sets(n);
  for (uint32_t v = 0; v < n; ++v) {
    const auto c = cell(v);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (uint32_t w : it->second)
            if (w > v && norm(sub(in.vertex(v), in.vertex(w))) <= tolerance) sets.unite(v, w);
        }
  }
  std::vector<uint32_t> rep(n);
  for (uint32_t v = 0; v < n; ++v)
    rep[v] = sets.find(v);
  return rep;
}

Soup welded_soup(const SurfaceMesh& in, const RepairOptions& o, RepairCounts& counts) {
  Soup s;
  s.input_positions = &in.positions;
  s.triangles = in.triangles;
  s.corner_source = in.triangles;
  s.face_source.resize(in.triangle_count());
  std::iota(s.face_source.begin(), s.face_source.end(), 0u);
  if (!o.weld) return s;
  const double tolerance = o.weld_tolerance * in.diagonal();
  const std::vector<uint32_t> rep = tolerance > 0 ? weld_within(in, tolerance) : weld_exact(in);
  for (uint32_t v = 0; v < rep.size(); ++v)
    counts.welded_vertices += rep[v] != v;
  for (uint32_t& v : s.triangles)
    v = rep[v];
  return s;
}

void remove_repeated_vertex_faces(Soup& s, RepairCounts& counts) {
  std::vector<uint8_t> drop(s.triangle_count(), 0);
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    const uint32_t* v = &s.triangles[3 * t];
    drop[t] = v[0] == v[1] || v[1] == v[2] || v[0] == v[2];
    counts.repeated_vertex_faces += drop[t];
  }
  if (counts.repeated_vertex_faces) s.erase_flagged(drop);
}

// Zero-area triangles (three collinear corners, decided exactly) are removed by splitting the
// triangle across their longest edge at their middle corner: the surface stays closed where
// it was. Slivers in a row need a round each; what is left after that is dropped.
void remove_zero_area_faces(Soup& s, RepairCounts& counts) {
  for (int round = 0; round < 8; ++round) {
    const size_t nt = s.triangle_count();
    std::vector<uint8_t> flat(nt, 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nt, 4096), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t t = r.begin(); t != r.end(); ++t)
        flat[t] = CGAL::collinear(s.point(s.triangles[3 * t]), s.point(s.triangles[3 * t + 1]),
                                  s.point(s.triangles[3 * t + 2]));
    });
    std::unordered_map<uint64_t, std::vector<uint32_t>> wanted; // long edge -> triangles on it
    std::vector<uint8_t> middle_corner(nt); // of each flat triangle: the corner between the others
    for (uint32_t t = 0; t < nt; ++t) {
      if (!flat[t]) continue;
      // The middle corner is the one strictly between the other two.
      const uint32_t* v = &s.triangles[3 * t];
      int middle = 0;
      for (int k = 0; k < 3; ++k)
        if (CGAL::collinear_are_strictly_ordered_along_line(s.point(v[(k + 1) % 3]), s.point(v[k]),
                                                            s.point(v[(k + 2) % 3])))
          middle = k;
      middle_corner[t] = static_cast<uint8_t>(middle);
      wanted[edge_key(v[(middle + 1) % 3], v[(middle + 2) % 3])];
    }
    if (wanted.empty()) return;
    for (uint32_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k) {
        const auto it = wanted.find(edge_key(s.triangles[3 * t + k], s.triangles[3 * t + (k + 1) % 3]));
        if (it != wanted.end()) it->second.push_back(t);
      }
    std::vector<uint8_t> drop(nt, 0), touched(nt, 0);
    bool progress = false;
    for (uint32_t t = 0; t < nt; ++t) {
      if (!flat[t] || touched[t]) continue;
      const uint32_t* v = &s.triangles[3 * t];
      const int mid = middle_corner[t];
      const uint32_t m = v[mid], a = v[(mid + 1) % 3], b = v[(mid + 2) % 3];
      uint32_t across = kNone;
      for (uint32_t g : wanted[edge_key(a, b)])
        if (g != t && !flat[g] && !touched[g]) across = g;
      if (across == kNone) {
        // On a boundary (or across another sliver): gone next round if still alone.
        if (round == 7 || wanted[edge_key(a, b)].size() == 1) drop[t] = 1, touched[t] = 1, progress = true;
        continue;
      }
      // Split `across` = (x, y, d), with {x, y} = {a, b}, into (x, m, d) and (m, y, d).
      uint32_t* g = &s.triangles[3 * across];
      int kx = 0;
      while (!((g[kx] == a && g[(kx + 1) % 3] == b) || (g[kx] == b && g[(kx + 1) % 3] == a)))
        ++kx;
      const uint32_t x = g[kx], y = g[(kx + 1) % 3], d = g[(kx + 2) % 3];
      const uint32_t sx = s.corner_source[3 * across + kx], sy = s.corner_source[3 * across + (kx + 1) % 3],
                     sd = s.corner_source[3 * across + (kx + 2) % 3], sm = s.corner_source[3 * t + mid];
      g[0] = x, g[1] = m, g[2] = d;
      s.corner_source[3 * across] = sx, s.corner_source[3 * across + 1] = sm,
                          s.corner_source[3 * across + 2] = sd;
      s.triangles.insert(s.triangles.end(), {m, y, d});
      s.corner_source.insert(s.corner_source.end(), {sm, sy, sd});
      s.face_source.push_back(s.face_source[across]);
      drop.push_back(0), touched.push_back(1);
      drop[t] = 1, touched[t] = 1, touched[across] = 1;
      progress = true;
    }
    for (uint8_t d : drop)
      counts.zero_area_faces += d;
    s.erase_flagged(drop);
    if (!progress) return;
  }
}

void remove_duplicate_faces(Soup& s, RepairCounts& counts) {
  const size_t nt = s.triangle_count();
  std::vector<std::pair<std::array<uint32_t, 3>, uint32_t>> keys(nt);
  for (uint32_t t = 0; t < nt; ++t) {
    std::array<uint32_t, 3> k = {s.triangles[3 * t], s.triangles[3 * t + 1], s.triangles[3 * t + 2]};
    std::sort(k.begin(), k.end());
    keys[t] = {k, t};
  }
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<uint8_t> drop(nt, 0);
  for (size_t i = 1; i < nt; ++i)
    if (keys[i].first == keys[i - 1].first) drop[keys[i].second] = 1, ++counts.duplicate_faces;
  if (counts.duplicate_faces) s.erase_flagged(drop);
}

// The triangle corner-edge across each corner-edge (3t + k: the edge from corner k to k + 1),
// kNone on boundaries and on the edges of non-manifold fans left unjoined.
std::vector<uint32_t> join_edges(const Soup& s, size_t vertex_count, RepairCounts& counts) {
  const EdgeTable edges(s.triangles, vertex_count);
  std::vector<uint32_t> across(s.triangles.size(), kNone);
  auto forward = [&](uint32_t c) { return s.triangles[c] < s.triangles[next_corner(c)]; };
  for (size_t e = 0; e < edges.edge_count(); ++e) {
    const std::span<const uint32_t> c = edges.corners(e);
    if (c.size() < 2) continue;
    // Of three or more, the first pair running in opposite directions stays joined.
    size_t a = 0, b = 1;
    if (c.size() > 2) {
      ++counts.non_manifold_edges;
      bool found = false;
      for (size_t x = 0; x < c.size() && !found; ++x)
        for (size_t y = x + 1; y < c.size() && !found; ++y)
          if (forward(c[x]) != forward(c[y])) a = x, b = y, found = true;
    }
    across[c[a]] = c[b];
    across[c[b]] = c[a];
  }
  return across;
}

void flip_triangle(Soup& s, std::vector<uint32_t>& across, uint32_t t) {
  // Reversing (a, b, c) to (a, c, b): the edges a-b and c-a trade places, b-c runs backwards.
  std::swap(s.triangles[3 * t + 1], s.triangles[3 * t + 2]);
  std::swap(s.corner_source[3 * t + 1], s.corner_source[3 * t + 2]);
  const uint32_t e0 = across[3 * t], e2 = across[3 * t + 2];
  across[3 * t] = e2, across[3 * t + 2] = e0;
  for (uint32_t k = 0; k < 3; ++k)
    if (across[3 * t + k] != kNone) across[across[3 * t + k]] = 3 * t + k;
}

// Orients each edge-connected component breadth-first; a neighbour that cannot agree (a
// Moebius band) is cut loose. Returns each triangle's component.
std::vector<uint32_t> orient_components(Soup& s, std::vector<uint32_t>& across, RepairCounts& counts) {
  const size_t nt = s.triangle_count();
  std::vector<uint32_t> component(nt, kNone), queue, members;
  std::vector<uint8_t>& flipped = s.flipped;
  flipped.assign(nt, 0);
  uint32_t components = 0;
  for (uint32_t start = 0; start < nt; ++start) {
    if (component[start] != kNone) continue;
    component[start] = components;
    queue.assign(1, start);
    members.clear();
    size_t flips = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      const uint32_t f = queue[q];
      members.push_back(f);
      for (uint32_t k = 0; k < 3; ++k) {
        const uint32_t e = across[3 * f + k];
        if (e == kNone) continue;
        const uint32_t g = e / 3;
        // Agreeing neighbours run the shared edge in opposite directions.
        const bool agrees = s.triangles[e] == s.triangles[3 * f + (k + 1) % 3];
        if (component[g] == kNone) {
          component[g] = components;
          if (!agrees) flip_triangle(s, across, g), flipped[g] = 1, ++flips;
          queue.push_back(g);
        } else if (!agrees) {
          across[3 * f + k] = kNone, across[e] = kNone;
          ++counts.non_orientable_cuts;
        }
      }
    }
    // Keep the orientation most of the component came with.
    if (2 * flips > members.size()) {
      for (uint32_t f : members)
        flip_triangle(s, across, f), flipped[f] ^= 1;
    }
    ++components;
  }
  return component;
}

// One vertex per fan of triangles joined through edges around it (bow-ties, the ends of cut
// edges); the first fan keeps the vertex, the others get copies appended.
void split_fans(Soup& s, const std::vector<uint32_t>& across, RepairCounts& counts) {
  const size_t nc = s.triangles.size();
  UnionFind corners(nc);
  for (uint32_t e = 0; e < nc; ++e) {
    const uint32_t o = across[e];
    if (o == kNone || o < e) continue;
    // Edge e runs from corner e to the next; o runs back: its next corner sits on e's start.
    const uint32_t e_next = e - e % 3 + (e % 3 + 1) % 3, o_next = o - o % 3 + (o % 3 + 1) % 3;
    if (s.triangles[o] == s.triangles[e]) { // left unoriented: both run the same way
      corners.unite(e, o);
      corners.unite(e_next, o_next);
    } else {
      corners.unite(e, o_next);
      corners.unite(e_next, o);
    }
  }
  const size_t nv = s.vertex_count();
  std::vector<uint32_t> fan_of_vertex(nv, kNone);
  std::unordered_map<uint32_t, uint32_t> copy_of_fan;
  for (uint32_t c = 0; c < nc; ++c) {
    const uint32_t v = s.triangles[c], fan = corners.find(c);
    if (fan_of_vertex[v] == kNone) fan_of_vertex[v] = fan;
    if (fan_of_vertex[v] == fan) continue;
    auto [it, added] = copy_of_fan.try_emplace(fan, static_cast<uint32_t>(s.vertex_count()));
    if (added) {
      s.add_copy(v);
      ++counts.split_vertices;
    }
    s.triangles[c] = it->second;
  }
}

// Closed components with a negative volume are turned inside out.
void orient_outward(Soup& s, const std::vector<uint32_t>& across, const std::vector<uint32_t>& component,
                    RepairCounts& counts) {
  const size_t nt = s.triangle_count();
  const uint32_t nc = component.empty() ? 0 : *std::max_element(component.begin(), component.end()) + 1;
  std::vector<uint8_t> open(nc, 0);
  std::vector<double> volume(nc, 0.0);
  std::vector<Vec3> origin(nc, Vec3{0, 0, 0});
  std::vector<uint8_t> has_origin(nc, 0);
  for (uint32_t t = 0; t < nt; ++t) {
    const uint32_t c = component[t];
    for (int k = 0; k < 3; ++k)
      open[c] |= across[3 * t + k] == kNone;
    auto at = [&](int k) {
      const uint32_t v = s.triangles[3 * t + k];
      return Vec3{s.coordinate(v, 0), s.coordinate(v, 1), s.coordinate(v, 2)};
    };
    // Volumes relative to a point of the component, so far-off models keep their digits.
    if (!has_origin[c]) origin[c] = at(0), has_origin[c] = 1;
    volume[c] += dot(sub(at(0), origin[c]), cross(sub(at(1), origin[c]), sub(at(2), origin[c])));
  }
  for (uint32_t t = 0; t < nt; ++t) {
    const uint32_t c = component[t];
    if (open[c] || volume[c] >= 0) continue;
    std::swap(s.triangles[3 * t + 1], s.triangles[3 * t + 2]);
    std::swap(s.corner_source[3 * t + 1], s.corner_source[3 * t + 2]);
    s.flipped[t] ^= 1;
  }
  for (uint8_t f : s.flipped)
    counts.flipped_faces += f;
}

// Drops the vertices no triangle uses; the others keep their relative order.
RepairedMesh compact(Soup& s, size_t input_vertices, RepairCounts& counts) {
  RepairedMesh r;
  const size_t nv = s.vertex_count();
  std::vector<uint32_t> id(nv, kNone);
  for (uint32_t v : s.triangles)
    id[v] = 0;
  uint32_t out = 0;
  for (uint32_t v = 0; v < nv; ++v)
    if (id[v] != kNone) id[v] = out++;
  r.mesh.positions.resize(3 * size_t(out));
  for (uint32_t v = 0; v < nv; ++v)
    if (id[v] != kNone)
      for (int k = 0; k < 3; ++k)
        r.mesh.positions[3 * size_t(id[v]) + k] = s.coordinate(v, k);
  r.vertex_source.assign(out, kNone);
  for (size_t c = 0; c < s.triangles.size(); ++c) {
    uint32_t& v = s.triangles[c];
    v = id[v];
    if (r.vertex_source[v] == kNone) r.vertex_source[v] = s.corner_source[c];
  }
  // Unused: input vertices no remaining corner came from (welded ones are still referenced).
  std::vector<uint8_t> referenced(input_vertices, 0);
  for (uint32_t v : s.corner_source)
    if (v < input_vertices) referenced[v] = 1;
  for (uint8_t x : referenced)
    counts.unused_vertices += !x;
  r.mesh.triangles = std::move(s.triangles);
  r.corner_source = std::move(s.corner_source);
  r.face_source = std::move(s.face_source);
  return r;
}

void fill_holes(RepairedMesh& r, size_t max_edges, RepairCounts& counts) {
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  namespace PMP = CGAL::Polygon_mesh_processing;
  Mesh m;
  const size_t nv = r.mesh.vertex_count();
  for (size_t v = 0; v < nv; ++v)
    m.add_vertex(
        Kernel::Point_3(r.mesh.positions[3 * v], r.mesh.positions[3 * v + 1], r.mesh.positions[3 * v + 2]));
  for (size_t t = 0; t < r.mesh.triangle_count(); ++t)
    if (m.add_face(Mesh::Vertex_index(r.mesh.triangles[3 * t]),
                   Mesh::Vertex_index(r.mesh.triangles[3 * t + 1]),
                   Mesh::Vertex_index(r.mesh.triangles[3 * t + 2])) == Mesh::null_face())
      return; // cannot happen after the splits; leave the holes rather than guess
  std::vector<Mesh::Halfedge_index> holes;
  std::vector<uint8_t> seen(m.number_of_halfedges(), 0);
  for (Mesh::Halfedge_index h : m.halfedges()) {
    if (!m.is_border(h) || seen[h.idx()]) continue;
    size_t length = 0;
    for (Mesh::Halfedge_index x : CGAL::halfedges_around_face(h, m))
      seen[x.idx()] = 1, ++length;
    if (length <= max_edges)
      holes.push_back(h);
    else
      ++counts.holes_left;
  }
  for (Mesh::Halfedge_index h : holes) {
    std::vector<Mesh::Face_index> faces;
    std::vector<Mesh::Vertex_index> vertices;
    const bool ok = std::get<0>(
        PMP::triangulate_refine_and_fair_hole(m, h, std::back_inserter(faces), std::back_inserter(vertices)));
    if (!ok) {
      ++counts.holes_left;
      continue;
    }
    ++counts.holes_filled;
    counts.fill_triangles += faces.size();
    counts.fill_vertices += vertices.size();
  }
  if (!counts.holes_filled) return;
  for (size_t v = nv; v < m.number_of_vertices(); ++v) {
    const auto& p = m.point(Mesh::Vertex_index(static_cast<uint32_t>(v)));
    r.mesh.positions.insert(r.mesh.positions.end(), {p.x(), p.y(), p.z()});
    r.vertex_source.push_back(kNone);
  }
  // Fairing moved the fill's own vertices only; faces past the input's are the fill's.
  for (size_t f = r.mesh.triangle_count(); f < m.number_of_faces(); ++f) {
    for (Mesh::Vertex_index v :
         CGAL::vertices_around_face(m.halfedge(Mesh::Face_index(static_cast<uint32_t>(f))), m)) {
      r.mesh.triangles.push_back(v.idx());
      r.corner_source.push_back(kNone);
    }
    r.face_source.push_back(kNone);
  }
}

} // namespace

bool RepairCounts::changed() const {
  return welded_vertices || repeated_vertex_faces || zero_area_faces || duplicate_faces ||
         non_manifold_edges || non_orientable_cuts || split_vertices || flipped_faces || unused_vertices ||
         holes_filled;
}

nlohmann::json RepairCounts::to_json() const {
  return {{"input", {{"vertices", input_vertices}, {"triangles", input_triangles}}},
          {"welded_vertices", welded_vertices},
          {"repeated_vertex_faces", repeated_vertex_faces},
          {"zero_area_faces", zero_area_faces},
          {"duplicate_faces", duplicate_faces},
          {"non_manifold_edges_cut", non_manifold_edges},
          {"non_orientable_cuts", non_orientable_cuts},
          {"split_vertices", split_vertices},
          {"flipped_faces", flipped_faces},
          {"unused_vertices", unused_vertices},
          {"holes_filled", holes_filled},
          {"fill_triangles", fill_triangles},
          {"fill_vertices", fill_vertices},
          {"holes_left", holes_left},
          {"output", {{"vertices", output_vertices}, {"triangles", output_triangles}}},
          {"changed", changed()}};
}

RepairedMesh repair_mesh(const SurfaceMesh& input, const RepairOptions& o) {
  if (!(o.weld_tolerance >= 0) || !std::isfinite(o.weld_tolerance))
    throw std::invalid_argument("weld_tolerance must be a finite number of at least 0");
  RepairCounts counts;
  counts.input_vertices = input.vertex_count();
  counts.input_triangles = input.triangle_count();
  Soup s = welded_soup(input, o, counts);
  remove_repeated_vertex_faces(s, counts);
  if (o.remove_zero_area) remove_zero_area_faces(s, counts);
  remove_duplicate_faces(s, counts);
  if (o.split_non_manifold || o.orient) {
    std::vector<uint32_t> across = join_edges(s, s.vertex_count(), counts);
    std::vector<uint32_t> component;
    if (o.orient) component = orient_components(s, across, counts);
    if (o.split_non_manifold) split_fans(s, across, counts);
    if (o.orient) orient_outward(s, across, component, counts);
  }
  RepairedMesh r = compact(s, input.vertex_count(), counts);
  if (o.fill_holes > 0 && r.mesh.triangle_count() > 0) fill_holes(r, o.fill_holes, counts);
  counts.output_vertices = r.mesh.vertex_count();
  counts.output_triangles = r.mesh.triangle_count();
  r.counts = counts;
  DELONE_CHECK_MESH(r.mesh,
                    kNoDegenerateFaces | (o.split_non_manifold ? kManifold : 0u) |
                        (o.split_non_manifold && o.orient ? kOriented : 0u),
                    "mesh repair");
  return r;
}

} // namespace delone
