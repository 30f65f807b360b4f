#include <delone_common/curvature.hpp>
#include <delone_common/morton_order.hpp>

#include <Eigen/Dense>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

namespace delone {
namespace {

Vec3 normalized(const Vec3& v) {
  const double l = norm(v);
  return l > 0 ? scale(1 / l, v) : Vec3{0, 0, 0};
}

// Any unit vector orthogonal to unit n.
Vec3 orthogonal(const Vec3& n) {
  const Vec3 a =
      std::abs(n[0]) < 0.6 ? Vec3{1, 0, 0} : (std::abs(n[1]) < 0.6 ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  return normalized(cross(n, a));
}

int unknowns(int degree) {
  return (degree + 1) * (degree + 2) / 2;
}

// The least-squares polynomial of `degree` (M = its coefficient count) through the local
// points (x, y, height), its coefficients up to degree 2. Normal equations at a fixed size
// (unrolled: the jets were half of the curvature stage in dynamic-size storage; the scaled
// local coordinates keep them well conditioned), QR on the full system where they are singular.
template <int M>
std::array<double, 6> jet_coefficients(const std::vector<std::array<double, 3>>& local, int degree) {
  using Matrix = Eigen::Matrix<double, M, M>;
  using Vector = Eigen::Matrix<double, M, 1>;
  Matrix ata = Matrix::Zero();
  Vector atb = Vector::Zero(), row;
  auto monomials = [&](const std::array<double, 3>& l) {
    double px[5] = {1, 0, 0, 0, 0}, py[5] = {1, 0, 0, 0, 0};
    for (int d = 1; d <= degree; ++d)
      px[d] = px[d - 1] * l[0], py[d] = py[d - 1] * l[1];
    int col = 0;
    for (int d = 0; d <= degree; ++d)
      for (int j = 0; j <= d; ++j) // x^(d-j) y^j
        row[col++] = px[d - j] * py[j];
  };
  for (const auto& l : local) {
    monomials(l);
    ata.noalias() += row * row.transpose();
    atb += l[2] * row;
  }
  const Eigen::LDLT<Matrix> ldlt(ata);
  Vector x = ldlt.solve(atb);
  const double pivot = ldlt.vectorD().cwiseAbs().minCoeff(), largest = ldlt.vectorD().cwiseAbs().maxCoeff();
  if (ldlt.info() != Eigen::Success || !(pivot > 1e-12 * largest) || !x.allFinite()) {
    Eigen::MatrixXd a(Eigen::Index(local.size()), M);
    Eigen::VectorXd b(Eigen::Index(local.size()));
    for (size_t r = 0; r < local.size(); ++r) {
      monomials(local[r]);
      a.row(Eigen::Index(r)) = row.transpose();
      b[Eigen::Index(r)] = local[r][2];
    }
    x = a.colPivHouseholderQr().solve(b);
  }
  return {x[0], x[1], x[2], x[3], x[4], x[5]};
}

// The fit at vertex i over its neighbours idx[0, found) (i among them), the farthest of which
// is at squared distance max_d2.
CurvatureFrame fit_vertex(const SurfaceMesh& mesh, const std::vector<double>& normals,
                          const CurvatureOptions& options, size_t i, const uint32_t* idx, size_t found,
                          double max_d2, std::vector<std::array<double, 3>>& local) {
  const Vec3 p = mesh.vertex(i);
  const Vec3 nv = normalized({normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]});
  CurvatureFrame c;
  if (norm(nv) == 0 || found == 0) return c; // isolated vertex: a flat frame
  const Vec3 t1 = orthogonal(nv), t2 = cross(nv, t1);
  c.normal = nv, c.d1 = t1, c.d2 = t2;
  // Local coordinates, scaled by the neighbourhood radius for a well-conditioned system.
  const double h = std::sqrt(std::max(max_d2, 1e-300));
  local.clear();
  for (size_t j = 0; j < found; ++j) {
    const uint32_t q = idx[j];
    const Vec3 nq = {normals[3 * q], normals[3 * q + 1], normals[3 * q + 2]};
    if (q != i && dot(nq, nv) < 0.2 * norm(nq)) continue;
    const Vec3 e = sub(mesh.vertex(q), p);
    local.push_back({dot(e, t1) / h, dot(e, t2) / h, dot(e, nv) / h});
  }
  int degree = std::clamp(options.degree, 2, 4);
  while (degree > 2 && local.size() < size_t(unknowns(degree)) + 3)
    --degree;
  if (local.size() < size_t(unknowns(2)) + 1) return c;
  std::array<double, 6> x{};
  switch (degree) {
  case 2:
    x = jet_coefficients<6>(local, 2);
    break;
  case 3:
    x = jet_coefficients<10>(local, 3);
    break;
  default:
    x = jet_coefficients<15>(local, 4);
    break;
  }
  // Coefficients in scaled units: f(x) = h F(x / h), so f_x = F_x and f_xx = F_xx / h.
  c = shape_operator(t1, t2, nv, x[1], x[2], 2 * x[3] / h, x[4] / h, 2 * x[5] / h);
  if (options.max_curvature > 0) {
    c.k1 = std::clamp(c.k1, -options.max_curvature, options.max_curvature);
    c.k2 = std::clamp(c.k2, -options.max_curvature, options.max_curvature);
  }
  return c;
}

} // namespace

CurvatureFrame parametric_curvature(const Vec3& xs, const Vec3& xt, const Vec3& xss, const Vec3& xst,
                                    const Vec3& xtt) {
  CurvatureFrame c;
  const Vec3 nn = cross(xs, xt);
  if (norm(nn) == 0) return c; // a singular parametrisation: a flat frame
  c.normal = normalized(nn);
  Eigen::Matrix2d first, second;
  first << dot(xs, xs), dot(xs, xt), dot(xs, xt), dot(xt, xt);
  second << dot(xss, c.normal), dot(xst, c.normal), dot(xst, c.normal), dot(xtt, c.normal);
  // Curvature positive where the surface bends away from the normal: II measured against -N.
  const Eigen::Matrix2d shape = -first.inverse() * second;
  Eigen::EigenSolver<Eigen::Matrix2d> es(shape);
  const Eigen::Vector2d values = es.eigenvalues().real();
  const Eigen::Matrix2d vectors = es.eigenvectors().real();
  const int i1 = values[0] >= values[1] ? 0 : 1;
  c.k1 = values[i1];
  c.k2 = values[1 - i1];
  Vec3 d1 = add(scale(vectors(0, i1), xs), scale(vectors(1, i1), xt));
  d1 = sub(d1, scale(dot(d1, c.normal), c.normal));
  if (norm(d1) < 1e-300) d1 = orthogonal(c.normal);
  c.d1 = normalized(d1);
  c.d2 = cross(c.normal, c.d1);
  return c;
}

CurvatureFrame shape_operator(const Vec3& t1, const Vec3& t2, const Vec3& n, double fx, double fy, double fxx,
                              double fxy, double fyy) {
  // The graph X(u, v) = u t1 + v t2 + f(u, v) n.
  return parametric_curvature(add(t1, scale(fx, n)), add(t2, scale(fy, n)), scale(fxx, n), scale(fxy, n),
                              scale(fyy, n));
}

namespace {

// A vertex's neighbourhood on the mesh itself: the k nearest of the smallest edge ring (up to
// the sixth) around it that holds k; per thread a visit stamp per vertex (no search of the
// ring gathered so far) and buffers.
class EdgeRings {
public:
  explicit EdgeRings(const SurfaceMesh& mesh) : mesh_(mesh), start_(mesh.vertex_count() + 1, 0) {
    const size_t n = mesh.vertex_count();
    for (uint32_t v : mesh.triangles)
      start_[v + 1] += 2;
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    adjacent_.resize(start_[n]);
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
      for (int j = 0; j < 3; ++j) {
        const uint32_t v = mesh.triangles[3 * t + j];
        adjacent_[fill[v]++] = mesh.triangles[3 * t + (j + 1) % 3];
        adjacent_[fill[v]++] = mesh.triangles[3 * t + (j + 2) % 3];
      }
  }

