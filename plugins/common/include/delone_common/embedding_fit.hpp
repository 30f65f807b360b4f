// Fitting an SEG embedding of the unit square to a distance graph, after Kapl, Aurenhammer and
// Juettler (paper 002, section 4): x(u, v) = (c1 u, c2 v, x3(u, v), ..., xm(u, v)) with the first
// two coordinates linear (so x is injective whatever the others do, section 4.3) and the others
// tensor-product cubic B-splines, fitted to the graph's lengths L_ab by least squares on
// |x(q_a) - x(q_b)| - L_ab with Gauss-Newton, each step regularised by w |c - c0|^2 (Tikhonov),
// from several random starts in [-0.1, 0.1], the best kept.
#pragma once

#include <array>
#include <cstdint>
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
// `worst`, the largest ratio L_ab / shortest path.
std::vector<size_t> polygon_inequality_violations(const DistanceGraph& graph, double* worst = nullptr);

struct EmbeddingFitOptions {
  size_t dimension = 4;    // m >= 3
  size_t control = 6;      // control points per direction of each spline coordinate (>= 4)
  double c1 = 1, c2 = 1;   // the linear coordinates' factors
  double tikhonov = 1e-3;  // w
  size_t iterations = 100; // Gauss-Newton steps at most, per start
  size_t starts = 5;       // random starts
  uint64_t seed = 1;
  double tolerance = 1e-10; // |c - c0| below this ends a start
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

} // namespace delone
