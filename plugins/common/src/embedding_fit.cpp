#include <delone_common/embedding_fit.hpp>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <sstream>
#include <stdexcept>

namespace delone {
namespace {

// The n cubic B-splines on clamped uniform knots over [0, 1] at t: the 4 that do not vanish,
// from index `first`.
struct Basis {
  size_t first = 0;
  std::array<double, 4> value{};
};

Basis cubic_basis(size_t n, double t) {
  const int p = 3;
  const size_t spans = n - p; // interior knot intervals
  std::vector<double> knot(n + p + 1);
  for (size_t i = 0; i < knot.size(); ++i) {
    const double s = double(int(i) - p) / double(spans);
    knot[i] = std::clamp(s, 0.0, 1.0);
  }
  t = std::clamp(t, 0.0, 1.0);
  size_t span = std::min<size_t>(size_t(t * double(spans)), spans - 1) + p; // knot[span] <= t < knot[span+1]
  // Cox-de Boor, the triangular scheme (The NURBS Book, A2.2).
  std::array<double, 4> N{1, 0, 0, 0};
  std::array<double, 4> left{}, right{};
  for (int j = 1; j <= p; ++j) {
    left[size_t(j)] = t - knot[span + 1 - size_t(j)];
    right[size_t(j)] = knot[span + size_t(j)] - t;
    double saved = 0;
    for (int r = 0; r < j; ++r) {
      const double denom = right[size_t(r + 1)] + left[size_t(j - r)];
      const double temp = denom > 0 ? N[size_t(r)] / denom : 0;
      N[size_t(r)] = saved + right[size_t(r + 1)] * temp;
      saved = left[size_t(j - r)] * temp;
    }
    N[size_t(j)] = saved;
  }
  return {span - p, N};
}

// A point's spline weights: the 16 control points (j, k) with B_j(u) B_k(v) != 0.
struct PointWeights {
  std::array<uint32_t, 16> index{};
  std::array<double, 16> weight{};
};

PointWeights point_weights(size_t n, double u, double v) {
  const Basis bu = cubic_basis(n, u), bv = cubic_basis(n, v);
  PointWeights w;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      w.index[size_t(4 * a + b)] = uint32_t((bu.first + size_t(a)) * n + bv.first + size_t(b));
      w.weight[size_t(4 * a + b)] = bu.value[size_t(a)] * bv.value[size_t(b)];
    }
  return w;
}

} // namespace

void check_graph(const DistanceGraph& g) {
  auto fail = [](const std::string& s) { throw std::invalid_argument("the distance graph " + s); };
  if (g.points.size() < 2) fail("needs at least two points");
  if (g.edges.empty()) fail("has no edges");
  for (size_t i = 0; i < g.points.size(); ++i)
    for (double c : g.points[i])
      if (!(c >= 0 && c <= 1)) {
        std::ostringstream o;
        o << "has point " << i << " at (" << g.points[i][0] << ", " << g.points[i][1]
          << "), outside [0, 1]^2";
        fail(o.str());
      }
  for (size_t e = 0; e < g.edges.size(); ++e) {
    const auto& x = g.edges[e];
    if (x.a >= g.points.size() || x.b >= g.points.size())
      fail("has edge " + std::to_string(e) + " to a missing point (" + std::to_string(std::max(x.a, x.b)) +
           " of " + std::to_string(g.points.size()) + ")");
    if (x.a == x.b)
      fail("has edge " + std::to_string(e) + " from point " + std::to_string(x.a) + " to itself");
    if (!(x.length > 0) || !std::isfinite(x.length))
      fail("has edge " + std::to_string(e) + " of length " + std::to_string(x.length) +
           " (lengths must be > 0)");
  }
}

