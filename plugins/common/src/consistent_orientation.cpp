#include <delone_common/consistent_orientation.hpp>
#include <delone_common/edge_table.hpp>

#include <algorithm>
#include <utility>

namespace delone {

std::vector<uint32_t> orient_components(SurfaceMesh& mesh, size_t* flipped) {
  const size_t nf = mesh.triangle_count();
  constexpr uint32_t none = UINT32_MAX;
  // The triangle across each manifold edge (boundary or non-manifold edges: no agreement to
  // enforce).
  std::vector<uint32_t> across = EdgeTable(mesh.triangles, mesh.vertex_count()).manifold_opposites(3 * nf);
  for (uint32_t& c : across)
    if (c != none) c /= 3;
  // Whether face f, as given, traverses the edge a->b in that direction.
  auto has_directed = [&](uint32_t f, uint32_t a, uint32_t b) {
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[3 * f + k] == a && mesh.triangles[3 * f + (k + 1) % 3] == b) return true;
    return false;
  };
  // Flips are decided on the triangles as given and applied at the end (a flip renumbers a
  // triangle's edges, which `across` is indexed by).
  std::vector<uint8_t> flip(nf, 0);
  std::vector<uint32_t> component(nf, none);
  std::vector<uint32_t> queue;
  uint32_t components = 0;
  for (uint32_t start = 0; start < nf; ++start) {
    if (component[start] != none) continue;
    component[start] = components;
    queue.assign(1, start);
    while (!queue.empty()) {
      const uint32_t f = queue.back();
      queue.pop_back();
      for (int k = 0; k < 3; ++k) {
        const uint32_t g = across[3 * f + k];
        if (g == none || component[g] != none) continue;
        component[g] = components;
        // Consistent neighbours traverse the shared edge in opposite directions.
        const uint32_t a = mesh.triangles[3 * f + k], b = mesh.triangles[3 * f + (k + 1) % 3];
        flip[g] = has_directed(g, a, b) != bool(flip[f]);
        queue.push_back(g);
      }
    }
    ++components;
  }
  size_t flips = 0;
  for (uint32_t f = 0; f < nf; ++f)
    if (flip[f]) std::swap(mesh.triangles[3 * f + 1], mesh.triangles[3 * f + 2]), ++flips;
  if (flipped) *flipped = flips;
  return component;
}

size_t orient_consistently(SurfaceMesh& mesh) {
  size_t flipped = 0;
  const std::vector<uint32_t> component = orient_components(mesh, &flipped);
  uint32_t components = 0;
  for (uint32_t c : component)
    components = std::max(components, c + 1);
  std::vector<double> volume(components, 0.0);
  for (size_t f = 0; f < component.size(); ++f) {
    const Vec3 a = mesh.vertex(mesh.triangles[3 * f]), b = mesh.vertex(mesh.triangles[3 * f + 1]),
               c = mesh.vertex(mesh.triangles[3 * f + 2]);
    volume[component[f]] += dot(a, cross(b, c));
  }
  for (size_t f = 0; f < component.size(); ++f)
    if (volume[component[f]] < 0) std::swap(mesh.triangles[3 * f + 1], mesh.triangles[3 * f + 2]), ++flipped;
  return flipped;
}

} // namespace delone
