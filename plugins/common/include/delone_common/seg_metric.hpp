// Scaled embedding-generated (SEG) metrics, after Kapl, Aurenhammer and Juettler, "Using scaled
// embedded distances to generate metrics for R^2" (paper 002, section 3): D(p, q) =
// d(|x(p) - x(q)|) for an injective embedding x of the surface (or of a planar domain) into R^m
// and a scaling d with d(0) = 0, d' >= 0 and d(r) / r non-increasing (Theorem 1: D is then a
// metric). Nearest sites under D are nearest sites of the lifted points in R^m, since d does not
// decrease: the SEG Voronoi diagram is the Euclidean one of the lifted sites, cut by the
// embedded surface (section 5).
#pragma once

#include <delone_common/surface_mesh.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace delone {

struct SegScaling {
  enum class Kind { Linear, Log, Table };
  Kind kind = Kind::Linear;
  double a = 1, b = 1; // d(r) = a r, or d(r) = a ln(b r + 1)
  // A scaling given another way: samples (r, d(r)) with increasing r, linear between them and
  // constant after the last (so d stays non-decreasing and d(r) / r non-increasing there).
  std::vector<std::pair<double, double>> table;

  double operator()(double r) const;
};

// Theorem 1's conditions, on the parameters (a, b > 0) or on a table's samples (where they
// hold at the samples of a piecewise-linear d they hold between them: d(r) / r is monotone on
// each piece). Throws std::invalid_argument naming the condition that fails and where.
void check_scaling(const SegScaling& scaling);

// Points of R^m, m per vertex: the embedding x sampled at a mesh's vertices.
struct Embedding {
  size_t dimension = 3;
  std::vector<double> coordinates; // dimension per vertex
  size_t size() const { return dimension ? coordinates.size() / dimension : 0; }
  const double* point(size_t i) const { return coordinates.data() + i * dimension; }
  double distance(size_t i, size_t j) const; // Euclidean, in R^m
};

// One attribute channel of an embedding x(p) = (p, w1 f1(p), w2 f2(p), ...).
struct EmbeddingChannel {
  std::string name;          // for messages
  std::vector<float> values; // components per vertex
  uint32_t components = 1;
  double weight = 1;
};

// x(p) = (s p, w1 f1(p), ...): positions scaled by `position_scale` then each channel times
// its weight (paper 002's embeddings into R^m with m = 3 + the channels' components).
Embedding attribute_embedding(const SurfaceMesh& mesh, double position_scale,
                              const std::vector<EmbeddingChannel>& channels);

// The sites lifted into R^m, for nearest-site queries at any point of R^m (a kd-tree).
class LiftedSites {
public:
  LiftedSites(const Embedding& embedding, const std::vector<uint32_t>& sites); // both kept by reference
  ~LiftedSites();
  LiftedSites(const LiftedSites&) = delete;
  LiftedSites& operator=(const LiftedSites&) = delete;
  // The index in `sites` of the nearest lifted site to x (m coordinates), and |x - x(site)|.
  std::pair<uint32_t, double> nearest(const double* x) const;
  // The nearest and the second nearest: (site, distance, second site, second distance).
  void two_nearest(const double* x, uint32_t& first, double& d1, uint32_t& second, double& d2) const;

private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

// The Riemannian metric the embedding induces on the mesh (its pullback: |dx(t)|^2 for a
// tangent vector t), per vertex as an ambient tensor: each triangle's, from the embedding's
// differences along its edges, averaged over a vertex's triangles by area, times the square of
// the scaling's slope at 0 (d(r) = d'(0) r near 0). Along the normal it takes the tangent's
// larger eigenvalue and the tangent's smaller one is raised to respect `max_anisotropy` (>= 1),
// as metric_tensor does. Small SEG distances are this metric's arc lengths: geodesics of the
// embedded surface agree with straight lines in R^m to second order within its reach.
std::vector<std::array<double, 6>> pullback_tensors(const SurfaceMesh& mesh, const Embedding& embedding,
                                                    const SegScaling& scaling, double max_anisotropy);

// For each point of `embedding`, the index in `sites` (points of the embedding) of its nearest
// site in R^m: the SEG Voronoi cell it lies in. Also its distance |x(p) - x(site)| when asked.
std::vector<uint32_t> nearest_sites(const Embedding& embedding, const std::vector<uint32_t>& sites,
                                    std::vector<double>* distances = nullptr);

} // namespace delone
