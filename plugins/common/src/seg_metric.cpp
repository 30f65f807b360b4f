#include <delone_common/seg_metric.hpp>

#include <nanoflann.hpp>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace delone {

double SegScaling::operator()(double r) const {
  switch (kind) {
  case Kind::Linear:
    return a * r;
  case Kind::Log:
    return a * std::log1p(b * r);
  case Kind::Table: {
    if (table.empty()) return r;
    if (r <= table.front().first)
      return table.front().first > 0 ? table.front().second * r / table.front().first : 0;
    for (size_t i = 1; i < table.size(); ++i)
      if (r <= table[i].first) {
        const auto& [r0, d0] = table[i - 1];
        const auto& [r1, d1] = table[i];
        return d0 + (d1 - d0) * (r - r0) / (r1 - r0);
      }
    return table.back().second;
  }
  }
  return r;
}

void check_scaling(const SegScaling& s) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("the SEG scaling " + what); };
  if (s.kind == SegScaling::Kind::Linear || s.kind == SegScaling::Kind::Log) {
    if (!(s.a > 0) || !std::isfinite(s.a)) fail("needs a > 0 (d(r) = 0 for some r > 0 is no metric)");
    if (s.kind == SegScaling::Kind::Log && (!(s.b > 0) || !std::isfinite(s.b)))
      fail("a ln(b r + 1) needs b > 0");
    return;
  }
  const auto& t = s.table;
  if (t.empty()) fail("table is empty");
  auto where = [](size_t i, double r) {
    std::ostringstream o;
    o << "at sample " << i << " (r = " << r << ")";
    return o.str();
  };
  for (size_t i = 0; i < t.size(); ++i)
    if (!std::isfinite(t[i].first) || !std::isfinite(t[i].second))
      fail("has a non-finite value " + where(i, t[i].first));
  // d(0) = 0: a first sample at r = 0 must say 0; otherwise d is linear from the origin.
  if (t[0].first < 0) fail("has a negative r " + where(0, t[0].first));
  if (t[0].first == 0 && t[0].second != 0) fail("must have d(0) = 0, not " + std::to_string(t[0].second));
  for (size_t i = 1; i < t.size(); ++i)
    if (!(t[i].first > t[i - 1].first)) fail("needs increasing r " + where(i, t[i].first));
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i].first > 0 && !(t[i].second > 0)) fail("must be positive for r > 0 " + where(i, t[i].first));
    if (i > 0 && t[i].second < t[i - 1].second) fail("must not decrease (d' >= 0) " + where(i, t[i].first));
    if (i > 0 && t[i - 1].first > 0 &&
        t[i].second / t[i].first > t[i - 1].second / t[i - 1].first * (1 + 1e-12))
      fail("must have d(r) / r non-increasing " + where(i, t[i].first));
  }
}

