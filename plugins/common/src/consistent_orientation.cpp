#include <delone_common/consistent_orientation.hpp>

#include <algorithm>
#include <unordered_map>
#include <vector>

namespace delone {

size_t orient_consistently(SurfaceMesh& mesh) {
  const size_t nf = mesh.triangle_count();
  auto key = [](uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); };
  std::unordered_map<uint64_t, std::vector<uint32_t>> edge_faces;
  edge_faces.reserve(2 * nf);
  for (uint32_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      edge_faces[key(mesh.triangles[3 * f + k], mesh.triangles[3 * f + (k + 1) % 3])].push_back(f);
  // Whether face f traverses the edge a->b in that direction.
  auto has_directed = [&](uint32_t f, uint32_t a, uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[3 * f + k] == a && mesh.triangles[3 * f + (k + 1) % 3] == b) return true;
    return false;
  };
  auto flip = [&](uint32_t f) { std::swap(mesh.triangles[3 * f + 1], mesh.triangles[3 * f + 2]); };
  std::vector<char> seen(nf, 0);
  size_t flipped = 0;
  for (uint32_t start = 0; start < nf; ++start) {
    if (seen[start]) continue;
    std::vector<uint32_t> component{start}, queue{start};
    seen[start] = 1;
    while (!queue.empty()) {
      const uint32_t f = queue.back();
      queue.pop_back();
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = mesh.triangles[3 * f + k], b = mesh.triangles[3 * f + (k + 1) % 3];
        const auto& faces = edge_faces[key(a, b)];
        if (faces.size() != 2) continue; // boundary or non-manifold: no agreement to enforce
        const uint32_t g = faces[0] == f ? faces[1] : faces[0];
        if (seen[g]) continue;
        seen[g] = 1;
        // Consistent neighbours traverse the shared edge in opposite directions.
        if (has_directed(g, a, b)) flip(g), ++flipped;
        component.push_back(g);
        queue.push_back(g);
      }
    }
    double volume = 0;
    for (uint32_t f : component) {
      const Vec3 a = mesh.vertex(mesh.triangles[3 * f]), b = mesh.vertex(mesh.triangles[3 * f + 1]),
                 c = mesh.vertex(mesh.triangles[3 * f + 2]);
      volume += dot(a, cross(b, c));
    }
    if (volume < 0)
      for (uint32_t f : component)
        flip(f), ++flipped;
  }
  return flipped;
}

} // namespace delone
