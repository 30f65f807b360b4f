// The neighbourhood size a point set's normals need, chosen from the data: the noise across
// the surface, the sample spacing and the curvature, measured on a subsample.
#pragma once

#include <delone_common/point_neighbors.hpp>

#include <cstddef>
#include <vector>

namespace delone {

struct NormalScaleOptions {
  size_t min_k = 6; // neighbours besides the point
  size_t max_k = 64;
  size_t probes = 16384; // points measured (evenly spread over the input's order)
};

struct NormalScale {
  size_t k = 0;               // the neighbours each fit uses, besides the point
  double wanted_k = 0;        // what the rule asked for before the bounds
  int averaging_passes = 0;   // where it asked for more than max_k: see below
  bool measured = false;      // false: too few points to measure; k is min_k (or all)
  double noise = 0;           // standard deviation of the points across the surface (length)
  double spacing = 0;         // distance between samples on the surface (length)
  double noise_ratio = 0;     // noise / spacing
  double curvature_ratio = 0; // growth of the out-of-plane spread from 32 to 64 points, per noise variance
  size_t probes = 0;
};

// Noise and curvature from the out-of-plane variance lambda0(k) of the k nearest: on a
// surface with noise of variance s^2 it grows as s^2 + c k^2 (curvature moves the points off
// the plane by kappa r^2, r^2 proportional to k), so lambda0(32) and lambda0(64) give both
// (medians over the probes; lambda0(16) and lambda0(32) too, the lower noise of the two
// pairs taken under half a spacing of noise, where 64 points may span a bend). The spacing h follows from the
// in-plane variances, lambda1 + lambda2 = k h^2 / (2 pi) for a disk of k samples. The error of a PCA normal
// falls with k as the noise averages out (about (s / h) / k) and grows with k as the patch bends, so the best
// k grows with s / h and falls with the curvature; the rule's constants were fitted to the best fixed k on
// armadillo, elephant, bull, hand, dino, knot and an ellipsoid at 0.1% and 0.5% noise (bench/README.md,
// "Adaptive neighbourhoods"). Where the noise alone asks for more than max_k (dense noisy scans, where a
// larger query costs more than the budget), the normals are averaged over the neighbourhood afterwards
// instead, which widens it without a larger query: one pass, and one more for each doubling of the noise's k
// / max_k.
NormalScale choose_normal_scale(const PointIndex& index, const std::vector<double>& xyz,
                                const NormalScaleOptions& options = {});

} // namespace delone
