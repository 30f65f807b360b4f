// Riemannian metrics on a surface as per-vertex tensors, after Clarkson, "Building
// triangulations using epsilon-nets" (paper 001): section 3 for the root-curvature metric
// D_II (|H| + delta I) and the isophotic metric D_I+III (I + s^2 H^2), section 7 for the
// graded metric scaled by a 1-Lipschitz local feature size F.
#pragma once

#include <delone_common/curvature.hpp>

#include <array>
#include <string>
#include <vector>

namespace delone {

enum class MetricKind { Euclidean, Curvature, Isophotic, Graded };
MetricKind parse_metric_kind(const std::string& name); // throws std::invalid_argument

// A symmetric 3x3 tensor, packed xx, xy, xz, yy, yz, zz, acting on edge vectors in space.
using MetricTensor = std::array<double, 6>;

struct MetricOptions {
  MetricKind kind = MetricKind::Euclidean;
  double delta = 0;           // curvature: the convexification delta (1 / length)
  double isophotic_scale = 0; // isophotic: s (a length)
  // Largest ratio of the tangent eigenvalues' square roots (the stretch of a unit disk); the
  // smaller eigenvalue is raised to respect it, which bounds the output's angles.
  double max_anisotropy = 2;
};

// The tensor at a point with shape operator `c`: in the tangent plane the chosen form, along
// the normal the tangent plane's larger eigenvalue (edges of a fine mesh are nearly tangent;
// this keeps the tensor definite and never shortens them). Graded: I / F^2 with `feature_size` F.
MetricTensor metric_tensor(const CurvatureFrame& c, const MetricOptions& options, double feature_size = 1);

// Length of edge e under the average of the tensors at its ends: sqrt(e^T ((Ma + Mb) / 2) e).
double metric_length(const MetricTensor& a, const MetricTensor& b, const Vec3& e);

// sqrt(det) of the tensor restricted to the tangent plane of `normal`: the area element.
double metric_area_density(const MetricTensor& m, const Vec3& normal);

// The metric area (integral of sqrt det of the tangent tensor) of a mesh.
double metric_area(const SurfaceMesh& mesh, const std::vector<MetricTensor>& metric);

// A 1-Lipschitz local feature size estimate: F0 = 1 / max(|k1|, |k2|) (clamped to
// [min_size, max_size]), then F(x) = min_y F0(y) + |x - y| along the mesh's edges, the largest
// 1-Lipschitz function below F0 (computed by Dijkstra over the edge graph).
std::vector<double> lipschitz_feature_size(const SurfaceMesh& mesh, const std::vector<CurvatureFrame>& frames,
                                           double min_size, double max_size);

} // namespace delone
