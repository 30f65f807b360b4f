// Voronoi diagrams sampled on a fine mesh: each vertex labelled with its site (by a geodesic
// metric, an SEG metric or the per-site tensors of Labelle and Shewchuk), the cells' connected
// pieces (orphans: a cell in more than one piece), the sites that remove the orphans (paper 002
// section 5: added where an orphan piece lies), and the mesh cut along the cell boundaries.
#pragma once

#include <delone_common/progress.hpp>

#include <delone_common/surface_mesh.hpp>
#include <delone_common/surface_metric.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace delone {

// Labelle and Shewchuk, "Anisotropic Voronoi diagrams and guaranteed-quality anisotropic mesh
// generation" (2003): site s owns the tensor M_s and a point x goes to the site with the
// smallest sqrt((x - p_s)^T M_s (x - p_s)). Exact: sites are visited by Euclidean distance
// until no farther one can be nearer (M_s >= lambda_min I bounds every distance from below).
// Returns the site index of each vertex of `mesh` (its positions are what is labelled).
// A point's cell: its site and distance, and the second-nearest site and distance (a lower
// bound of it where that is all the search proves), whose gap says how deep in its cell it is.
struct CellLabel {
  uint32_t site = UINT32_MAX, second = UINT32_MAX;
  double distance = 0, second_distance = 0;
  double margin() const { return second_distance - distance; }
};

class TensorSites {
public:
  TensorSites(const std::vector<Vec3>& sites, const std::vector<MetricTensor>& tensors); // kept by reference
  ~TensorSites();
  TensorSites(const TensorSites&) = delete;
  TensorSites& operator=(const TensorSites&) = delete;
  // The index of x's site and x's distance to it.
  std::pair<uint32_t, double> nearest(const Vec3& x) const;
  CellLabel label(const Vec3& x) const;

private:
  struct Index;
  const std::vector<Vec3>& sites_;
  const std::vector<MetricTensor>& tensors_;
  double lambda_ = 0; // the smallest eigenvalue of every tensor
  std::unique_ptr<Index> index_;
};

std::vector<uint32_t> labelle_shewchuk_cells(const SurfaceMesh& mesh, const std::vector<Vec3>& sites,
                                             const std::vector<MetricTensor>& tensors,
                                             std::vector<double>* distances = nullptr);

// Splits, `rounds` times, every edge whose ends lie in different cells at its midpoint, the
// triangles around it as in red-green refinement (one, two or three of their edges split), so
// that cell boundaries are resolved finer than the mesh. For metrics that can be evaluated
// anywhere (SEG, Labelle-Shewchuk): `data` holds k values per vertex (the embedding, or the
// position), interpolated linearly at a midpoint, where `label_of(values)` labels it. Edges no
// longer than `shortest` (in data's units; 0: none) are left: a mesh already that fine near the
// boundaries needs no more. Windings are kept.
using CellQuery = std::function<CellLabel(const double* values)>;
void refine_cell_boundaries(SurfaceMesh& mesh, std::vector<double>& data, size_t k,
                            std::vector<CellLabel>& labels, const CellQuery& label_of, int rounds,
                            double shortest = 0, const ProgressFn& poll = {});

// A piece of a cell away from its site in which no vertex is deeper in the cell than the edges
// around it are long (margin <= the longest incident edge, `edge_length(u, v)` in the metric's
// units) is a tip of the cell passing between samples, not a piece the samples prove apart: its
// vertices go to their second-nearest site. Returns how many vertices were relabelled.
size_t settle_unresolved_pieces(const SurfaceMesh& mesh, std::vector<CellLabel>& labels,
                                const std::vector<uint32_t>& site_vertex,
                                const std::function<double(uint32_t u, uint32_t v)>& edge_length,
                                const ProgressFn& poll = {});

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
                       const std::vector<uint32_t>& site_vertex, const std::vector<double>& distance,
                       const ProgressFn& poll = {});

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
                         const std::function<double(uint32_t u, uint32_t v)>& crossing,
                         const ProgressFn& poll = {});

} // namespace delone
