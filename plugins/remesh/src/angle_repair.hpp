// Removes the small angles the dual of a metric Voronoi diagram leaves (anisotropy, gradation,
// sites placed for the error, crease sampling) by local operations on the output mesh whose
// vertices stay on fine-sampling vertices: edge flips, vertex moves and, for needles, edge
// collapses. Every operation must raise the smallest angle where it acts, turn no triangle
// over and keep the approximation error of the cells it touches within bounds.
#pragma once

#include <delone_common/progress.hpp>

#include <delone_common/farthest_point_sampling.hpp>
#include <delone_common/surface_mesh.hpp>

#include <cstdint>
#include <vector>

namespace delone::remesh {

struct AngleRepairOptions {
  double min_angle = 20;        // degrees: triangles below it are worked on
  double max_normal_angle = 30; // degrees between a flip's two new triangles
  double error_share = 0.9;     // a cell's error may grow to this share of the worst cell's
  double collapse_share = 0.25; // collapses may remove this share of the vertices; splits
                                // of the worst-approximated cells' edges then restore the count
  int rounds = 12;
  ProgressFn poll; // called with 0 now and then: a cancellation poll
};

struct AngleRepairStats {
  size_t flips = 0, moves = 0, collapses = 0, splits = 0;
  size_t remaining = 0;     // triangles still under min_angle
  size_t corner_exempt = 0; // under it at a corner where two kept curves meet at a smaller angle
  bool reverted = false;    // undone: it changed the mesh's topology (see build_enet)
};

// out: the mesh (its vertex s at fine vertex sites[s]); owner: the site index of each fine
// vertex (its Voronoi cell); fixed[s] != 0: vertex s never moves (corners). Vertices on kept
// curves (graph.vertex_constrained) move only along their curve. Collapsed vertices are
// removed from out and sites, split vertices appended; owner is updated to the cells.
AngleRepairStats repair_small_angles(SurfaceMesh& out, std::vector<uint32_t>& sites,
                                     std::vector<uint32_t>& owner, const SurfaceMesh& fine,
                                     const MetricGraph& graph, const std::vector<uint8_t>& fixed,
                                     const AngleRepairOptions& options);

} // namespace delone::remesh
