// Unoriented normals of a point set from its k-nearest-neighbour graph: PCA, osculating jets,
// Voronoi poles, and a robust iteratively reweighted PCA. Each returns 3 doubles per point,
// unit length, or zero where the neighbourhood is degenerate (collinear or repeated points).
#pragma once

#include <delone_common/point_neighbors.hpp>

#include <vector>

namespace delone {

// The neighbourhoods the estimators fit: each point and its k nearest others (k + 1 points,
// as CGAL's pca/jet/vcm_estimate_normals count k), at most the whole set.
NeighborGraph normal_neighbourhoods(const PointIndex& index, const std::vector<double>& xyz, size_t k,
                                    const ProgressFn& progress = {});

// The normal of the least-squares plane of each neighbourhood: the eigenvector of the
// smallest eigenvalue of the covariance (Hoppe et al. 1992).
std::vector<double> pca_normals(const std::vector<double>& xyz, const NeighborGraph& graph,
                                const ProgressFn& progress = {});

// Fits z = J(u, v), a bivariate polynomial of `degree` (1 to 4), in the PCA frame of each
// neighbourhood with the point at the origin, and returns the normal of that jet at the
// point (Cazals and Pouget, "Estimating differential quantities using polynomial fitting of
// osculating jets", 2003; as CGAL's jet_estimate_normals).
std::vector<double> jet_normals(const std::vector<double>& xyz, const NeighborGraph& graph, int degree,
                                const ProgressFn& progress = {});

// The direction from each point to its pole, the vertex of its Voronoi cell farthest from it
// (Amenta and Bern; paper 000, Exercise 7.5). Points on the convex hull have unbounded cells:
// their direction is the mean outward normal of their convex-hull facets.
std::vector<double> pole_normals(const std::vector<double>& xyz, const ProgressFn& progress = {});

// PCA reweighted `iterations` times: a neighbour's weight falls with its distance to the
// current plane (Gaussian of scale 1.5 x the median residual) and with its distance to a
// measure (paper 000 chapter 11: the root mean squared distance to its k nearest neighbours,
// which is large for outliers), so outliers and points across thin features stop pulling the
// plane.
std::vector<double> robust_normals(const std::vector<double>& xyz, const NeighborGraph& graph, int iterations,
                                   const ProgressFn& progress = {});

// Each normal replaced by the mean of its neighbourhood's (the graph's rows, the point
// included), each turned to agree with it first (unoriented), `passes` times: a wider
// support for the noise without a larger query (the normals' own neighbourhoods overlap
// the point's, so one pass reaches about twice the radius).
void average_normals(std::vector<double>& normals, const NeighborGraph& graph, int passes,
                     const ProgressFn& progress = {});

// Distance to the empirical measure with mass m0 = k / n at each point: the root mean squared
// distance to its k nearest neighbours (paper 000, section 11.2).
std::vector<double> distance_to_measure(const NeighborGraph& graph);

} // namespace delone
