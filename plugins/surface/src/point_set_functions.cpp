// Implicit surfaces of point sets: the partition-of-unity interpolant of an oriented sample
// (paper 000, section 7.5.3) and a level set of the distance to a measure (chapter 11).
#include "domains.hpp"

#include <delone_common/point_neighbors.hpp>

#include <algorithm>
#include <cmath>

namespace delone::surface {
namespace {

// The points and their kd-tree, shared by the copies of the function; scratch space for one
// evaluation at a time (the refinement is sequential).
struct PointCloud {
  explicit PointCloud(std::vector<double> xyz, size_t k_)
      : points(std::move(xyz)), index(points), k(std::min(k_, points.size() / 3)), idx(k), d2(k) {}
  std::vector<double> points;
  PointIndex index;
  size_t k;
  std::vector<uint32_t> idx;
  std::vector<double> d2;
  size_t count() const { return points.size() / 3; }
  Vec3 point(size_t i) const { return {points[3 * i], points[3 * i + 1], points[3 * i + 2]}; }
  size_t query(const Vec3& p) { return index.knn(p.data(), k, idx.data(), d2.data()); }
};

void bound(const std::vector<double>& xyz, double margin, ImplicitFunction& f) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (size_t i = 0; i < xyz.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], xyz[i]), hi[i % 3] = std::max(hi[i % 3], xyz[i]);
  f.centre = scale(0.5, add(lo, hi));
  f.radius = 0.5 * norm(sub(hi, lo)) + margin;
}

// Every stride-th point, at most `count` of them: spread over the set as its order is.
std::vector<size_t> spread(size_t n, size_t count) {
  std::vector<size_t> out;
  const size_t stride = std::max<size_t>(1, n / count);
  for (size_t i = 0; i < n; i += stride)
    out.push_back(i);
  return out;
}

} // namespace

ImplicitFunction point_set_implicit(std::vector<double> points, std::vector<double> normals, size_t k) {
  auto cloud = std::make_shared<PointCloud>(std::move(points), k);
  auto n = std::make_shared<const std::vector<double>>(std::move(normals));
  ImplicitFunction f;
  // Franke-Little weights w_i = ((R - d_i) / (R d_i))^2, R the distance to the k-th nearest
  // point: compactly supported, so h is continuous as the neighbourhood changes, and singular
  // at p_i, so lambda_i(p_j) = delta_ij and h interpolates the tangent planes.
  f.f = [cloud, n](const Vec3& x) {
    const size_t m = cloud->query(x);
    const double R = std::sqrt(cloud->d2[m - 1]);
    double num = 0, den = 0;
    for (size_t j = 0; j < m; ++j) {
      const double d = std::sqrt(cloud->d2[j]);
      if (d == 0) return 0.0;
      const double w = (R - d) / (R * d);
      const uint32_t i = cloud->idx[j];
      const Vec3 p = cloud->point(i);
      const Vec3 ni = {(*n)[3 * i], (*n)[3 * i + 1], (*n)[3 * i + 2]};
      num += w * w * dot(sub(x, p), ni);
      den += w * w;
    }
    // All k at the same distance (a degenerate neighbourhood): the plain average.
    if (!(den > 0)) {
      for (size_t j = 0; j < m; ++j) {
        const uint32_t i = cloud->idx[j];
        num += dot(sub(x, cloud->point(i)), Vec3{(*n)[3 * i], (*n)[3 * i + 1], (*n)[3 * i + 2]});
      }
      return num / double(m);
    }
    return num / den;
  };
  bound(cloud->points, 0, f);
  f.radius *= 1.1;
  // Seeds just inside each of a spread of samples, a quarter of the local spacing in.
  double spacing = 0;
  for (size_t i : spread(cloud->count(), 64)) {
    cloud->query(cloud->point(i));
    const double s = std::sqrt(cloud->d2[std::min<size_t>(1, cloud->k - 1)]);
    spacing = std::max(spacing, s);
    const Vec3 ni = {(*n)[3 * i], (*n)[3 * i + 1], (*n)[3 * i + 2]};
    if (dot(ni, ni) > 0) f.inside_seeds.push_back(sub(cloud->point(i), scale(0.25 * s, ni)));
  }
  f.seed_step = std::max(spacing, 1e-9 * f.radius);
  f.what = "oriented point set";
  f.costly = true;
  return f;
}

ImplicitFunction distance_to_measure_implicit(std::vector<double> points, size_t k, double level) {
  auto cloud = std::make_shared<PointCloud>(std::move(points), k);
  ImplicitFunction f;
  // d^2_{mu,m0}(x) = (1/k) sum of the squared distances to the k nearest points, m0 = k / n
  // (paper 000, section 11.2).
  // Far from the points only the sign matters, and d_{mu,m0} >= the distance to the nearest
  // point: beyond twice the level that distance stands in (positive, like the function
  // there), for a fraction of the cost of k neighbours.
  f.f = [cloud, level](const Vec3& x) {
    uint32_t nearest;
    double d2;
    cloud->index.knn(x.data(), 1, &nearest, &d2);
    if (d2 > 4 * level * level) return std::sqrt(d2) - level;
    const size_t m = cloud->query(x);
    double s = 0;
    for (size_t j = 0; j < m; ++j)
      s += cloud->d2[j];
    return std::sqrt(s / double(m)) - level;
  };
  bound(cloud->points, 1.5 * level, f);
  // Seeds: samples inside the offset (outliers are not), rays in steps of a quarter level.
  const std::function<double(const Vec3&)> g = f.f;
  for (size_t i : spread(cloud->count(), 256))
    if (g(cloud->point(i)) < 0) f.inside_seeds.push_back(cloud->point(i));
  f.seed_step = 0.25 * level;
  f.what = "distance to a measure";
  f.costly = true;
  return f;
}

} // namespace delone::surface