std::vector<size_t> polygon_inequality_violations(size_t n, const std::vector<DistanceGraph::Edge>& edges,
                                                  double* worst) {
  std::vector<std::vector<std::pair<uint32_t, double>>> adj(n);
  for (const auto& e : edges) {
    adj[e.a].push_back({e.b, e.length});
    adj[e.b].push_back({e.a, e.length});
  }
  std::vector<size_t> bad;
  double ratio = 1;
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> touched;
  using Item = std::pair<double, uint32_t>;
  for (size_t i = 0; i < edges.size(); ++i) {
    const auto& e = edges[i];
    // Dijkstra from a, no farther than L_ab: b reached sooner breaks the inequality.
    const double bound = e.length * (1 - 1e-9);
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    d[e.a] = 0;
    touched.push_back(e.a);
    q.push({0, e.a});
    double shortest = std::numeric_limits<double>::infinity();
    while (!q.empty()) {
      const auto [du, u] = q.top();
      q.pop();
      if (du > d[u]) continue;
      if (u == e.b) {
        shortest = du;
        break;
      }
      for (const auto& [v, w] : adj[u]) {
        const double dv = du + w;
        if (dv < d[v] && dv < bound) {
          if (d[v] == std::numeric_limits<double>::infinity()) touched.push_back(v);
          d[v] = dv;
          q.push({dv, v});
        }
      }
    }
    for (uint32_t v : touched)
      d[v] = std::numeric_limits<double>::infinity();
    touched.clear();
    if (shortest < bound) {
      bad.push_back(i);
      ratio = std::max(ratio, e.length / shortest);
    }
  }
  if (worst) *worst = ratio;
  return bad;
}

std::vector<double> EmbeddingFit::evaluate(double u, double v) const {
  std::vector<double> x(dimension, 0);
  x[0] = c1 * u;
  x[1] = c2 * v;
  const PointWeights w = point_weights(control, u, v);
  const size_t block = control * control;
  for (size_t i = 2; i < dimension; ++i)
    for (size_t q = 0; q < 16; ++q)
      x[i] += coefficients[(i - 2) * block + w.index[q]] * w.weight[q];
  return x;
}

namespace {

// Gauss-Newton with the Tikhonov term: (J^T J + w I) step = -J^T r, from w = w_min. A step
// that does not lower the sum of squares is retried with a larger w (Levenberg's safeguard).
// evaluate(x, &jtj, &jtr) returns the sum of squares and the normal equations at x;
// solve(jtj, w, jtr, step) solves for the step (false: retry with a larger w). after(it) is
// called after each iteration. Returns the iterations made.
template <class Vector, class Normal, class Evaluate, class Solve, class After>
size_t damped_gauss_newton(Vector& x, double w_min, size_t iterations, double tolerance,
                           const Evaluate& evaluate, const Solve& solve, const After& after) {
  Normal jtj;
  Vector jtr;
  double f = evaluate(x, &jtj, &jtr);
  double w = w_min;
  size_t it = 0;
  for (; it < iterations; ++it) {
    bool moved = false;
    Vector step;
    for (int tries = 0; tries < 12 && !moved; ++tries) {
      if (!solve(jtj, w, jtr, step)) {
        w *= 10;
        continue;
      }
      const Vector next = x + step;
      Normal njtj;
      Vector njtr;
      const double nf = evaluate(next, &njtj, &njtr);
      if (nf <= f) {
        x = next, f = nf;
        std::swap(jtj, njtj), jtr.swap(njtr);
        w = std::max(w_min, w / 3);
        moved = true;
      } else {
        w *= 10;
      }
    }
    after(it);
    if (!moved || step.norm() < tolerance * (1 + x.norm())) break;
  }
  return it;
}

// The spline fit's residuals |x(a) - x(b)| - L_ab: their sum of squares, and when asked the
// Jacobian's normal equations and the sum of their magnitudes.
double spline_residuals(const DistanceGraph& g, const EmbeddingFitOptions& o,
                        const std::vector<PointWeights>& weights, const Eigen::VectorXd& c,
                        Eigen::MatrixXd* jtj, Eigen::VectorXd* jtr, double* abs_error) {
  const size_t block = o.control * o.control, extra = o.dimension - 2, unknowns = extra * block;
  double sum = 0, abs_sum = 0;
  if (jtj) jtj->setZero(long(unknowns), long(unknowns)), jtr->setZero(long(unknowns));
  std::vector<std::pair<uint32_t, double>> row;
  for (const auto& e : g.edges) {
    const PointWeights &wa = weights[e.a], &wb = weights[e.b];
    std::vector<double> d(o.dimension, 0);
    d[0] = o.c1 * (g.points[e.a][0] - g.points[e.b][0]);
    d[1] = o.c2 * (g.points[e.a][1] - g.points[e.b][1]);
    for (size_t i = 0; i < extra; ++i) {
      double x = 0;
      for (size_t q = 0; q < 16; ++q)
        x +=
            c[long(i * block + wa.index[q])] * wa.weight[q] - c[long(i * block + wb.index[q])] * wb.weight[q];
      d[2 + i] = x;
    }
    double len = 0;
    for (double x : d)
      len += x * x;
    len = std::sqrt(len);
    const double r = len - e.length;
    sum += r * r;
    abs_sum += std::abs(r);
    if (!jtj || !(len > 0)) continue;
    row.clear();
    for (size_t i = 0; i < extra; ++i) {
      const double f = d[2 + i] / len;
      for (size_t q = 0; q < 16; ++q) {
        row.push_back({uint32_t(i * block + wa.index[q]), f * wa.weight[q]});
        row.push_back({uint32_t(i * block + wb.index[q]), -f * wb.weight[q]});
      }
    }
    for (const auto& [p, jp] : row) {
      (*jtr)[p] += jp * r;
      for (const auto& [q, jq] : row)
        (*jtj)(p, q) += jp * jq;
    }
  }
  if (abs_error) *abs_error = abs_sum;
  return sum;
}

} // namespace

