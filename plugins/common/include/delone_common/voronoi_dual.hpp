// The triangulation dual to a Voronoi diagram sampled on a fine mesh (each fine vertex
// labelled with its nearest site), and the checks that make it a 2-manifold: orphans (cells
// in several pieces), cells that are not disks, edges with other than two triangles (one on a
// boundary), vertices whose triangles are not a single fan, adjacent cells with no dual edge
// between them, and boundary loops too few cells meet to keep the hole.
#pragma once

#include <delone_common/progress.hpp>

#include <delone_common/farthest_point_sampling.hpp>

#include <cstdint>
#include <vector>

namespace delone {

struct VoronoiDual {
  std::vector<uint32_t> triangles; // over site indices, oriented like the fine mesh
  size_t orphan_pieces = 0;        // pieces of cells not holding their site
  size_t non_disk_cells = 0;       // one piece, but Euler characteristic != 1
  size_t non_manifold_edges = 0;   // dual edges with a wrong number or orientation of triangles
  size_t non_manifold_vertices = 0;
  size_t lonely_sites = 0;        // sites with no triangle
  size_t missing_dual_edges = 0;  // pairs of adjacent cells with no dual edge between them
  size_t thin_boundary_loops = 0; // boundary loops met by fewer than three cells
  // Fine vertices whose insertion as sites repairs the above: for each offending cell (or
  // orphan piece) its farthest vertex from its site. Empty when the dual is a 2-manifold.
  std::vector<uint32_t> repairs;
  bool manifold() const { return repairs.empty(); }
};

// `owner[v]` is the site index of fine vertex v, `distance[v]` its distance to that site and
// `sites[s]` the fine vertex of site s; `graph` is the fine mesh's (for its edges).
VoronoiDual voronoi_dual(const SurfaceMesh& fine, const MetricGraph& graph,
                         const std::vector<uint32_t>& owner, const std::vector<double>& distance,
                         const std::vector<uint32_t>& sites, const ProgressFn& poll = {});

} // namespace delone
