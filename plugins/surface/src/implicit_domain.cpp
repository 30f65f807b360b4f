// Implicit surfaces and their bipolar oracle (paper 000, section 7.5.3 and Exercise 7.13).
#include "domains.hpp"

#include <cmath>
#include <stdexcept>

namespace delone::surface {
namespace {

class ImplicitDomain : public SurfaceDomain {
public:
  explicit ImplicitDomain(ImplicitFunction f) : f_(std::move(f)) {}

  bool intersect(const Vec3& a, const Vec3& b, Vec3& hit) const override {
    double fa = f_.f(a), fb = f_.f(b);
    if ((fa < 0) == (fb < 0)) return false; // an even number of crossings: not bipolar
    Vec3 lo = a, hi = b;
    const double tol = 1e-12 * f_.radius;
    for (int it = 0; it < 200 && norm(sub(hi, lo)) > tol; ++it) {
      const Vec3 mid = scale(0.5, add(lo, hi));
      const double fm = f_.f(mid);
      if ((fm < 0) == (fa < 0))
        lo = mid, fa = fm;
      else
        hi = mid;
    }
    hit = scale(0.5, add(lo, hi));
    return true;
  }

  bool inside(const Vec3& p) const override { return f_.f(p) < 0; }

  // Sign changes along the edges of a grid over the bounding cube, bisected: points on every
  // component larger than the grid step.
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
            if (intersect(a, b, hit)) out.push_back(hit);
          }
    // Keep a few hundred, spread out: every 8th suffices for Theorem 7.2's initial sample.
    std::vector<Vec3> kept;
    for (size_t i = 0; i < out.size(); i += 8)
      kept.push_back(out[i]);
    return kept;
  }

  Vec3 centre() const override { return f_.centre; }
  double radius() const override { return f_.radius; }

private:
  ImplicitFunction f_;
};

} // namespace

ImplicitFunction named_implicit(const std::string& name) {
  if (name == "sphere") return {[](const Vec3& p) { return dot(p, p) - 1.0; }, {0, 0, 0}, 1.5};
  if (name == "torus")
    return {[](const Vec3& p) {
              const double q = std::sqrt(p[0] * p[0] + p[1] * p[1]) - 1.0;
              return q * q + p[2] * p[2] - 0.4 * 0.4;
            },
            {0, 0, 0},
            1.8};
  if (name == "ellipsoid")
    return {[](const Vec3& p) { return p[0] * p[0] / 4.0 + p[1] * p[1] + p[2] * p[2] / 0.25 - 1.0; },
            {0, 0, 0},
            2.5};
  if (name == "genus3")
    // z^2 <= -phi(x, y) thickens the planar region {phi < 0}: a disk of radius 2 with three
    // holes of radius 0.4, so its boundary has genus 3.
    return {[](const Vec3& p) {
              const double x = p[0], y = p[1];
              double phi = -(4.0 - x * x - y * y);
              for (double c : {-1.1, 0.0, 1.1})
                phi *= (x - c) * (x - c) + y * y - 0.16;
              return p[2] * p[2] + 0.05 * phi;
            },
            {0, 0, 0},
            2.5};
  throw PluginError(DELONE_ERROR_INVALID_ARGUMENT, "unknown implicit surface '" + name + "'");
}

std::unique_ptr<SurfaceDomain> make_implicit_domain(ImplicitFunction f) {
  return std::make_unique<ImplicitDomain>(std::move(f));
}

} // namespace delone::surface
