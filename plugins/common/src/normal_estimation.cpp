#include <delone_common/normal_estimation.hpp>

#include <Eigen/Dense>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace delone {
namespace {

using Vec = Eigen::Vector3d;

Vec point(const std::vector<double>& xyz, size_t i) {
  return Vec(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
}

// Runs body(i) over all points in parallel, reporting progress between blocks.
template <class Body> void for_points(size_t n, const ProgressFn& progress, Body&& body) {
  const size_t block = 1 << 16;
  for (size_t begin = 0; begin < n; begin += block) {
    const size_t end = std::min(n, begin + block);
    tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, 1024), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i)
        body(i);
    });
    if (progress) progress(double(end) / double(n));
  }
}

// Weighted covariance eigenvectors; returns false when the neighbourhood is degenerate.
bool weighted_frame(const std::vector<double>& xyz, const uint32_t* nb, size_t k, const double* w,
                    Vec& centroid, Eigen::Matrix3d& frame, Eigen::Vector3d& eigenvalues) {
  double total = 0;
  centroid.setZero();
  for (size_t j = 0; j < k; ++j) {
    const double wj = w ? w[j] : 1.0;
    centroid += wj * point(xyz, nb[j]);
    total += wj;
  }
  if (total <= 0) return false;
  centroid /= total;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (size_t j = 0; j < k; ++j) {
    const Vec d = point(xyz, nb[j]) - centroid;
    c += (w ? w[j] : 1.0) * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(c);
  // The closed form loses the small eigenvalues of a nearly degenerate covariance (six
  // collinear points came out with a "normal"): those few are solved iteratively.
  if (es.eigenvalues()[1] <= 1e-6 * std::abs(es.eigenvalues()[2])) es.compute(c);
  eigenvalues = es.eigenvalues(); // ascending
  frame = es.eigenvectors();
  // Degenerate: all points on a line (two vanishing eigenvalues) or all identical.
  return eigenvalues[1] > 1e-12 * std::max(eigenvalues[2], 1e-300) && eigenvalues[2] > 0;
}

void store(std::vector<double>& out, size_t i, const Vec& n) {
  const double l = n.norm();
  if (!(l > 0) || !std::isfinite(l)) return; // stays zero: could not be estimated
  for (int k = 0; k < 3; ++k)
    out[3 * i + k] = n[k] / l;
}

} // namespace

NeighborGraph normal_neighbourhoods(const PointIndex& index, const std::vector<double>& xyz, size_t k,
                                    const ProgressFn& progress) {
  return knn_graph(index, xyz, std::min(k + 1, xyz.size() / 3), progress);
}

std::vector<double> pca_normals(const std::vector<double>& xyz, const NeighborGraph& graph,
                                const ProgressFn& progress) {
  const size_t n = xyz.size() / 3;
  std::vector<double> out(3 * n, 0.0);
  for_points(n, progress, [&](size_t i) {
    Vec c;
    Eigen::Matrix3d f;
    Eigen::Vector3d ev;
    if (weighted_frame(xyz, graph.row(i), graph.count(i), nullptr, c, f, ev)) store(out, i, f.col(0));
  });
  return out;
}

std::vector<double> jet_normals(const std::vector<double>& xyz, const NeighborGraph& graph, int degree,
                                const ProgressFn& progress) {
  degree = std::clamp(degree, 1, 4);
  const int m = (degree + 1) * (degree + 2) / 2;
  const size_t n = xyz.size() / 3;
  std::vector<double> out(3 * n, 0.0);
  for_points(n, progress, [&](size_t i) {
    const uint32_t* nb = graph.row(i);
    Vec c;
    Eigen::Matrix3d f;
    Eigen::Vector3d ev;
    const size_t count = graph.count(i);
    if (!weighted_frame(xyz, nb, count, nullptr, c, f, ev)) return;
    if (count < size_t(m)) {
      store(out, i, f.col(0));
      return;
    }
    // Frame: u, v along the two largest eigenvectors, w along the smallest; origin at the point.
    const Vec p = point(xyz, i);
    double h = 0;
    for (size_t j = 0; j < count; ++j)
      h = std::max(h, (point(xyz, nb[j]) - p).norm());
    if (h <= 0) return;
    // Normal equations in fixed-capacity matrices (no allocation per point): the
    // coordinates are preconditioned to [-1, 1], which keeps them well conditioned.
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 15, 15>;
    using Col = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 15, 1>;
    Mat ata = Mat::Zero(m, m);
    Col atb = Col::Zero(m);
    Col row(m);
    for (size_t j = 0; j < count; ++j) {
      const Vec d = (point(xyz, nb[j]) - p) / h;
      const double u = d.dot(f.col(2)), v = d.dot(f.col(1));
      int col = 0;
      double upow[5] = {1, u, u * u, u * u * u, u * u * u * u},
             vpow[5] = {1, v, v * v, v * v * v, v * v * v * v};
      for (int deg = 0; deg <= degree; ++deg)
        for (int a = deg; a >= 0; --a)
          row[col++] = upow[a] * vpow[deg - a];
      ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
      atb += d.dot(f.col(0)) * row;
    }
    ata.triangularView<Eigen::StrictlyUpper>() = ata.transpose();
    const Col coeff = ata.ldlt().solve(atb);
    // J = c0 + c1 u + c2 v + ...; the normal at the origin is (-c1, -c2, 1) in (u, v, w).
    const Vec normal = -coeff[1] * f.col(2) - coeff[2] * f.col(1) + f.col(0);
    store(out, i, normal);
  });
  return out;
}

