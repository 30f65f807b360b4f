// Per-vertex normals of a triangle mesh from its faces, optionally split at creases.
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <vector>

namespace delone {

enum class NormalWeighting { Angle, Area, Uniform };

// Unit normal of every triangle by its winding; (0, 0, 0) for a degenerate one.
std::vector<Vec3> face_normals(const SurfaceMesh& mesh);

struct VertexNormals {
  SurfaceMesh mesh;             // the input, with crease vertices duplicated when splitting
  std::vector<double> normals;  // 3 per vertex of `mesh`
  std::vector<uint32_t> source; // for each vertex of `mesh`, the input vertex it came from
  size_t split_vertices = 0;    // input vertices duplicated at creases
};

// Face normals (by the triangles' winding) averaged at each vertex with the chosen weights
// (angle weighting: Thuermer and Wuethrich 1998). With feature_angle_degrees > 0, the faces
// around a vertex are grouped into fans whose adjacent faces differ by less than that angle,
// and each fan gets its own copy of the vertex and its own normal.
VertexNormals vertex_normals(const SurfaceMesh& mesh, NormalWeighting weighting,
                             double feature_angle_degrees);

// The same without splitting (one normal per vertex, 3 per vertex; zero where no face has
// area), computed in parallel without copying the mesh: for large inputs.
std::vector<double> unsplit_vertex_normals(const SurfaceMesh& mesh, NormalWeighting weighting);

} // namespace delone
