// The fine sampling of a surface on which metric distances are measured: the input refined
// (or a subdivision cage's limit surface sampled) until its edges are short in the metric,
// with per-vertex metric tensors, the kept curves (boundaries, creases) and the corners. Shared
// by the epsilon-net remesher and the Voronoi diagrams.
#pragma once

#include <delone_common/limit_surface.hpp>
#include <delone_common/metric_refinement.hpp>
#include <delone_common/surface_mesh.hpp>
#include <delone_common/surface_metric.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace delone {

struct FineSurfaceOptions {
  MetricKind metric = MetricKind::Curvature;
  size_t vertices = 5000;        // sites the sampling is made for, when epsilon is 0
  double epsilon = 0;            // target covering radius in metric units (0: use vertices)
  double delta = 1;              // curvature: delta = this / bounding-box diagonal
  double isophotic_scale = 0.02; // isophotic: s = this * diagonal
  double max_anisotropy = 0;     // 0: 2 (the operations choose 6 for their anisotropic metrics)
  double feature_size_min = 0.002, feature_size_max = 0.1; // graded: F clamped, times diagonal
  double resolution = 0; // fine edges at most epsilon / resolution in the metric (0: automatic)
  size_t max_samples = 4000000;
  bool preserve_boundary = true;
  double feature_angle = 75; // degrees; 0 keeps no crease
  size_t curvature_neighbors = 24;
  // When given (one per input vertex): the metric itself, instead of one made from curvature
  // (an SEG embedding's pullback).
  std::vector<MetricTensor> vertex_metric;
  // Keep the coarse stage of the refinement (edges at most epsilon), on which a greedy net's
  // first sites are found cheaply (FineSurface::coarse).
  bool keep_coarse = false;
};

// The refinement's coarse stage: a mesh of a subset of the fine vertices.
struct CoarseSurface {
  SurfaceMesh mesh;
  std::vector<MetricTensor> metric;
  std::vector<uint32_t> fine_vertex; // per coarse vertex, its index in the fine mesh
};

// The fine sampling: a refinement of the input (or of a limit surface) with its metric.
struct FineSurface {
  SurfaceMesh mesh;
  std::vector<MetricTensor> metric;
  std::vector<uint64_t> constrained; // boundary and crease edges kept
  std::vector<uint32_t> corners;
  size_t input_vertices = 0; // before refinement: the input's, or the limit sampling's
  double resolution = 3;     // the one used
  MetricRefinement refinement;
  CoarseSurface coarse; // with keep_coarse, where the coarse stage is much coarser than the fine
};

using StageFn = std::function<void(const char* stage, double fraction)>; // may throw to cancel

// The fine surface of a triangle mesh: jet-fitted curvature, the metric, red-green refinement.
FineSurface mesh_fine_surface(const SurfaceMesh& input, const FineSurfaceOptions& options,
                              const StageFn& stage, double* estimated_epsilon);

// The fine surface of a subdivision cage: its limit surface sampled with exact curvature.
FineSurface limit_fine_surface(const SurfaceMesh& cage, SubdivisionScheme scheme,
                               const FineSurfaceOptions& options, const StageFn& stage,
                               double* estimated_epsilon);

// The covering radius of a greedy net of n sites on a surface of metric area mu: about
// sqrt(mu / n) (paper 001 Lemma 3.1).
double net_epsilon(double mu, size_t n);

} // namespace delone
