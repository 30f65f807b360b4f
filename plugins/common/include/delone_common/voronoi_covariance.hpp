// Normals from the Voronoi covariance measure (Merigot, Ovsjanikov and Guibas, "Voronoi-based
// curvature and feature estimation from point clouds", 2011): the covariance of each point's
// Voronoi cell within the offset radius, summed over the points within the convolution
// radius; the normal is its principal axis. With `dtm_neighbours` > 0 the distance to the
// point set is replaced by the distance to the empirical measure (paper 000 chapter 11; the
// generalised VCM of Cuel, Lachaud, Merigot and Thibert, 2015): the cells are the power cells
// of the barycentres of each point's nearest neighbours, weighted by their spread, which
// outliers do not pull.
#pragma once

#include <delone_common/point_neighbors.hpp>

#include <vector>

namespace delone {

struct VcmOptions {
  double offset_radius = 0;         // R, the ball each cell is cut to
  double convolution_radius = 0;    // r; 0 keeps each point's own cell
  size_t dtm_neighbours = 0;        // 0: the distance to the points; else the mass of the measure
  bool in_average_spacings = false; // the radii are multiples of average_spacing(xyz, index, 6)
};

struct VcmNormals {
  std::vector<double> normals;                      // 3 per point, unit, zero where no cell was measured
  double average_spacing = 0;                       // when the radii were given in it
  double offset_radius = 0, convolution_radius = 0; // as lengths
  size_t failed_cells = 0;                          // cells a cut broke by rounding (left out of the sums)
  size_t hidden_sites = 0;                          // power sites with no cell or an empty ball (dtm only)
};

VcmNormals vcm_normals(const std::vector<double>& xyz, const VcmOptions& options,
                       const ProgressFn& progress = {});

// The mean over points of the mean distance to the point itself and its k nearest others
// (as CGAL's compute_average_spacing; equal points are not counted as neighbours), the unit
// the VCM radii are given in.
double average_spacing(const std::vector<double>& xyz, const PointIndex& index, size_t k);

} // namespace delone