void average_normals(std::vector<double>& normals, const NeighborGraph& graph, int passes,
                     const ProgressFn& progress) {
  const size_t n = normals.size() / 3;
  std::vector<double> next(normals.size());
  for (int pass = 0; pass < passes; ++pass) {
    for_points(n, {}, [&](size_t i) {
      const Vec own = point(normals, i);
      Vec sum = Vec::Zero();
      const uint32_t* nb = graph.row(i);
      for (size_t j = 0; j < graph.count(i); ++j) {
        const Vec other = point(normals, nb[j]);
        sum += own.dot(other) < 0 ? Vec(-other) : other;
      }
      const double l = sum.norm();
      // A point without a normal stays without (it is counted as not estimated).
      const Vec mean = own.squaredNorm() > 0 && l > 0 ? Vec(sum / l) : Vec::Zero();
      for (int c = 0; c < 3; ++c)
        next[3 * i + size_t(c)] = mean[c];
    });
    normals.swap(next);
    if (progress) progress(double(pass + 1) / double(passes));
  }
}

std::vector<double> distance_to_measure(const NeighborGraph& graph) {
  const size_t n = graph.k ? graph.idx.size() / graph.k : 0;
  std::vector<double> d(n, 0.0);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    double s = 0;
    for (size_t j = 0; j < graph.k; ++j)
      s += graph.d2[i * graph.k + j];
    d[i] = std::sqrt(s / double(graph.k));
  });
  return d;
}

std::vector<double> robust_normals(const std::vector<double>& xyz, const NeighborGraph& graph, int iterations,
                                   const ProgressFn& progress) {
  const size_t n = xyz.size() / 3;
  std::vector<double> out(3 * n, 0.0);
  const std::vector<double> dtm = distance_to_measure(graph);
  std::vector<double> sorted = dtm;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double dtm_median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
  for_points(n, progress, [&](size_t i) {
    const uint32_t* nb = graph.row(i);
    const size_t k = graph.count(i);
    // Per-thread scratch: this runs once per point, so no allocation per point.
    thread_local std::vector<double> w, r, w0, rs;
    w.resize(k), r.resize(k);
    // Outliers sit far from the measure: a neighbour with twice the median DTM weighs e^-1.
    for (size_t j = 0; j < k; ++j) {
      const double t = dtm_median > 0 ? std::max(0.0, dtm[nb[j]] / dtm_median - 1.0) : 0.0;
      // The floor keeps a neighbourhood made only of outliers estimable (as plain PCA).
      w[j] = std::max(std::exp(-t * t), 1e-8);
    }
    w0.assign(w.begin(), w.end());
    Vec c;
    Eigen::Matrix3d f;
    Eigen::Vector3d ev;
    if (!weighted_frame(xyz, nb, k, w.data(), c, f, ev)) return;
    for (int it = 0; it < iterations; ++it) {
      const Vec normal = f.col(0);
      for (size_t j = 0; j < k; ++j)
        r[j] = std::abs((point(xyz, nb[j]) - c).dot(normal));
      rs.assign(r.begin(), r.end());
      std::nth_element(rs.begin(), rs.begin() + k / 2, rs.end());
      const double sigma = 1.5 * rs[k / 2] + 1e-300;
      for (size_t j = 0; j < k; ++j) {
        const double t = r[j] / sigma;
        w[j] = std::max(w0[j] * std::exp(-0.5 * t * t), 1e-12);
      }
      Vec c2;
      Eigen::Matrix3d f2;
      if (!weighted_frame(xyz, nb, k, w.data(), c2, f2, ev)) break;
      c = c2;
      f = f2;
    }
    store(out, i, f.col(0));
  });
  return out;
}

} // namespace delone