  // The neighbourhood of i into idx and d2 (squared distances); returns the farthest's.
  double nearest(uint32_t i, size_t k, std::vector<uint32_t>& idx, std::vector<double>& d2) const {
    const size_t n = mesh_.vertex_count();
    Scratch& rs = scratch_.local();
    if (rs.stamp.size() != n) rs.stamp.assign(n, 0), rs.generation = 0;
    if (++rs.generation == 0) std::fill(rs.stamp.begin(), rs.stamp.end(), 0), rs.generation = 1;
    idx.assign(1, i);
    rs.stamp[i] = rs.generation;
    for (size_t ring_start = 0, ring = 0; idx.size() < k && ring < 6 && ring_start < idx.size(); ++ring) {
      const size_t ring_end = idx.size();
      for (size_t r = ring_start; r < ring_end; ++r)
        for (uint32_t e = start_[idx[r]]; e < start_[idx[r] + 1]; ++e)
          if (rs.stamp[adjacent_[e]] != rs.generation)
            rs.stamp[adjacent_[e]] = rs.generation, idx.push_back(adjacent_[e]);
      ring_start = ring_end;
    }
    const Vec3 p = mesh_.vertex(i);
    auto& by_distance = rs.by_distance;
    by_distance.resize(idx.size());
    for (size_t r = 0; r < idx.size(); ++r) {
      const Vec3 e = sub(mesh_.vertex(idx[r]), p);
      by_distance[r] = {dot(e, e), idx[r]};
    }
    const size_t found = std::min(k, by_distance.size());
    if (found < by_distance.size())
      std::nth_element(by_distance.begin(), by_distance.begin() + long(found) - 1, by_distance.end());
    idx.resize(found), d2.resize(found);
    double farthest = 0;
    for (size_t r = 0; r < found; ++r) {
      idx[r] = by_distance[r].second, d2[r] = by_distance[r].first;
      farthest = std::max(farthest, d2[r]);
    }
    return farthest;
  }

private:
  struct Scratch {
    std::vector<uint32_t> stamp;
    uint32_t generation = 0;
    std::vector<std::pair<double, uint32_t>> by_distance;
  };
  const SurfaceMesh& mesh_;
  std::vector<uint32_t> start_, adjacent_;
  mutable tbb::enumerable_thread_specific<Scratch> scratch_;
};

} // namespace

std::vector<CurvatureFrame> estimate_curvature(const SurfaceMesh& mesh, const std::vector<double>& normals,
                                               const CurvatureOptions& options, const ProgressFn& progress) {
  const size_t n = mesh.vertex_count();
  std::vector<CurvatureFrame> frames(n);
  if (n == 0) return frames;
  const size_t k = std::min(std::max<size_t>(options.neighbors, 7), n);
  // Neighbourhoods: the k nearest vertices (a kd-tree), or the k nearest of the smallest edge
  // ring around the vertex holding k (a mesh's own neighbourhood: no tree, and never the far
  // side of a thin part; 3x faster on 1M triangles).
  std::unique_ptr<PointIndex> index;
  std::unique_ptr<EdgeRings> rings;
  if (options.neighborhood == CurvatureNeighborhood::Nearest)
    index = std::make_unique<PointIndex>(mesh.positions);
  else
    rings = std::make_unique<EdgeRings>(mesh);
  // Vertices fitted in Morton order: consecutive neighbourhoods share memory (and tree nodes).
  const std::vector<uint32_t> order = morton_order(mesh.positions);
  const size_t block = 1 << 15;
  for (size_t begin = 0; begin < n; begin += block) {
    const size_t end = std::min(n, begin + block);
    tbb::parallel_for(
        tbb::blocked_range<size_t>(begin, end, 256), [&](const tbb::blocked_range<size_t>& range) {
          std::vector<uint32_t> idx(k);
          std::vector<double> d2(k);
          std::vector<std::array<double, 3>> local;
          for (size_t o = range.begin(); o != range.end(); ++o) {
            const uint32_t i = order[o];
            if (index) {
              idx.resize(k), d2.resize(k);
              const size_t found = index->knn(mesh.vertex(i).data(), k, idx.data(), d2.data());
              frames[i] =
                  fit_vertex(mesh, normals, options, i, idx.data(), found, found ? d2[found - 1] : 0, local);
            } else {
              const double farthest = rings->nearest(i, k, idx, d2);
              frames[i] = fit_vertex(mesh, normals, options, i, idx.data(), idx.size(), farthest, local);
            }
          }
        });
    if (progress) progress(double(end) / double(n)); // between blocks: on this thread
  }
  return frames;
}

} // namespace delone
