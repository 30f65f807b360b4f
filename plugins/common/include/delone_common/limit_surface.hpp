// The limit surface of a subdivision cage (Catmull-Clark or Loop), sampled on a grid in every
// ptex face through OpenSubdiv's feature-adaptive patch table: exact positions, normals and
// principal curvatures (from the patches' first and second derivatives).
#pragma once

#include <delone_common/curvature.hpp>
#include <delone_common/surface_mesh.hpp>

#include <vector>

namespace delone {

enum class SubdivisionScheme { CatmullClark, Loop };

struct LimitSampling {
  SurfaceMesh mesh;                   // welded samples, triangulated, wound like the cage
  std::vector<CurvatureFrame> frames; // exact shape operator at every sample
  size_t ptex_faces = 0;
  int grid = 0; // samples per ptex face edge
};

// The cage's faces arrive as triangles (Delone's meshes hold triangles), so Catmull-Clark
// refines the triangulated cage. Throws std::invalid_argument if OpenSubdiv rejects the
// topology (non-manifold cages).
LimitSampling sample_limit_surface(const SurfaceMesh& cage, SubdivisionScheme scheme, int grid);

} // namespace delone
