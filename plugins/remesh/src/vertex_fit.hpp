// Moves the output's vertices off the input along their normals so that the surface they span
// lies on both sides of the input: an interpolating mesh has all its chordal error on one side
// of a curved part (the sagitta), and a vertex raised by half of it halves the error there.
// Each vertex takes the offset that minimises the largest distance of the fine vertices near it
// (a one-dimensional minimax problem), in damped Jacobi sweeps, where the error is large; then
// the vertices of the worst spot are tried at the other fine vertices of their cells, again
// until the largest error stops falling.
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace delone::remesh {

struct VertexFitOptions {
  int sweeps = 4;            // Jacobi sweeps (6 gave the same errors on armadillo and elephant at 5k and 20k)
  double damping = 0.5;      // of each sweep's own optimum (neighbours move too)
  double max_offset = 0.5;   // of the vertex's shortest edge
  double min_angle = 20;     // degrees: no triangle goes below it (or below its own, if lower)
  double active_share = 0.6; // vertices whose triangles' error is above this share of the worst move
  int spot_rounds = 40;      // of moving the worst spot's vertices within their cells
  double spot_share = 0.95;  // of the worst error: the triangles of the worst spot,
  size_t spot_triangles = 64;           // at most this many, worst first
  size_t spot_candidates = 4;           // fine vertices of a cell measured both ways, of the best ranked
  std::function<void(double)> progress; // between steps, with the fraction done (may throw)
};

struct VertexFitStats {
  size_t moved = 0;
  size_t relocated = 0;                     // moves within the cells, at the worst spots
  double max_offset = 0, mean_offset = 0;   // model units, over the moved vertices
  double error_before = 0, error_after = 0; // largest fine-vertex distance to the output
};

// out: the mesh, its vertices on fine vertices; owner: the output vertex of each fine vertex;
// fixed[s] != 0: s stays (corners, kept curves, boundaries). out's positions change.
VertexFitStats fit_vertices(SurfaceMesh& out, const std::vector<uint32_t>& owner, const SurfaceMesh& fine,
                            const std::vector<uint8_t>& fixed, const VertexFitOptions& options);

} // namespace delone::remesh
