#include <delone_common/surface_metric.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>

namespace delone {

MetricKind parse_metric_kind(const std::string& name) {
  if (name == "euclidean") return MetricKind::Euclidean;
  if (name == "curvature") return MetricKind::Curvature;
  if (name == "isophotic") return MetricKind::Isophotic;
  if (name == "graded") return MetricKind::Graded;
  throw std::invalid_argument("unknown metric '" + name + "'");
}

namespace {

void add_outer(MetricTensor& m, double w, const Vec3& v) {
  m[0] += w * v[0] * v[0];
  m[1] += w * v[0] * v[1];
  m[2] += w * v[0] * v[2];
  m[3] += w * v[1] * v[1];
  m[4] += w * v[1] * v[2];
  m[5] += w * v[2] * v[2];
}

double quadratic(const MetricTensor& m, const Vec3& e) {
  return m[0] * e[0] * e[0] + m[3] * e[1] * e[1] + m[5] * e[2] * e[2] +
         2 * (m[1] * e[0] * e[1] + m[2] * e[0] * e[2] + m[4] * e[1] * e[2]);
}

} // namespace

MetricTensor metric_tensor(const CurvatureFrame& c, const MetricOptions& o, double feature_size) {
  // Isotropic metrics need no frame.
  if (o.kind == MetricKind::Euclidean) return {1, 0, 0, 1, 0, 1};
  if (o.kind == MetricKind::Graded) {
    const double s = 1 / (feature_size * feature_size);
    return {s, 0, 0, s, 0, s};
  }
  double l1 = 1, l2 = 1; // eigenvalues along d1 and d2
  switch (o.kind) {
  case MetricKind::Euclidean:
  case MetricKind::Graded:
    break;
  case MetricKind::Curvature:
    l1 = std::abs(c.k1) + o.delta;
    l2 = std::abs(c.k2) + o.delta;
    break;
  case MetricKind::Isophotic:
    l1 = 1 + o.isophotic_scale * o.isophotic_scale * c.k1 * c.k1;
    l2 = 1 + o.isophotic_scale * o.isophotic_scale * c.k2 * c.k2;
    break;
  }
  const double big = std::max(l1, l2);
  if (o.max_anisotropy >= 1) {
    const double floor = big / (o.max_anisotropy * o.max_anisotropy);
    l1 = std::max(l1, floor);
    l2 = std::max(l2, floor);
  }
  MetricTensor m{};
  add_outer(m, l1, c.d1);
  add_outer(m, l2, c.d2);
  add_outer(m, big, c.normal);
  return m;
}

double metric_length(const MetricTensor& a, const MetricTensor& b, const Vec3& e) {
  return std::sqrt(std::max(0.0, 0.5 * (quadratic(a, e) + quadratic(b, e))));
}

double metric_area_density(const MetricTensor& m, const Vec3& normal) {
  // det(M restricted to the plane orthogonal to unit n) = n^T cof(M) n.
  const double nn = dot(normal, normal);
  if (nn == 0) return 0;
  const double xx = m[0], xy = m[1], xz = m[2], yy = m[3], yz = m[4], zz = m[5];
  const double cxx = yy * zz - yz * yz, cyy = xx * zz - xz * xz, czz = xx * yy - xy * xy;
  const double cxy = xz * yz - xy * zz, cxz = xy * yz - xz * yy, cyz = xy * xz - xx * yz;
  const Vec3& n = normal;
  const double q = cxx * n[0] * n[0] + cyy * n[1] * n[1] + czz * n[2] * n[2] +
                   2 * (cxy * n[0] * n[1] + cxz * n[0] * n[2] + cyz * n[1] * n[2]);
  return std::sqrt(std::max(0.0, q / nn));
}

double metric_area(const SurfaceMesh& mesh, const std::vector<MetricTensor>& metric) {
  double mu = 0;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const auto v = mesh.triangle(t);
    const Vec3 n =
        cross(sub(mesh.vertex(v[1]), mesh.vertex(v[0])), sub(mesh.vertex(v[2]), mesh.vertex(v[0])));
    const double area = 0.5 * norm(n);
    if (area == 0) continue;
    double density = 0;
    for (uint32_t i : v)
      density += metric_area_density(metric[i], n) / 3;
    mu += area * density;
  }
  return mu;
}

std::vector<double> lipschitz_feature_size(const SurfaceMesh& mesh, const std::vector<CurvatureFrame>& frames,
                                           double min_size, double max_size) {
  const size_t n = mesh.vertex_count();
  std::vector<double> f(n, max_size);
  for (size_t i = 0; i < n; ++i) {
    const double k = std::max(std::abs(frames[i].k1), std::abs(frames[i].k2));
    f[i] = std::clamp(k > 0 ? 1 / k : max_size, min_size, max_size);
  }
  // Edge graph (both directions), then a multi-source Dijkstra seeded with F0 everywhere.
  std::vector<uint32_t> offset(n + 1, 0), target;
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j)
      offset[mesh.triangles[3 * t + j] + 1] += 2;
  for (size_t i = 0; i < n; ++i)
    offset[i + 1] += offset[i];
  target.resize(offset[n]);
  std::vector<uint32_t> fill(offset.begin(), offset.end() - 1);
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      const uint32_t a = mesh.triangles[3 * t + j], b = mesh.triangles[3 * t + (j + 1) % 3],
                     c = mesh.triangles[3 * t + (j + 2) % 3];
      target[fill[a]++] = b;
      target[fill[a]++] = c;
    }
  using Entry = std::pair<double, uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (uint32_t i = 0; i < n; ++i)
    queue.push({f[i], i});
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > f[u]) continue;
    for (uint32_t e = offset[u]; e < offset[u + 1]; ++e) {
      const uint32_t v = target[e];
      const double nd = d + norm(sub(mesh.vertex(u), mesh.vertex(v)));
      if (nd < f[v]) {
        f[v] = nd;
        queue.push({nd, v});
      }
    }
  }
  return f;
}

} // namespace delone
