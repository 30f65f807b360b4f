// Per-triangle shape measures: angles, aspect ratio, area, and the enclosed volume.
#pragma once

#include <delone_common/surface_mesh.hpp>
#include <delone_geometry/triangle_measures.hpp>

#include <array>

namespace delone {

// Longest edge over the height onto it, scaled so an equilateral triangle scores 1;
// infinite for a degenerate triangle.
double triangle_aspect_ratio(const Vec3& a, const Vec3& b, const Vec3& c);

struct QualitySummary {
  double min_angle = 0, max_angle = 0, mean_min_angle = 0;
  std::array<size_t, 18> angle_histogram{}; // minimum angle of each triangle, 10-degree bins
  double min_aspect = 0, max_aspect = 0, mean_aspect = 0;
  double area = 0;
  double signed_volume = 0; // by the divergence theorem; meaningful for closed oriented meshes
  size_t degenerate = 0;    // zero area
};

QualitySummary summarize_quality(const SurfaceMesh& mesh);

} // namespace delone
