// Invariant checks after mesh-changing passes, on in the checked build (DELONE_CHECKED, see
// scripts/build-checked.sh): each pass states what it promises and DELONE_CHECK_MESH throws
// an internal error naming the pass and the first violation. Off (no code) otherwise.
#pragma once

#include <delone_common/surface_mesh.hpp>

namespace delone {

enum MeshPromise : unsigned {
  kIndicesInRange = 0,          // always checked: every index below the vertex count, positions finite
  kNoDegenerateFaces = 1u << 0, // no triangle repeats a vertex
  kManifold = 1u << 1,          // no edge of three or more triangles, every vertex one fan
  kOriented = 1u << 2,          // neighbours agree on orientation
  kClosed = 1u << 3,            // no boundary edge
};

// Throws PluginError(DELONE_ERROR_INTERNAL, "invariant broken after <pass>: ...").
void check_mesh_invariants(const SurfaceMesh& mesh, unsigned promises, const char* pass);

} // namespace delone

#if defined(DELONE_CHECKED) && DELONE_CHECKED
#define DELONE_CHECK_MESH(mesh, promises, pass) ::delone::check_mesh_invariants((mesh), (promises), (pass))
#else
#define DELONE_CHECK_MESH(mesh, promises, pass) ((void)0)
#endif
