#include <delone_common/index_groups.hpp>
#include <delone_common/vertex_normals.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <unordered_map>

namespace delone {

std::vector<Vec3> face_normals(const SurfaceMesh& mesh) {
  std::vector<Vec3> normal(mesh.triangle_count());
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, normal.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t f = r.begin(); f != r.end(); ++f) {
          const auto t = mesh.triangle(f);
          const Vec3 n =
              cross(sub(mesh.vertex(t[1]), mesh.vertex(t[0])), sub(mesh.vertex(t[2]), mesh.vertex(t[0])));
          const double l = norm(n);
          normal[f] = l > 0 ? scale(1.0 / l, n) : Vec3{0, 0, 0};
        }
      });
  return normal;
}

namespace {

// Corners (3 face + corner) of each vertex in face order: corners[start[v] .. start[v + 1]).
// The weight of face f's normal at its corner c.
double corner_weight(const SurfaceMesh& mesh, NormalWeighting weighting, size_t f, int c) {
  const auto t = mesh.triangle(f);
  if (weighting == NormalWeighting::Uniform) return 1.0;
  if (weighting == NormalWeighting::Area)
    return 0.5 *
           norm(cross(sub(mesh.vertex(t[1]), mesh.vertex(t[0])), sub(mesh.vertex(t[2]), mesh.vertex(t[0]))));
  const Vec3 u = sub(mesh.vertex(t[(c + 1) % 3]), mesh.vertex(t[c]));
  const Vec3 v = sub(mesh.vertex(t[(c + 2) % 3]), mesh.vertex(t[c]));
  return std::atan2(norm(cross(u, v)), dot(u, v));
}

} // namespace

std::vector<double> unsplit_vertex_normals(const SurfaceMesh& mesh, NormalWeighting weighting) {
  const size_t nv = mesh.vertex_count();
  const std::vector<Vec3> face_normal = face_normals(mesh);
  // A gather per vertex: no write conflicts, and the corners of a vertex are summed in face
  // order whatever the threads.
  const IndexGroups vc = group_indices(mesh.triangles, nv);
  std::vector<double> normals(3 * nv, 0.0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 2048), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v) {
      Vec3 sum{0, 0, 0};
      for (uint32_t i = vc.begin(v); i < vc.end(v); ++i) {
        const uint32_t f = vc.items[i] / 3, c = vc.items[i] % 3;
        const double w = corner_weight(mesh, weighting, f, int(c));
        sum = add(sum, scale(w, face_normal[f]));
      }
      const double l = norm(sum);
      if (l > 0)
        for (int k = 0; k < 3; ++k)
          normals[3 * v + size_t(k)] = sum[size_t(k)] / l;
    }
  });
  return normals;
}

VertexNormals vertex_normals(const SurfaceMesh& mesh, NormalWeighting weighting,
                             double feature_angle_degrees) {
  const size_t nv = mesh.vertex_count();
  const std::vector<Vec3> face_normal = face_normals(mesh);
  const IndexGroups vc = group_indices(mesh.triangles, nv);
  const std::vector<uint32_t>&start = vc.offset, &corners = vc.items;

  VertexNormals out;
  out.mesh = mesh;
  out.source.resize(nv);
  std::iota(out.source.begin(), out.source.end(), 0u);
  out.normals.assign(3 * nv, 0.0);
  const double cos_feature = std::cos(feature_angle_degrees * M_PI / 180.0);
  for (size_t v = 0; v < nv; ++v) {
    const uint32_t b = start[v], e = start[v + 1];
    if (b == e) continue;
    // Group the fan: two faces sharing an edge at v join when their normals are close.
    std::vector<uint32_t> group(e - b);
    std::iota(group.begin(), group.end(), 0u);
    std::function<uint32_t(uint32_t)> find = [&](uint32_t x) {
      return group[x] == x ? x : group[x] = find(group[x]);
    };
    if (feature_angle_degrees > 0) {
      std::unordered_map<uint32_t, uint32_t> by_other; // other vertex of an edge at v -> local face
      for (uint32_t i = b; i < e; ++i) {
        const uint32_t f = corners[i] / 3, c = corners[i] % 3;
        for (uint32_t w : {mesh.triangles[3 * f + (c + 1) % 3], mesh.triangles[3 * f + (c + 2) % 3]}) {
          auto [it, fresh] = by_other.emplace(w, i - b);
          if (!fresh) {
            const uint32_t g = corners[b + it->second] / 3;
            if (dot(face_normal[f], face_normal[g]) >= cos_feature) group[find(i - b)] = find(it->second);
          }
        }
      }
    } else {
      std::fill(group.begin(), group.end(), 0u);
    }
    std::unordered_map<uint32_t, uint32_t> vertex_of_group;
    for (uint32_t i = b; i < e; ++i) {
      const uint32_t root = feature_angle_degrees > 0 ? find(i - b) : 0;
      uint32_t target = uint32_t(v);
      auto it = vertex_of_group.find(root);
      if (it != vertex_of_group.end()) {
        target = it->second;
      } else {
        if (!vertex_of_group.empty()) {
          // A new fan at a crease: a copy of the vertex.
          target = uint32_t(out.mesh.vertex_count());
          for (int k = 0; k < 3; ++k)
            out.mesh.positions.push_back(mesh.positions[3 * v + k]);
          out.normals.insert(out.normals.end(), {0.0, 0.0, 0.0});
          out.source.push_back(uint32_t(v));
          if (vertex_of_group.size() == 1) ++out.split_vertices;
        }
        vertex_of_group.emplace(root, target);
      }
      const uint32_t f = corners[i] / 3, c = corners[i] % 3;
      out.mesh.triangles[3 * f + c] = target;
      const double w = corner_weight(mesh, weighting, f, int(c));
      for (int k = 0; k < 3; ++k)
        out.normals[3 * target + k] += w * face_normal[f][k];
    }
  }
  for (size_t v = 0; v < out.mesh.vertex_count(); ++v) {
    const double l =
        std::sqrt(out.normals[3 * v] * out.normals[3 * v] + out.normals[3 * v + 1] * out.normals[3 * v + 1] +
                  out.normals[3 * v + 2] * out.normals[3 * v + 2]);
    if (l > 0)
      for (int k = 0; k < 3; ++k)
        out.normals[3 * v + k] /= l;
  }
  return out;
}

} // namespace delone
