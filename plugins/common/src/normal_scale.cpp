#include <delone_common/normal_scale.hpp>

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace delone {
namespace {

constexpr size_t kNear = 16, kSmall = 32, kLarge = 64; // the scales measured (points, with the probe)

// Ascending covariance eigenvalues of the first `count` points of a neighbourhood.
Eigen::Vector3d spread(const std::vector<double>& xyz, const uint32_t* nb, size_t count) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < count; ++j)
    c += Eigen::Vector3d(xyz[3 * size_t(nb[j])], xyz[3 * size_t(nb[j]) + 1], xyz[3 * size_t(nb[j]) + 2]);
  c /= double(count);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (size_t j = 0; j < count; ++j) {
    const Eigen::Vector3d d =
        Eigen::Vector3d(xyz[3 * size_t(nb[j])], xyz[3 * size_t(nb[j]) + 1], xyz[3 * size_t(nb[j]) + 2]) - c;
    m += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(m / double(count), Eigen::EigenvaluesOnly);
  return es.eigenvalues().cwiseMax(0.0);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

} // namespace

NormalScale choose_normal_scale(const PointIndex& index, const std::vector<double>& xyz,
                                const NormalScaleOptions& o) {
  const size_t n = xyz.size() / 3;
  NormalScale s;
  const size_t min_k = std::min(o.min_k, o.max_k);
  s.k = std::min(min_k, n ? n - 1 : 0);
  if (n < 2 * kLarge) return s; // too few points for a 64-point patch to be local
  const size_t probes = std::min(n, std::max<size_t>(o.probes, 1));
  std::vector<double> noise(probes), excess(probes), area(probes), near(probes);
  tbb::parallel_for(size_t(0), probes, [&](size_t j) {
    const size_t i = size_t((double(j) + 0.5) * double(n) / double(probes));
    uint32_t nb[kLarge];
    double d2[kLarge];
    const size_t found = index.knn(&xyz[3 * i], kLarge, nb, d2);
    if (found < kLarge) return;
    const Eigen::Vector3d small = spread(xyz, nb, kSmall), large = spread(xyz, nb, kLarge);
    // The smallest eigenvalue of k samples underestimates the variance by about (k - 3) / k.
    const double l32 = small[0] * double(kSmall) / double(kSmall - 3),
                 l64 = large[0] * double(kLarge) / double(kLarge - 3);
    noise[j] = (4 * l32 - l64) / 3; // s^2 + c k^2 at k and 2k
    const double l16 = spread(xyz, nb, kNear)[0] * double(kNear) / double(kNear - 3);
    near[j] = (4 * l16 - l32) / 3;
    excess[j] = l64 - l32;
    area[j] = 2 * M_PI * (large[1] + large[2]) / double(kLarge); // h^2
  });
  // Where 64 points span a bending part (sparse samplings) the spread grows faster than k^2
  // and the pair (32, 64) reads the bend as noise; the pair (16, 32) is then lower (3000 clean
  // points of elephant: k 28 -> 8, 18.9 -> 14.6 degrees). It is trusted only for noise under
  // half a spacing: a 16-point patch (radius 2.3 spacings) cuts the tails of more (armadillo
  // at 0.5%: 19.3 -> 22.3 degrees if it were taken).
  const double h2 = median(area), near_s2 = median(near);
  const double s2 = std::max(near_s2 < 0.25 * h2 ? std::min(median(noise), near_s2) : median(noise), 0.0);
  s.measured = true;
  s.probes = probes;
  s.noise = std::sqrt(s2);
  s.spacing = std::sqrt(h2);
  s.noise_ratio = h2 > 0 ? std::sqrt(s2 / h2) : 0;
  s.curvature_ratio = s2 > 0 ? std::max(median(excess), 0.0) / s2 : std::numeric_limits<double>::infinity();
  // Noise alone: 27 neighbours at noise / spacing = 0.38 (armadillo at 0.1% of its diagonal,
  // best fixed k 25-32), in proportion above; a flatter surface affords more, as the
  // curvature ratio falls (25 at 0.5, the armadillo; 80 at 0.11, an ellipsoid).
  const double by_noise = 71.4 * s.noise_ratio;
  const double by_curvature = std::isfinite(s.curvature_ratio) && s.curvature_ratio > 0
                                  ? 25 * std::pow(0.5 / s.curvature_ratio, 0.75)
                                  : 0;
  s.wanted_k = std::max(by_noise, by_curvature);
  const double k = std::clamp(std::round(s.wanted_k), double(min_k), double(o.max_k));
  s.k = std::min(size_t(k), n - 1);
  // Averaging widens the support for the noise, not for a flat surface: the noise's own
  // demand decides (an ellipsoid at 0.1% noise asks for 137 by its flatness; averaged twice
  // its error rose from 2.59 to 3.04 degrees).
  if (by_noise > double(o.max_k) + 0.5)
    s.averaging_passes = 1 + int(std::floor(std::log2(by_noise / double(o.max_k))));
  return s;
}

} // namespace delone
