// The named implicit surfaces of surface.mesh (paper 000, Figure 7.8, and a knotted tube),
// each negative inside and with a bounding ball.
#include "domains.hpp"

#include <array>
#include <cmath>

namespace delone::surface {
namespace {

// Distance to the trefoil c(t) = (sin t + 2 sin 2t, cos t - 2 cos 2t, -sin 3t): the nearest of
// a fine polygon's vertices, then Newton on |p - c(t)|^2 around it. Strands are at least 1.21
// apart, so a tube of radius 0.35 is embedded and has genus 1.
class Trefoil {
public:
  Trefoil() {
    for (int i = 0; i < kSamples; ++i)
      samples_[i] = curve(parameter(i));
  }
  double distance(const Vec3& p) const {
    int best = 0;
    double best_d2 = 1e300;
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 d = sub(p, samples_[i]);
      const double d2 = dot(d, d);
      if (d2 < best_d2) best_d2 = d2, best = i;
    }
    const double h = 2 * M_PI / kSamples;
    const double t0 = parameter(best);
    double t = t0;
    for (int it = 0; it < 5; ++it) {
      const Vec3 r = sub(p, curve(t)), d1 = first(t), d2 = second(t);
      const double g1 = -dot(r, d1), g2 = dot(d1, d1) - dot(r, d2);
      if (!(g2 > 0)) break;
      t = std::clamp(t - g1 / g2, t0 - h, t0 + h);
    }
    const Vec3 r = sub(p, curve(t));
    return std::sqrt(std::min(best_d2, dot(r, r)));
  }

private:
  static constexpr int kSamples = 720;
  static double parameter(int i) { return 2 * M_PI * i / kSamples; }
  static Vec3 curve(double t) {
    return {std::sin(t) + 2 * std::sin(2 * t), std::cos(t) - 2 * std::cos(2 * t), -std::sin(3 * t)};
  }
  static Vec3 first(double t) {
    return {std::cos(t) + 4 * std::cos(2 * t), -std::sin(t) + 4 * std::sin(2 * t), -3 * std::cos(3 * t)};
  }
  static Vec3 second(double t) {
    return {-std::sin(t) - 8 * std::sin(2 * t), -std::cos(t) + 8 * std::cos(2 * t), 9 * std::sin(3 * t)};
  }
  std::array<Vec3, kSamples> samples_;
};

} // namespace

ImplicitFunction named_implicit(const std::string& name) {
  auto surface = [&](std::function<double(const Vec3&)> f, Vec3 centre, double radius) {
    ImplicitFunction out;
    out.f = std::move(f), out.centre = centre, out.radius = radius, out.what = name;
    return out;
  };
  if (name == "sphere") return surface([](const Vec3& p) { return dot(p, p) - 1.0; }, {0, 0, 0}, 1.5);
  if (name == "torus")
    return surface(
        [](const Vec3& p) {
          const double q = std::sqrt(p[0] * p[0] + p[1] * p[1]) - 1.0;
          return q * q + p[2] * p[2] - 0.4 * 0.4;
        },
        {0, 0, 0}, 1.8);
  if (name == "ellipsoid")
    return surface([](const Vec3& p) { return p[0] * p[0] / 4.0 + p[1] * p[1] + p[2] * p[2] / 0.25 - 1.0; },
                   {0, 0, 0}, 2.5);
  if (name == "genus3")
    // z^2 <= -phi(x, y) thickens the planar region {phi < 0}: a disk of radius 2 with three
    // holes of radius 0.4, so its boundary has genus 3.
    return surface(
        [](const Vec3& p) {
          const double x = p[0], y = p[1];
          double phi = -(4.0 - x * x - y * y);
          for (double c : {-1.1, 0.0, 1.1})
            phi *= (x - c) * (x - c) + y * y - 0.16;
          return p[2] * p[2] + 0.05 * phi;
        },
        {0, 0, 0}, 2.5);
  if (name == "trefoil") {
    auto knot = std::make_shared<const Trefoil>();
    ImplicitFunction tube =
        surface([knot](const Vec3& p) { return knot->distance(p) - 0.35; }, {0, -0.47, 0}, 3.8);
    tube.costly = true;
    return tube;
  }
  throw PluginError(DELONE_ERROR_INVALID_ARGUMENT, "unknown implicit surface '" + name + "'");
}

} // namespace delone::surface
