// Combinatorial topology of a triangle soup: manifoldness, boundary loops, components,
// Euler characteristic and genus.
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace delone {

struct Topology {
  size_t vertices = 0;          // referenced by a triangle
  size_t isolated_vertices = 0; // referenced by none
  size_t edges = 0;
  size_t faces = 0;
  size_t boundary_edges = 0;        // edges with one triangle
  size_t non_manifold_edges = 0;    // edges with three or more triangles
  size_t non_manifold_vertices = 0; // whose triangle fan is not a single disk or half-disk
  size_t degenerate_faces = 0;      // a repeated vertex index
  size_t boundary_loops = 0;
  size_t components = 0;  // connected through shared edges
  bool orientable = true; // consistent orientation exists (manifold part)
  bool consistently_oriented = true;
  long euler = 0;  // V - E + F
  long genus = -1; // sum over components, -1 when not a manifold surface
  bool manifold() const {
    return non_manifold_edges == 0 && non_manifold_vertices == 0 && degenerate_faces == 0;
  }
  bool closed() const { return boundary_edges == 0; }
};

Topology compute_topology(const SurfaceMesh& mesh);

// Edges used by exactly one triangle (0 for a closed mesh); cheaper than compute_topology.
size_t boundary_edge_count(const SurfaceMesh& mesh);

// The connected component (through shared edges) of each triangle, numbered from 0.
std::vector<uint32_t> face_components(const SurfaceMesh& mesh);

} // namespace delone