EmbeddingFit fit_embedding(const DistanceGraph& g, const EmbeddingFitOptions& o) {
  check_graph(g);
  if (o.dimension < 3)
    throw std::invalid_argument("the embedding needs dimension m >= 3 (two linear coordinates)");
  if (o.control < 4)
    throw std::invalid_argument("a cubic B-spline needs at least 4 control points per direction");
  if (!(o.c1 > 0) || !(o.c2 > 0))
    throw std::invalid_argument("the linear coordinates' factors must be > 0 (else x is not injective)");
  const size_t n = o.control, unknowns = (o.dimension - 2) * n * n;
  std::vector<PointWeights> weights(g.points.size());
  for (size_t i = 0; i < g.points.size(); ++i)
    weights[i] = point_weights(n, g.points[i][0], g.points[i][1]);
  double total = 0;
  for (const auto& e : g.edges)
    total += e.length;
  auto evaluate = [&](const Eigen::VectorXd& c, Eigen::MatrixXd* jtj, Eigen::VectorXd* jtr) {
    return spline_residuals(g, o, weights, c, jtj, jtr, nullptr);
  };
  auto solve = [](const Eigen::MatrixXd& jtj, double w, const Eigen::VectorXd& jtr, Eigen::VectorXd& step) {
    Eigen::MatrixXd a = jtj;
    a.diagonal().array() += w;
    step = a.ldlt().solve(-jtr);
    return true;
  };

  EmbeddingFit best;
  best.dimension = o.dimension, best.control = n, best.c1 = o.c1, best.c2 = o.c2;
  best.relative_error = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> start(-0.1, 0.1);
  const size_t starts = std::max<size_t>(1, o.starts);
  for (size_t s = 0; s < starts; ++s) {
    Eigen::VectorXd c(static_cast<Eigen::Index>(unknowns));
    for (long i = 0; i < c.size(); ++i)
      c[i] = start(rng);
    const size_t it = damped_gauss_newton<Eigen::VectorXd, Eigen::MatrixXd>(
        c, o.tikhonov, o.iterations, o.tolerance, evaluate, solve, [&](size_t i) {
          if (o.progress) o.progress((double(s) + double(i + 1) / double(o.iterations)) / double(starts));
        });
    double abs_error = 0;
    spline_residuals(g, o, weights, c, nullptr, nullptr, &abs_error);
    const double rel = abs_error / total;
    best.start_errors.push_back(rel);
    if (rel < best.relative_error) {
      best.relative_error = rel;
      best.iterations = it;
      best.start = s;
      best.coefficients.assign(c.data(), c.data() + c.size());
    }
  }
  return best;
}

