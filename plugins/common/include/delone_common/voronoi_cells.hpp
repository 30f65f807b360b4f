// Voronoi diagrams sampled on a fine mesh: each vertex labelled with its site (by a geodesic
// metric, an SEG metric or the per-site tensors of Labelle and Shewchuk), the cells' connected
// pieces (orphans: a cell in more than one piece), the sites that remove the orphans (paper 002
// section 5: added where an orphan piece lies), and the mesh cut along the cell boundaries.
#pragma once

#include <delone_common/surface_mesh.hpp>
#include <delone_common/surface_metric.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace delone {

// Labelle and Shewchuk, "Anisotropic Voronoi diagrams and guaranteed-quality anisotropic mesh
// generation" (2003): site s owns the tensor M_s and a point x goes to the site with the
// smallest sqrt((x - p_s)^T M_s (x - p_s)). Exact: sites are visited by Euclidean distance
// until no farther one can be nearer (M_s >= lambda_min I bounds every distance from below).
// Returns the site index of each vertex of `mesh` (its positions are what is labelled).
std::vector<uint32_t> labelle_shewchuk_cells(const SurfaceMesh& mesh, const std::vector<Vec3>& sites,
                                             const std::vector<MetricTensor>& tensors,
                                             std::vector<double>* distances = nullptr);

// The connected pieces of each cell over the mesh's edges (vertices of one site joined by an
// edge are one piece).
struct CellPieces {
  std::vector<uint32_t> piece;          // per vertex
  std::vector<uint32_t> piece_site;     // per piece: its site
  std::vector<uint32_t> pieces_of_site; // per site: how many pieces (0: the site owns nothing)
  // Pieces that do not hold their site's own vertex (orphans), and in each the vertex farthest
  // from the site: where a site is added to remove it.
  std::vector<uint32_t> orphan_pieces;
  std::vector<uint32_t> orphan_vertices;
  size_t orphan_cells() const; // cells in more than one piece
};

// `owner[v]` is the site index of vertex v, `site_vertex[s]` the vertex site s stands on, and
// `distance[v]` the distance of v to its site (to choose each orphan's farthest vertex).
CellPieces cell_pieces(const SurfaceMesh& mesh, const std::vector<uint32_t>& owner,
                       const std::vector<uint32_t>& site_vertex, const std::vector<double>& distance);

// The mesh cut along the cell boundaries: a triangle whose corners lie in two cells is split
// where the boundary crosses its edges, one in three cells also at its centroid, each piece
// keeping its winding. `crossing(u, v)` is where, from u (0) to v (1), the boundary between
// owner[u]'s and owner[v]'s cells crosses the edge. Cut points are shared by the triangles of
// an edge, so the result is as conforming as the input.
struct CellMesh {
  SurfaceMesh mesh;
  std::vector<uint32_t> region;        // per triangle: its site index
  std::vector<uint32_t> vertex_source; // per vertex: the input vertex it lies nearest to
};
CellMesh cut_along_cells(const SurfaceMesh& mesh, const std::vector<uint32_t>& owner,
                         const std::function<double(uint32_t u, uint32_t v)>& crossing);

} // namespace delone
