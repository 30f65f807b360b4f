#include "noisy_samples.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace delone::test {

PointSample sample_points(const std::vector<double>& p, const std::vector<uint32_t>& t,
                          const std::vector<float>& vn, size_t count, double noise, double outliers,
                          uint64_t seed) {
  const size_t nf = t.size() / 3;
  std::vector<double> cumulative(nf);
  double total = 0, lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < p.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], p[i]), hi[i % 3] = std::max(hi[i % 3], p[i]);
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  auto face_normal = [&](size_t f, double* n) {
    const double* a = &p[3 * t[3 * f]];
    const double* b = &p[3 * t[3 * f + 1]];
    const double* c = &p[3 * t[3 * f + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                 v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = u[1] * v[2] - u[2] * v[1], n[1] = u[2] * v[0] - u[0] * v[2], n[2] = u[0] * v[1] - u[1] * v[0];
    return std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  };
  for (size_t f = 0; f < nf; ++f) {
    double n[3];
    total += 0.5 * face_normal(f, n);
    cumulative[f] = total;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss(0, noise * diag);
  PointSample s;
  s.xyz.reserve(3 * count);
  s.normals.reserve(3 * count);
  for (size_t i = 0; i < count; ++i) {
    const size_t f =
        std::min<size_t>(nf - 1, std::lower_bound(cumulative.begin(), cumulative.end(), uni(rng) * total) -
                                     cumulative.begin());
    double a = uni(rng), b = uni(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const double w[3] = {1 - a - b, a, b};
    double n[3] = {0, 0, 0};
    if (!vn.empty()) {
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k)
          n[k] += w[c] * vn[3 * t[3 * f + c] + k];
    } else {
      face_normal(f, n);
    }
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; ++k) {
      double x = 0;
      for (int c = 0; c < 3; ++c)
        x += w[c] * p[3 * t[3 * f + c] + k];
      s.xyz.push_back(x + (noise > 0 ? gauss(rng) : 0.0));
      s.normals.push_back(float(n[k] / l));
    }
  }
  const size_t bad = size_t(outliers * double(count));
  for (size_t j = 0; j < bad; ++j) {
    const size_t i = size_t(uni(rng) * double(count)) % count;
    for (int k = 0; k < 3; ++k) {
      const double m = 0.1 * (hi[k] - lo[k]);
      s.xyz[3 * i + k] = lo[k] - m + uni(rng) * (hi[k] - lo[k] + 2 * m);
      s.normals[3 * i + k] = 0;
    }
  }
  return s;
}

} // namespace delone::test