namespace {

void check_surface_fit(size_t n, const std::vector<DistanceGraph::Edge>& edges, const SurfaceFitOptions& o) {
  if (o.dimension < 4)
    throw std::invalid_argument("a surface embedding needs dimension m >= 4 (the position and a field)");
  if (!(o.position_scale >= 0)) throw std::invalid_argument("the position scale must be >= 0");
  if (edges.empty()) throw std::invalid_argument("the distance graph has no edges");
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto& x = edges[e];
    if (x.a >= n || x.b >= n)
      throw std::invalid_argument("the distance graph has edge " + std::to_string(e) +
                                  " to a missing vertex (" + std::to_string(std::max(x.a, x.b)) + " of " +
                                  std::to_string(n) + ")");
    if (x.a == x.b)
      throw std::invalid_argument("the distance graph has edge " + std::to_string(e) + " from vertex " +
                                  std::to_string(x.a) + " to itself");
    if (!(x.length > 0) || !std::isfinite(x.length))
      throw std::invalid_argument("the distance graph has edge " + std::to_string(e) + " of length " +
                                  std::to_string(x.length) + " (lengths must be > 0)");
  }
}

// The surface fit's residuals |(s p_a, y_a) - (s p_b, y_b)| - L_ab over the fields y (k per
// vertex): their sum of squares, and when asked the sparse normal equations and the sum of
// their magnitudes.
class FieldResiduals {
public:
  FieldResiduals(const std::vector<double>& positions, const std::vector<DistanceGraph::Edge>& edges,
                 size_t k, double position_scale)
      : edges_(edges), k_(k), unknowns_(positions.size() / 3 * k), p2_(edges.size()) {
    for (size_t i = 0; i < edges.size(); ++i) { // |s (p_a - p_b)|^2
      double s2 = 0;
      for (int c = 0; c < 3; ++c) {
        const double d = position_scale * (positions[3 * edges[i].a + c] - positions[3 * edges[i].b + c]);
        s2 += d * d;
      }
      p2_[i] = s2;
    }
  }

  double operator()(const Eigen::VectorXd& y, Eigen::SparseMatrix<double>* jtj, Eigen::VectorXd* jtr,
                    double* abs_error = nullptr) const {
    const size_t k = k_;
    double sum = 0, abs_sum = 0;
    std::vector<Eigen::Triplet<double>> t;
    if (jtj) {
      jtr->setZero(static_cast<Eigen::Index>(unknowns_));
      t.reserve(edges_.size() * 4 * k * k);
    }
    std::vector<double> g(k);
    for (size_t i = 0; i < edges_.size(); ++i) {
      const auto& e = edges_[i];
      double l2 = p2_[i];
      for (size_t c = 0; c < k; ++c) {
        g[c] = y[Eigen::Index(e.a * k + c)] - y[Eigen::Index(e.b * k + c)];
        l2 += g[c] * g[c];
      }
      const double len = std::sqrt(l2), r = len - e.length;
      sum += r * r, abs_sum += std::abs(r);
      if (!jtj || !(len > 0)) continue;
      for (size_t c = 0; c < k; ++c)
        g[c] /= len;
      for (size_t c = 0; c < k; ++c) {
        (*jtr)[Eigen::Index(e.a * k + c)] += g[c] * r;
        (*jtr)[Eigen::Index(e.b * k + c)] -= g[c] * r;
        for (size_t d = 0; d < k; ++d) {
          const double v = g[c] * g[d];
          t.emplace_back(int(e.a * k + c), int(e.a * k + d), v);
          t.emplace_back(int(e.b * k + c), int(e.b * k + d), v);
          t.emplace_back(int(e.a * k + c), int(e.b * k + d), -v);
          t.emplace_back(int(e.b * k + c), int(e.a * k + d), -v);
        }
      }
    }
    if (jtj) {
      jtj->resize(static_cast<Eigen::Index>(unknowns_), static_cast<Eigen::Index>(unknowns_));
      jtj->setFromTriplets(t.begin(), t.end());
    }
    if (abs_error) *abs_error = abs_sum;
    return sum;
  }

private:
  const std::vector<DistanceGraph::Edge>& edges_;
  const size_t k_, unknowns_;
  std::vector<double> p2_;
};

