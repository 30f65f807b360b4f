// Making the winding of a manifold triangle mesh consistent, and outward.
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <cstdint>
#include <vector>

namespace delone {

// Flips triangles so that neighbours across every manifold edge agree (breadth-first from one
// triangle per component). Returns each triangle's component (0, 1, ... in order of their
// first triangle); `flipped`, if given, counts the flips.
std::vector<uint32_t> orient_components(SurfaceMesh& mesh, size_t* flipped = nullptr);

// orient_components, then flips each component whose signed volume is negative, so normals
// point outward. Returns how many triangles were flipped.
size_t orient_consistently(SurfaceMesh& mesh);

} // namespace delone
