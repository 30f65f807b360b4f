#include <delone_common/mesh_invariants.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/plugin_host.hpp>

#include <cmath>
#include <string>

namespace delone {

void check_mesh_invariants(const SurfaceMesh& m, unsigned promises, const char* pass) {
  const auto broken = [&](const std::string& what) {
    throw PluginError(DELONE_ERROR_INTERNAL, std::string("invariant broken after ") + pass + ": " + what);
  };
  if (m.positions.size() % 3 || m.triangles.size() % 3) broken("array sizes are not multiples of 3");
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (!std::isfinite(m.positions[i])) broken("vertex " + std::to_string(i / 3) + " is not finite");
  const size_t n = m.vertex_count();
  for (size_t i = 0; i < m.triangles.size(); ++i)
    if (m.triangles[i] >= n)
      broken("triangle " + std::to_string(i / 3) + " refers to vertex " + std::to_string(m.triangles[i]) +
             " of " + std::to_string(n));
  if (!(promises & (kNoDegenerateFaces | kManifold | kOriented | kClosed))) return;
  const Topology t = compute_topology(m);
  if (t.degenerate_faces) broken(std::to_string(t.degenerate_faces) + " triangles repeat a vertex");
  if ((promises & kManifold) && t.non_manifold_edges)
    broken(std::to_string(t.non_manifold_edges) + " non-manifold edges");
  if ((promises & kManifold) && t.non_manifold_vertices)
    broken(std::to_string(t.non_manifold_vertices) + " non-manifold vertices");
  if ((promises & kOriented) && !t.consistently_oriented)
    broken("neighbouring triangles disagree on orientation");
  if ((promises & kClosed) && t.boundary_edges) broken(std::to_string(t.boundary_edges) + " boundary edges");
}

} // namespace delone
