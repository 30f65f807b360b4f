// A bounded convex polytope cut by half-spaces one at a time, as a Voronoi or power cell is
// built from its site's neighbours. Kept as the triangulation dual to its boundary: a vertex
// is the triangle of the three planes that meet there (Ray, Sokolov, Lefebvre and Levy,
// "Meshless Voronoi on the GPU", 2018), so a cut replaces the triangles of the vertices it
// removes by a fan around the new plane.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace delone {

class ConvexCell {
public:
  // The axis-aligned cube of half-side `half` about `centre`.
  void reset_to_box(const Eigen::Vector3d& centre, double half);
  // Cuts to the icosahedron of the 20 planes at distance `radius` from `centre` whose normals
  // point to the vertices of a regular dodecahedron (the ball as CGAL's Voronoi covariance
  // measure discretises it). Its vertices meet five planes each: cut a cell to it last, once
  // the neighbours' planes have cut most of them away.
  void clip_to_icosahedron(const Eigen::Vector3d& centre, double radius);

  // Keeps the side normal . x <= offset. Returns false when the cut changed nothing.
  bool clip(const Eigen::Vector3d& normal, double offset);

  bool empty() const { return empty_ || failed_; }
  // A cut so close to a vertex that rounding broke the boundary's topology: the cell is
  // no longer a valid polytope and reports itself empty.
  bool failed() const { return failed_; }
  // The largest distance from `p` to a vertex (0 if empty).
  double radius_about(const Eigen::Vector3d& p) const;
  // The integral of (x - p)(x - p)^T over the cell, and its volume.
  Eigen::Matrix3d covariance_about(const Eigen::Vector3d& p, double* volume = nullptr) const;
  size_t vertex_count() const { return triangles_.size(); }

private:
  struct Vertex {
    std::array<uint16_t, 3> planes; // counter-clockwise seen from outside
    std::array<uint16_t, 3> next;   // the corner across edge (planes[e], planes[e + 1])
    std::array<uint8_t, 3> twin;    // that corner's edge back
    Eigen::Vector3d x;
  };
  struct Boundary {
    uint16_t a, b, kept; // a boundary edge (a, b) and the kept corner across it
    uint8_t kept_edge;   // that corner's edge (b, a)
    uint16_t removed;    // the removed corner on the edge
    Eigen::Vector3d x;   // where the cut crosses the edge
  };
  Eigen::Vector3d corner(const std::array<uint16_t, 3>& t) const;
  static int slot_of(const Vertex& v, uint16_t a, uint16_t b);
  bool trace_boundary(size_t count);
  void compact(size_t unused);

  std::vector<Eigen::Vector4d> planes_; // normal, offset
  std::vector<Vertex> triangles_;
  // Scratch, kept between cuts and cells to avoid allocating.
  std::vector<uint8_t> removed_;
  std::vector<uint16_t> removed_list_;
  std::vector<Boundary> boundary_;
  std::vector<uint16_t> slots_;
  mutable std::vector<int32_t> first_;
  std::vector<uint32_t> plane_mark_;
  uint32_t generation_ = 0;
  double scale_ = 0; // the size rounding is relative to
  bool empty_ = true;
  bool failed_ = false;
};

} // namespace delone
