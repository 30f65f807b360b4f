// Implicit surfaces and their bipolar oracle (paper 000, section 7.5.3 and Exercise 7.13).
#include "domains.hpp"

#include <delone_common/coordinate_hash.hpp>

#include <cmath>
#include <unordered_map>

namespace delone::surface {
namespace {

class ImplicitDomain : public SurfaceDomain {
public:
  ImplicitDomain(ImplicitFunction f, std::function<double(const Vec3&)> sizing)
      : f_(std::move(f)), sizing_(std::move(sizing)) {}

  // For a costly f, answers are memoised by the segment: the refinement asks about a facet's
  // dual edge from both its cells, again when it leaves the queue and once more for the
  // output. (For a cheap f, or the mesh domain's Embree queries, the table costs more than it
  // saves.)
  bool intersect(const Vec3& a, const Vec3& b, Vec3& hit) const override {
    if (!f_.costly) return solve(a, b, hit);
    const std::array<double, 6> key = {a[0], a[1], a[2], b[0], b[1], b[2]};
    if (const auto it = segments_.find(key); it != segments_.end()) {
      hit = it->second.hit;
      return it->second.crosses;
    }
    if (segments_.size() > kMemoLimit) segments_.clear();
    const bool crosses = solve(a, b, hit);
    segments_.emplace(key, Crossing{crosses, hit});
    return crosses;
  }

  bool solve(const Vec3& a, const Vec3& b, Vec3& hit) const {
    double fa = value(a), fb = value(b);
    if ((fa < 0) == (fb < 0)) return false; // an even number of crossings: not bipolar
    // Bisection. (False position converges faster but lands on other crossings of a dual
    // edge that crosses the surface several times: the ball centres then jump between
    // them and the angle refinement of such facets cascades; tried and measured, 4x the
    // vertices on the torus.)
    const Vec3 d = sub(b, a);
    const double tol = 1e-12 * f_.radius / std::max(norm(d), 1e-300);
    double lo = 0, hi = 1;
    for (int it = 0; it < 200 && hi - lo > tol; ++it) {
      const double m = 0.5 * (lo + hi);
      const double fm = value(add(a, scale(m, d)));
      if ((fm < 0) == (fa < 0))
        lo = m, fa = fm;
      else
        hi = m;
    }
    hit = add(a, scale(0.5 * (lo + hi), d));
    return true;
  }

  bool inside(const Vec3& p) const override { return value(p) < 0; }

  // Sign changes along the edges of a grid over the bounding cube, and along rays from the
  // function's inside seeds: points on every component larger than the grid step or holding a
  // seed.
  std::vector<Vec3> initial_points() const override {
    const int n = 24;
    const double h = 2 * f_.radius / n;
    std::vector<Vec3> out;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        for (int k = 0; k < n; ++k)
          for (int axis = 0; axis < 3; ++axis) {
            Vec3 a = {f_.centre[0] - f_.radius + h * i, f_.centre[1] - f_.radius + h * j,
                      f_.centre[2] - f_.radius + h * k};
            std::swap(a[axis], a[2]);
            Vec3 b = a;
            b[axis] += h;
            Vec3 hit;
            if (solve(a, b, hit)) out.push_back(hit);
          }
    // Keep a few hundred, spread out: every 8th suffices for Theorem 7.2's initial sample.
    std::vector<Vec3> kept;
    for (size_t i = 0; i < out.size(); i += 8)
      kept.push_back(out[i]);
    for (const Vec3& s : f_.inside_seeds) {
      if (!(f_.seed_step > 0) || !(value(s) < 0)) continue;
      for (int dir = 0; dir < 6; ++dir) {
        Vec3 step{0, 0, 0};
        step[dir / 2] = dir % 2 ? -f_.seed_step : f_.seed_step;
        Vec3 a = s;
        for (int it = 0; it * f_.seed_step < 2 * f_.radius; ++it) {
          const Vec3 b = add(a, step);
          Vec3 hit;
          if (solve(a, b, hit)) {
            kept.push_back(hit);
            break;
          }
          a = b;
        }
      }
    }
    return kept;
  }

  Vec3 centre() const override { return f_.centre; }
  double radius() const override { return f_.radius; }
  double sizing(const Vec3& p) const override {
    return sizing_ ? sizing_(p) : std::numeric_limits<double>::infinity();
  }

private:
  // NaN (an expression's domain error, say) counts as outside.
  double value(const Vec3& p) const {
    if (!f_.costly) return finite(f_.f(p));
    if (const auto it = memo_.find(p); it != memo_.end()) return it->second;
    if (memo_.size() > kMemoLimit) memo_.clear();
    const double v = finite(f_.f(p));
    memo_.emplace(p, v);
    return v;
  }
  static double finite(double v) { return std::isnan(v) ? 1.0 : v; }

  ImplicitFunction f_;
  std::function<double(const Vec3&)> sizing_;
  static constexpr size_t kMemoLimit = 1'000'000;
  struct Crossing {
    bool crosses;
    Vec3 hit;
  };
  mutable std::unordered_map<Vec3, double, CoordinateHash> memo_;
  mutable std::unordered_map<std::array<double, 6>, Crossing, CoordinateHash> segments_;
};

} // namespace

std::unique_ptr<SurfaceDomain> make_implicit_domain(ImplicitFunction f,
                                                    std::function<double(const Vec3&)> sizing) {
  return std::make_unique<ImplicitDomain>(std::move(f), std::move(sizing));
}

} // namespace delone::surface
