#include <delone_common/hausdorff_distance.hpp>
#include <delone_common/surface_sampling.hpp>

#include <algorithm>
#include <cmath>

namespace delone {

nlohmann::json OneSidedDistance::to_json() const {
  return {{"max", max}, {"mean", mean}, {"rms", rms}, {"samples", samples}, {"worst_point", worst}};
}

OneSidedDistance one_sided_distance(const Host& host, const SurfaceMesh& from, delone_mesh to, size_t samples,
                                    uint64_t seed, double progress_base, double progress_span,
                                    const char* stage) {
  const delone_services& s = host.services();
  delone_oracle* oracle = nullptr;
  host.check(s.oracle_acquire(host.context(), to, &oracle), "building the surface oracle");
  struct Release {
    const delone_services& s;
    delone_oracle* o;
    ~Release() { s.oracle_release(o); }
  } release{s, oracle};
  const auto keep_alive = [&] {
    if (progress_span > 0) host.progress(progress_base, stage);
  };
  keep_alive();
  const std::vector<double> points = sample_surface(from, samples, seed, keep_alive);
  const size_t n = points.size() / 3;
  OneSidedDistance r;
  r.samples = n;
  std::vector<delone_closest> closest;
  // Small enough that progress (and so cancellation) comes every few tens of milliseconds.
  const size_t chunk = 1 << 14;
  double sum = 0, sum2 = 0;
  for (size_t begin = 0; begin < n; begin += chunk) {
    const size_t count = std::min(chunk, n - begin);
    closest.resize(count);
    host.check(s.oracle_closest(oracle, points.data() + 3 * begin, count, closest.data()),
               "closest-point query");
    for (size_t i = 0; i < count; ++i) {
      const double d = closest[i].distance;
      sum += d;
      sum2 += d * d;
      if (d > r.max) {
        r.max = d;
        std::copy(points.begin() + 3 * (begin + i), points.begin() + 3 * (begin + i) + 3, r.worst.begin());
      }
    }
    if (progress_span > 0)
      host.progress(progress_base + progress_span * double(begin + count) / double(n), stage);
  }
  r.mean = n ? sum / n : 0;
  r.rms = n ? std::sqrt(sum2 / n) : 0;
  return r;
}

} // namespace delone
