// Consistent orientation of unoriented normals.
#pragma once

#include <delone_common/point_neighbors.hpp>

#include <vector>

namespace delone {

struct OrientationSummary {
  size_t components = 0; // connected components of the neighbour graph
  size_t unoriented = 0; // points left unoriented: no normal, or alone in their component
  size_t flipped = 0;
};

// Hoppe et al. 1992: propagate an orientation along a minimum spanning tree of the
// neighbour graph weighted by 1 - |n_i . n_j|, so it crosses smooth regions first. In each
// component the seed is the highest point that is not an outlier, oriented towards +z, or
// towards `viewpoint` when one is given; without a viewpoint, a component whose normals then
// mostly face its centroid is flipped whole (for a closed surface the sum of n . (p - c) over
// a uniform sample is about 3 x volume / density, positive when outward).
OrientationSummary orient_normals_mst(const std::vector<double>& xyz, const NeighborGraph& graph,
                                      std::vector<double>& normals, const double* viewpoint = nullptr,
                                      const ProgressFn& progress = {});
// The same, releasing the graph's distances once read (the largest part of the memory of
// huge point sets); the graph's rows stay.
OrientationSummary orient_normals_mst(const std::vector<double>& xyz, NeighborGraph&& graph,
                                      std::vector<double>& normals, const double* viewpoint = nullptr,
                                      const ProgressFn& progress = {});

// Every normal turned towards the viewpoint (scanner position).
OrientationSummary orient_towards(const std::vector<double>& xyz, std::vector<double>& normals,
                                  const double viewpoint[3]);

} // namespace delone
