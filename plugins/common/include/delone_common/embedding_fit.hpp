// Fitting an SEG embedding of the unit square to a distance graph, after Kapl, Aurenhammer and
// Juettler (paper 002, section 4): x(u, v) = (c1 u, c2 v, x3(u, v), ..., xm(u, v)) with the first
// two coordinates linear (so x is injective whatever the others do, section 4.3) and the others
// tensor-product cubic B-splines, fitted to the graph's lengths L_ab by least squares on
// |x(q_a) - x(q_b)| - L_ab with Gauss-Newton, each step regularised by w |c - c0|^2 (Tikhonov),
// from several random starts in [-0.1, 0.1], the best kept.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace delone {

struct DistanceGraph {
  std::vector<std::array<double, 2>> points; // in [0, 1]^2
  struct Edge {
    uint32_t a, b;
    double length;
  };
  std::vector<Edge> edges;
};

// Throws std::invalid_argument naming what is wrong: a point outside the unit square, an edge to
// a missing point or from a point to itself, a length that is not positive and finite.
void check_graph(const DistanceGraph& graph);

// The generalised polygon inequality (section 4.1): L_ab at most the length of every path from a
// to b in the graph. Returns the edges that break it (by more than 1e-9 relative) and, in
// `worst`, the largest ratio L_ab / shortest path. Each edge's search stops at its own length,
// so graphs of a surface's edges are checked in time near linear.
std::vector<size_t> polygon_inequality_violations(size_t points,
                                                  const std::vector<DistanceGraph::Edge>& edges,
                                                  double* worst = nullptr);
inline std::vector<size_t> polygon_inequality_violations(const DistanceGraph& graph,
                                                         double* worst = nullptr) {
  return polygon_inequality_violations(graph.points.size(), graph.edges, worst);
}

struct EmbeddingFitOptions {
  size_t dimension = 4;    // m >= 3
  size_t control = 6;      // control points per direction of each spline coordinate (>= 4)
  double c1 = 1, c2 = 1;   // the linear coordinates' factors
  double tikhonov = 1e-3;  // w
  size_t iterations = 100; // Gauss-Newton steps at most, per start
  size_t starts = 5;       // random starts
  uint64_t seed = 1;
  double tolerance = 1e-10; // |c - c0| below this ends a start
  // Called after every Gauss-Newton step with the fraction of the fit done; may throw to stop.
  std::function<void(double)> progress;
};

struct EmbeddingFit {
  size_t dimension = 0, control = 0;
  double c1 = 1, c2 = 1;
  // Control points of coordinates 3..m: (m - 2) blocks of control x control, row-major in (j, k).
  std::vector<double> coefficients;
  double relative_error = 0; // sum |L - |x(a) - x(b)|| / sum L
  size_t iterations = 0;     // of the start kept
  size_t start = 0;          // which start was kept
  std::vector<double> start_errors;

  // x(u, v): `dimension` values.
  std::vector<double> evaluate(double u, double v) const;
};

// Throws std::invalid_argument for options out of range or a graph check_graph refuses.
EmbeddingFit fit_embedding(const DistanceGraph& graph, const EmbeddingFitOptions& options);

// On a surface (section 4's fit with the mesh's vertices as the points): x(p) = (s p, y(p)) with
// the first three coordinates the scaled position and the others m - 3 per-vertex fields (linear
// over each triangle), fitted to edges between vertices (the mesh's, or a helper graph's) with
// target lengths, by the same Gauss-Newton with Tikhonov steps (sparse normal equations).
struct SurfaceFitOptions {
  size_t dimension = 4;      // m >= 4
  double position_scale = 1; // s
  double tikhonov = 1e-3;    // w, relative to the squared mean target length
  size_t iterations = 50;
  size_t starts = 3; // fields start uniform in +-0.3 mean target length
  uint64_t seed = 1;
  double tolerance = 1e-10;
  std::function<void(double)> progress; // as EmbeddingFitOptions::progress
};

struct SurfaceEmbeddingFit {
  size_t dimension = 0;
  double position_scale = 1;
  std::vector<double> fields; // m - 3 per vertex
  double relative_error = 0;  // sum |L - |x(a) - x(b)|| / sum L
  double initial_error = 0;   // the same with the fields zero (the position alone)
  size_t iterations = 0, start = 0;
  std::vector<double> start_errors;
};

// `positions` 3 per vertex; edges between vertex indices. Throws std::invalid_argument naming a
// bad edge (a missing vertex, a loop, a length not positive) or an option out of range.
SurfaceEmbeddingFit fit_surface_embedding(const std::vector<double>& positions,
                                          const std::vector<DistanceGraph::Edge>& edges,
                                          const SurfaceFitOptions& options);

} // namespace delone
