// Refines a triangle mesh until every edge is short in a metric: the fine sampling on which
// metric distances are computed by Dijkstra.
#pragma once

#include <delone_common/edge_table.hpp>
#include <delone_common/point_neighbors.hpp>
#include <delone_common/surface_metric.hpp>

#include <cstdint>
#include <vector>

namespace delone {

struct MetricRefinement {
  size_t passes = 0;
  size_t added_vertices = 0;
  bool limited = false; // stopped at max_vertices with edges still too long
  double longest = 0;   // longest edge in the metric afterwards
};

// Splits edges longer than `max_length` in the metric at their midpoints (new vertices get the
// average tensor of the edge's ends) by conforming longest-edge bisection (Rivara): a triangle
// with a split edge also splits its longest one, so angles stay bounded away from zero.
// `constrained` (sorted edge keys: creases, boundaries) is kept up to date: both halves of a
// split constrained edge are constrained. The winding of every triangle is kept.
// With `coarse`: the triangles of the last stage (the input, or the mesh after a pass) with at
// most coarse_vertices vertices (empty if none is); the refinement only appends vertices, so
// its vertices are the first ones of the result.
MetricRefinement refine_to_metric(SurfaceMesh& mesh, std::vector<MetricTensor>& metric,
                                  std::vector<uint64_t>& constrained, double max_length, size_t max_vertices,
                                  const ProgressFn& progress = {}, std::vector<uint32_t>* coarse = nullptr,
                                  size_t coarse_vertices = 0);

} // namespace delone
