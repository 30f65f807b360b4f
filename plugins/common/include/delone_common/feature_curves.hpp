// Feature edges (feature_edges.hpp) chained into curves: polylines of input vertices running
// from corner to corner, or closed loops without a corner. What surface meshing protects.
#pragma once

#include <delone_common/feature_edges.hpp>
#include <delone_common/surface_mesh.hpp>

#include <vector>

namespace delone {

struct FeatureCurve {
  std::vector<Vec3> points; // in order; a closed curve repeats its first point at the end
  bool closed = false;
  bool boundary = false;          // a boundary of an open surface: its segments are the output's boundary
  std::vector<double> cumulative; // arc length at each point
  double length() const;
  Vec3 at(double s) const; // the point at arc length s, clamped to [0, length()]
  // Arc lengths of samples at most `spacing` apart, closer where the curve bends: halved until
  // no point of the polyline between two samples is farther than `deviation` from their chord.
  // From 0 to length() (a closed curve's length() is its 0, left out).
  std::vector<double> samples(double spacing, double deviation) const;
};

std::vector<FeatureCurve> feature_curves(const SurfaceMesh& mesh, const FeatureEdges& features);
// A curve through the points (closed when the last one is the first).
FeatureCurve feature_curve(std::vector<Vec3> points);

} // namespace delone