std::vector<std::array<double, 6>> pullback_tensors(const SurfaceMesh& mesh, const Embedding& e,
                                                    const SegScaling& scaling, double max_anisotropy) {
  const size_t n = mesh.vertex_count(), m = e.dimension;
  std::vector<std::array<double, 6>> sum(n, std::array<double, 6>{});
  std::vector<double> weight(n, 0);
  std::vector<Vec3> normal(n, Vec3{0, 0, 0});
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const auto v = mesh.triangle(t);
    const Vec3 e1 = sub(mesh.vertex(v[1]), mesh.vertex(v[0])), e2 = sub(mesh.vertex(v[2]), mesh.vertex(v[0]));
    const Vec3 nrm = cross(e1, e2);
    const double area = 0.5 * norm(nrm);
    if (!(area > 0)) continue;
    // Gram matrices of the edges in space (b) and in the embedding (g).
    const double b11 = dot(e1, e1), b12 = dot(e1, e2), b22 = dot(e2, e2);
    double g11 = 0, g12 = 0, g22 = 0;
    for (size_t k = 0; k < m; ++k) {
      const double x0 = e.point(v[0])[k], d1 = e.point(v[1])[k] - x0, d2 = e.point(v[2])[k] - x0;
      g11 += d1 * d1, g12 += d1 * d2, g22 += d2 * d2;
    }
    // M = B^+T G B^+ with B = [e1 e2] and B^+ = (B^T B)^-1 B^T: t^T M t = |dx(t)|^2 in the plane.
    const double det = b11 * b22 - b12 * b12;
    const double i11 = b22 / det, i12 = -b12 / det, i22 = b11 / det;
    Vec3 r1, r2; // rows of B^+
    for (int k = 0; k < 3; ++k) {
      r1[k] = i11 * e1[k] + i12 * e2[k];
      r2[k] = i12 * e1[k] + i22 * e2[k];
    }
    std::array<double, 6> mt{};
    const int pack[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b)
        mt[size_t(pack[a][b])] =
            g11 * r1[a] * r1[b] + g12 * (r1[a] * r2[b] + r2[a] * r1[b]) + g22 * r2[a] * r2[b];
    for (uint32_t i : v) {
      for (size_t k = 0; k < 6; ++k)
        sum[i][k] += area * mt[k];
      weight[i] += area;
      normal[i] = add(normal[i], nrm);
    }
  }
  // The scaling's slope at 0.
  const double slope = scaling.kind == SegScaling::Kind::Linear ? scaling.a
                       : scaling.kind == SegScaling::Kind::Log  ? scaling.a * scaling.b
                                                                : scaling(1e-9) / 1e-9;
  std::vector<std::array<double, 6>> out(n, std::array<double, 6>{1, 0, 0, 1, 0, 1});
  for (size_t i = 0; i < n; ++i) {
    if (!(weight[i] > 0) || !(norm(normal[i]) > 0)) continue;
    const Vec3 nz = scale(1 / norm(normal[i]), normal[i]);
    // A tangent frame, the averaged tensor's 2x2 part in it, its eigenvalues and directions.
    const Vec3 any = std::abs(nz[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 t1 = scale(1 / norm(cross(nz, any)), cross(nz, any)), t2 = cross(nz, t1);
    auto q = [&](const Vec3& a, const Vec3& b) {
      const auto& s = sum[i];
      const double ax = a[0], ay = a[1], az = a[2];
      return (s[0] * ax * b[0] + s[1] * (ax * b[1] + ay * b[0]) + s[2] * (ax * b[2] + az * b[0]) +
              s[3] * ay * b[1] + s[4] * (ay * b[2] + az * b[1]) + s[5] * az * b[2]) /
             weight[i];
    };
    const double a11 = q(t1, t1), a12 = q(t1, t2), a22 = q(t2, t2);
    const double mean = 0.5 * (a11 + a22), dev = std::sqrt(0.25 * (a11 - a22) * (a11 - a22) + a12 * a12);
    double l1 = mean + dev, l2 = std::max(0.0, mean - dev);
    const double angle = 0.5 * std::atan2(2 * a12, a11 - a22);
    const Vec3 d1 = add(scale(std::cos(angle), t1), scale(std::sin(angle), t2)), d2 = cross(nz, d1);
    if (max_anisotropy >= 1) l2 = std::max(l2, l1 / (max_anisotropy * max_anisotropy));
    l1 *= slope * slope, l2 *= slope * slope;
    std::array<double, 6> t{};
    auto outer = [&](double w, const Vec3& d) {
      t[0] += w * d[0] * d[0], t[1] += w * d[0] * d[1], t[2] += w * d[0] * d[2];
      t[3] += w * d[1] * d[1], t[4] += w * d[1] * d[2], t[5] += w * d[2] * d[2];
    };
    outer(l1, d1);
    outer(l2, d2);
    outer(l1, nz);
    out[i] = t;
  }
  return out;
}

double Embedding::distance(size_t i, size_t j) const {
  double s = 0;
  for (size_t k = 0; k < dimension; ++k) {
    const double d = coordinates[i * dimension + k] - coordinates[j * dimension + k];
    s += d * d;
  }
  return std::sqrt(s);
}

Embedding attribute_embedding(const SurfaceMesh& mesh, double position_scale,
                              const std::vector<EmbeddingChannel>& channels) {
  const size_t n = mesh.vertex_count();
  Embedding e;
  e.dimension = 3;
  for (const EmbeddingChannel& c : channels) {
    if (c.values.size() != n * c.components)
      throw std::invalid_argument("embedding channel '" + c.name + "' has " +
                                  std::to_string(c.values.size()) + " values for " + std::to_string(n) +
                                  " vertices of " + std::to_string(c.components) + " components");
    e.dimension += c.components;
  }
  e.coordinates.resize(n * e.dimension);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    double* x = e.coordinates.data() + i * e.dimension;
    for (int k = 0; k < 3; ++k)
      *x++ = position_scale * mesh.positions[3 * i + k];
    for (const EmbeddingChannel& c : channels)
      for (uint32_t k = 0; k < c.components; ++k)
        *x++ = c.weight * double(c.values[i * c.components + k]);
  });
  return e;
}

namespace {

struct SiteCloud {
  const Embedding& e;
  const std::vector<uint32_t>& sites;
  size_t kdtree_get_point_count() const { return sites.size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return e.point(sites[i])[d]; }
  template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
};

} // namespace

struct LiftedSites::Tree {
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SiteCloud>,
                                                    SiteCloud, -1, uint32_t>;
  SiteCloud cloud;
  Index index;
  Tree(const Embedding& e, const std::vector<uint32_t>& sites)
      : cloud{e, sites}, index(int(e.dimension), cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    index.buildIndex();
  }
};

LiftedSites::LiftedSites(const Embedding& e, const std::vector<uint32_t>& sites)
    : tree_(sites.empty() ? nullptr : std::make_unique<Tree>(e, sites)) {}
LiftedSites::~LiftedSites() = default;

std::pair<uint32_t, double> LiftedSites::nearest(const double* x) const {
  if (!tree_) return {UINT32_MAX, std::numeric_limits<double>::infinity()};
  uint32_t best = 0;
  double d2 = 0;
  tree_->index.knnSearch(x, 1, &best, &d2);
  return {best, std::sqrt(d2)};
}

void LiftedSites::two_nearest(const double* x, uint32_t& first, double& d1, uint32_t& second,
                              double& d2) const {
  first = second = UINT32_MAX;
  d1 = d2 = std::numeric_limits<double>::infinity();
  if (!tree_) return;
  uint32_t idx[2] = {UINT32_MAX, UINT32_MAX};
  double sq[2] = {0, 0};
  const size_t found = tree_->index.knnSearch(x, 2, idx, sq);
  first = idx[0], d1 = std::sqrt(sq[0]);
  if (found > 1) second = idx[1], d2 = std::sqrt(sq[1]);
}

std::vector<uint32_t> nearest_sites(const Embedding& e, const std::vector<uint32_t>& sites,
                                    std::vector<double>* distances) {
  const size_t n = e.size();
  std::vector<uint32_t> owner(n, UINT32_MAX);
  if (distances) distances->assign(n, std::numeric_limits<double>::infinity());
  if (sites.empty()) return owner;
  const LiftedSites lifted(e, sites);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const auto [s, d] = lifted.nearest(e.point(i));
      owner[i] = s;
      if (distances) (*distances)[i] = d;
    }
  });
  return owner;
}

} // namespace delone
