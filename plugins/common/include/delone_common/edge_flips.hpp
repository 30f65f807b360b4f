// Angle-improving edge flips on a manifold triangle mesh: an edge between two nearly coplanar
// triangles is flipped when that raises the pair's smallest angle (the Lawson flip with the
// max-min angle criterion, which in the plane converges to the Delaunay triangulation).
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <cstdint>
#include <vector>

namespace delone {

struct FlipOptions {
  double max_normal_angle = 20; // degrees between the two triangles' normals, before and after
  size_t max_passes = 20;
};

// `keep[v]` != 0 marks vertices on kept curves: an edge joining two of them is never flipped.
// Returns the number of flips. Orientation and manifoldness are preserved.
size_t improve_by_flips(SurfaceMesh& mesh, const std::vector<uint8_t>& keep, const FlipOptions& options = {});

} // namespace delone
