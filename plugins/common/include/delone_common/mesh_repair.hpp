// Turning messy but valid triangle soups (split vertices at glTF seams, CAD exports with
// repeated-vertex faces, non-manifold vertices and edges, zero-area slivers, flipped parts)
// into oriented 2-manifolds the algorithms can work on, with a count of everything changed.
// The passes follow CGAL's Polygon Mesh Processing repair (repair_polygon_soup,
// orient_polygon_soup, duplicate_non_manifold_vertices), fused over one edge table.
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace delone {

struct RepairOptions {
  // Vertices closer than this fraction of the bounding-box diagonal become one; 0: only
  // vertices at exactly the same position.
  double weld_tolerance = 0;
  bool weld = true;
  // Triangles whose three corners lie on a line: a neighbour across the long edge is split
  // at the middle corner, which removes the sliver without opening the surface.
  bool remove_zero_area = true;
  // Edges of three or more triangles are cut (the best-matched pair stays joined) and
  // vertices whose triangles form several fans get one copy per fan.
  bool split_non_manifold = true;
  // Neighbours agree; closed components face outward, open ones keep most of their input.
  bool orient = true;
  // Holes with at most this many boundary edges are filled by a triangulation refined and
  // faired like its surroundings (CGAL's triangulate_refine_and_fair_hole); 0: none.
  size_t fill_holes = 0;
};

struct RepairCounts {
  size_t input_vertices = 0, input_triangles = 0;
  size_t welded_vertices = 0;       // vertices merged into another
  size_t repeated_vertex_faces = 0; // removed
  size_t zero_area_faces = 0;       // removed (by a split of their neighbour, or dropped)
  size_t duplicate_faces = 0;       // removed
  size_t non_manifold_edges = 0;    // cut
  size_t non_orientable_cuts = 0;   // edges cut because no consistent orientation crossed them
  size_t split_vertices = 0;        // copies added for fans around one vertex
  size_t flipped_faces = 0;
  size_t unused_vertices = 0; // dropped
  size_t holes_filled = 0, fill_triangles = 0, fill_vertices = 0;
  size_t holes_left = 0; // boundary loops longer than fill_holes
  size_t output_vertices = 0, output_triangles = 0;
  bool changed() const;
  nlohmann::json to_json() const;
};

inline constexpr uint32_t kNoSource = std::numeric_limits<uint32_t>::max();

struct RepairedMesh {
  SurfaceMesh mesh;
  // For each output triangle corner, the input vertex it was (kNoSource on filled holes):
  // attributes are read through it, so the seams welding crossed keep both sides' values.
  std::vector<uint32_t> corner_source;
  // For each output vertex, one input vertex it came from (kNoSource: added by a fill).
  std::vector<uint32_t> vertex_source;
  // For each output triangle, the input triangle it came from (kNoSource: a fill).
  std::vector<uint32_t> face_source;
  RepairCounts counts;
};

// Throws std::invalid_argument for a negative or non-finite tolerance.
RepairedMesh repair_mesh(const SurfaceMesh& input, const RepairOptions& options);

} // namespace delone
