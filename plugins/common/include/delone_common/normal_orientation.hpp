// Consistent orientation of unoriented normals.
#pragma once

#include <delone_common/point_neighbors.hpp>

#include <vector>

namespace delone {

struct OrientationSummary {
  size_t components = 0;  // connected components of the neighbour graph
  size_t unoriented = 0;  // points left unoriented: no normal, or alone in their component
  size_t flipped = 0;
};

// Hoppe et al. 1992: propagate an orientation along a minimum spanning tree of the
// neighbour graph weighted by 1 - |n_i . n_j|, so it crosses smooth regions first. In each
// component the seed is the point with the largest z, oriented towards +z (outward for a
// closed surface), or towards `viewpoint` when one is given.
OrientationSummary orient_normals_mst(const std::vector<double>& xyz, const NeighborGraph& graph,
                                      std::vector<double>& normals, const double* viewpoint = nullptr,
                                      const ProgressFn& progress = {});

// Every normal turned towards the viewpoint (scanner position).
OrientationSummary orient_towards(const std::vector<double>& xyz, std::vector<double>& normals,
                                  const double viewpoint[3]);

} // namespace delone