// Starts are smooth random fields (quadratics in the position, centred and scaled to the
// model's size) plus a little noise: a field only fits lengths up to its sign on each side of
// a fold, and noisy starts settle into folded local minima where smooth ones do not.
class SmoothStarts {
public:
  SmoothStarts(const std::vector<double>& positions, size_t k, double mean_length, uint64_t seed)
      : positions_(positions), k_(k), rng_(seed), noise_(-0.05 * mean_length, 0.05 * mean_length) {
    const size_t n = positions.size() / 3;
    for (size_t v = 0; v < n; ++v)
      for (int c = 0; c < 3; ++c)
        centre_[c] += positions[3 * v + c] / double(n);
    for (size_t v = 0; v < n; ++v) {
      double r2 = 0;
      for (int c = 0; c < 3; ++c)
        r2 += (positions[3 * v + c] - centre_[c]) * (positions[3 * v + c] - centre_[c]);
      radius_ = std::max(radius_, std::sqrt(r2));
    }
    if (!(radius_ > 0)) radius_ = 1;
  }

  Eigen::VectorXd next() {
    const size_t n = positions_.size() / 3;
    Eigen::VectorXd y(static_cast<Eigen::Index>(n * k_));
    for (size_t c = 0; c < k_; ++c) {
      double q[10];
      for (double& x : q)
        x = coefficient_(rng_);
      for (size_t v = 0; v < n; ++v) {
        const double a = (positions_[3 * v] - centre_[0]) / radius_,
                     b = (positions_[3 * v + 1] - centre_[1]) / radius_,
                     z = (positions_[3 * v + 2] - centre_[2]) / radius_;
        const double f = q[0] * a + q[1] * b + q[2] * z + q[3] * a * a + q[4] * b * b + q[5] * z * z +
                         q[6] * a * b + q[7] * b * z + q[8] * a * z + q[9];
        y[Eigen::Index(v * k_ + c)] = 0.3 * radius_ * f + noise_(rng_);
      }
    }
    return y;
  }

private:
  const std::vector<double>& positions_;
  const size_t k_;
  double centre_[3] = {0, 0, 0}, radius_ = 0;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> coefficient_{-1, 1}, noise_;
};

} // namespace

SurfaceEmbeddingFit fit_surface_embedding(const std::vector<double>& positions,
                                          const std::vector<DistanceGraph::Edge>& edges,
                                          const SurfaceFitOptions& o) {
  const size_t n = positions.size() / 3;
  check_surface_fit(n, edges, o);
  const size_t k = o.dimension - 3, unknowns = n * k;
  double total = 0;
  for (const auto& e : edges)
    total += e.length;
  const double mean = total / double(edges.size());
  const FieldResiduals residuals(positions, edges, k, o.position_scale);

  SurfaceEmbeddingFit best;
  best.dimension = o.dimension, best.position_scale = o.position_scale;
  best.relative_error = std::numeric_limits<double>::infinity();
  {
    double abs_zero = 0;
    residuals(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(unknowns)), nullptr, nullptr, &abs_zero);
    best.initial_error = abs_zero / total;
  }
  SmoothStarts starts(positions, k, mean, o.seed);
  const auto size = static_cast<Eigen::Index>(unknowns);
  Eigen::SparseMatrix<double> identity(size, size);
  identity.setIdentity();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  auto solve = [&](const Eigen::SparseMatrix<double>& jtj, double w, const Eigen::VectorXd& jtr,
                   Eigen::VectorXd& step) {
    const Eigen::SparseMatrix<double> a = jtj + w * identity;
    solver.compute(a);
    if (solver.info() != Eigen::Success) return false;
    step = solver.solve(-jtr);
    return true;
  };
  const size_t count = std::max<size_t>(1, o.starts);
  for (size_t s = 0; s < count; ++s) {
    Eigen::VectorXd y = starts.next();
    const size_t it = damped_gauss_newton<Eigen::VectorXd, Eigen::SparseMatrix<double>>(
        y, o.tikhonov * mean * mean, o.iterations, o.tolerance,
        [&](const Eigen::VectorXd& x, Eigen::SparseMatrix<double>* jtj, Eigen::VectorXd* jtr) {
          return residuals(x, jtj, jtr);
        },
        solve,
        [&](size_t i) {
          if (o.progress) o.progress((double(s) + double(i + 1) / double(o.iterations)) / double(count));
        });
    double abs_error = 0;
    residuals(y, nullptr, nullptr, &abs_error);
    const double rel = abs_error / total;
    best.start_errors.push_back(rel);
    if (rel < best.relative_error) {
      best.relative_error = rel, best.iterations = it, best.start = s;
      best.fields.assign(y.data(), y.data() + y.size());
    }
  }
  return best;
}

} // namespace delone
