// The curves a remesher must keep: boundary edges and creases (edges whose two faces' normals
// differ by more than a feature angle), and the corners where those curves end or branch.
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <cstdint>
#include <vector>

namespace delone {

struct FeatureEdges {
  std::vector<uint64_t> edges;   // sorted edge keys (see edge_key)
  std::vector<uint32_t> corners; // sorted vertices with a number of feature edges other than 2
  size_t boundary_edges = 0, crease_edges = 0;
};

// feature_angle_degrees <= 0 or >= 180 keeps boundaries only. With keep_boundary false the
// boundary edges are left out (creases only).
FeatureEdges feature_edges(const SurfaceMesh& mesh, double feature_angle_degrees, bool keep_boundary);

} // namespace delone
