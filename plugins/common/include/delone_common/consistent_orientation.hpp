// Making the winding of a manifold triangle mesh consistent, and outward.
#pragma once

#include <delone_common/surface_mesh.hpp>

namespace delone {

// Flips triangles so that neighbours across every manifold edge agree (breadth-first from one
// triangle per component), then flips each closed component whose signed volume is negative,
// so normals point outward. Returns how many triangles were flipped.
size_t orient_consistently(SurfaceMesh& mesh);

} // namespace delone
