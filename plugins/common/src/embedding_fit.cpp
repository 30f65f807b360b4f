#include <delone_common/embedding_fit.hpp>

#include <Eigen/Dense>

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

std::vector<size_t> polygon_inequality_violations(const DistanceGraph& g, double* worst) {
  const size_t n = g.points.size();
  std::vector<std::vector<std::pair<uint32_t, double>>> adj(n);
  for (const auto& e : g.edges) {
    adj[e.a].push_back({e.b, e.length});
    adj[e.b].push_back({e.a, e.length});
  }
  std::vector<std::vector<double>> dist(n);
  for (size_t s = 0; s < n; ++s) {
    std::vector<double>& d = dist[s];
    d.assign(n, std::numeric_limits<double>::infinity());
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    d[s] = 0;
    q.push({0, uint32_t(s)});
    while (!q.empty()) {
      const auto [du, u] = q.top();
      q.pop();
      if (du > d[u]) continue;
      for (const auto& [v, w] : adj[u])
        if (du + w < d[v]) d[v] = du + w, q.push({d[v], v});
    }
  }
  std::vector<size_t> bad;
  double ratio = 1;
  for (size_t e = 0; e < g.edges.size(); ++e) {
    const auto& x = g.edges[e];
    const double shortest = dist[x.a][x.b];
    if (x.length > shortest * (1 + 1e-9)) {
      bad.push_back(e);
      ratio = std::max(ratio, x.length / shortest);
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

EmbeddingFit fit_embedding(const DistanceGraph& g, const EmbeddingFitOptions& o) {
  check_graph(g);
  if (o.dimension < 3)
    throw std::invalid_argument("the embedding needs dimension m >= 3 (two linear coordinates)");
  if (o.control < 4)
    throw std::invalid_argument("a cubic B-spline needs at least 4 control points per direction");
  if (!(o.c1 > 0) || !(o.c2 > 0))
    throw std::invalid_argument("the linear coordinates' factors must be > 0 (else x is not injective)");
  const size_t n = o.control, block = n * n, extra = o.dimension - 2, unknowns = extra * block;
  std::vector<PointWeights> weights(g.points.size());
  for (size_t i = 0; i < g.points.size(); ++i)
    weights[i] = point_weights(n, g.points[i][0], g.points[i][1]);
  double total = 0;
  for (const auto& e : g.edges)
    total += e.length;

  // Residuals and, when asked, the Jacobian's normal equations.
  auto evaluate = [&](const Eigen::VectorXd& c, Eigen::MatrixXd* jtj, Eigen::VectorXd* jtr,
                      double* abs_error) {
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
          x += c[long(i * block + wa.index[q])] * wa.weight[q] -
               c[long(i * block + wb.index[q])] * wb.weight[q];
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
  };

  EmbeddingFit best;
  best.dimension = o.dimension, best.control = n, best.c1 = o.c1, best.c2 = o.c2;
  best.relative_error = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> start(-0.1, 0.1);
  for (size_t s = 0; s < std::max<size_t>(1, o.starts); ++s) {
    Eigen::VectorXd c(static_cast<Eigen::Index>(unknowns));
    for (long i = 0; i < c.size(); ++i)
      c[i] = start(rng);
    Eigen::MatrixXd jtj;
    Eigen::VectorXd jtr;
    double f = evaluate(c, &jtj, &jtr, nullptr);
    double w = o.tikhonov;
    size_t it = 0;
    for (; it < o.iterations; ++it) {
      // Gauss-Newton with the Tikhonov term: (J^T J + w I) (c - c0) = -J^T r. A step that
      // does not lower the sum of squares is retried with a larger w (Levenberg's safeguard).
      bool moved = false;
      Eigen::VectorXd step;
      for (int tries = 0; tries < 12 && !moved; ++tries) {
        Eigen::MatrixXd a = jtj;
        a.diagonal().array() += w;
        step = a.ldlt().solve(-jtr);
        const Eigen::VectorXd next = c + step;
        Eigen::MatrixXd njtj;
        Eigen::VectorXd njtr;
        const double nf = evaluate(next, &njtj, &njtr, nullptr);
        if (nf <= f) {
          c = next, f = nf, jtj.swap(njtj), jtr.swap(njtr);
          w = std::max(o.tikhonov, w / 3);
          moved = true;
        } else {
          w *= 10;
        }
      }
      if (!moved || step.norm() < o.tolerance * (1 + c.norm())) break;
    }
    double abs_error = 0;
    evaluate(c, nullptr, nullptr, &abs_error);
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

} // namespace delone
