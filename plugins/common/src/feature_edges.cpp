#include <delone_common/edge_table.hpp>
#include <delone_common/feature_edges.hpp>
#include <delone_common/metric_refinement.hpp>
#include <delone_common/union_find.hpp>
#include <delone_common/vertex_normals.hpp>

#include <algorithm>
#include <cmath>

namespace delone {

FeatureEdges feature_edges(const SurfaceMesh& mesh, double feature_angle_degrees, bool keep_boundary) {
  FeatureEdges f;
  const std::vector<Vec3> normal = face_normals(mesh);
  const EdgeTable edges(mesh.triangles, mesh.vertex_count());
  const bool creases = feature_angle_degrees > 0 && feature_angle_degrees < 180;
  const double cos_limit = std::cos(feature_angle_degrees * M_PI / 180);
  for (size_t e = 0; e < edges.edge_count(); ++e) {
    const std::span<const uint32_t> c = edges.corners(e);
    if (c.size() == 1) {
      if (keep_boundary) {
        f.edges.push_back(edges.key(e));
        ++f.boundary_edges;
      }
    } else if (c.size() == 2 && creases) {
      if (dot(normal[c[0] / 3], normal[c[1] / 3]) < cos_limit) {
        f.edges.push_back(edges.key(e));
        ++f.crease_edges;
      }
    }
  }
  // Creases of fewer than five edges are noise (a scanned or coarse mesh), not features.
  if (f.crease_edges > 0) {
    std::vector<uint32_t> verts;
    for (uint64_t e : f.edges) {
      verts.push_back(uint32_t(e >> 32));
      verts.push_back(uint32_t(e & 0xffffffffu));
    }
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    UnionFind chains(verts.size());
    auto idx = [&](uint32_t v) {
      return uint32_t(std::lower_bound(verts.begin(), verts.end(), v) - verts.begin());
    };
    auto find = [&](uint32_t v) { return chains.find(v); };
    for (uint64_t e : f.edges)
      chains.unite(idx(uint32_t(e >> 32)), idx(uint32_t(e & 0xffffffffu)));
    std::vector<uint32_t> size(verts.size(), 0);
    for (uint64_t e : f.edges)
      ++size[find(idx(uint32_t(e >> 32)))];
    std::vector<uint64_t> kept;
    for (uint64_t e : f.edges)
      if (size[find(idx(uint32_t(e >> 32)))] >= 5) kept.push_back(e);
    f.crease_edges -= f.edges.size() - kept.size(); // boundary loops are kept whole
    f.edges.swap(kept);
  }
  std::vector<uint32_t> ends;
  for (uint64_t e : f.edges) {
    ends.push_back(uint32_t(e >> 32));
    ends.push_back(uint32_t(e & 0xffffffffu));
  }
  std::sort(ends.begin(), ends.end());
  for (size_t i = 0; i < ends.size();) {
    size_t j = i;
    while (j < ends.size() && ends[j] == ends[i])
      ++j;
    if (j - i != 2) f.corners.push_back(ends[i]);
    i = j;
  }
  // Where a curve turns by more than the feature angle, its vertex is a corner too.
  if (creases) {
    std::vector<std::vector<uint32_t>> next(mesh.vertex_count());
    for (uint64_t e : f.edges) {
      next[e >> 32].push_back(uint32_t(e & 0xffffffffu));
      next[e & 0xffffffffu].push_back(uint32_t(e >> 32));
    }
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
      if (next[v].size() != 2) continue;
      const Vec3 a = sub(mesh.vertex(v), mesh.vertex(next[v][0])),
                 b = sub(mesh.vertex(next[v][1]), mesh.vertex(v));
      const double la = norm(a), lb = norm(b);
      if (la > 0 && lb > 0 && dot(a, b) < cos_limit * la * lb) f.corners.push_back(v);
    }
    std::sort(f.corners.begin(), f.corners.end());
  }
  return f;
}

} // namespace delone
