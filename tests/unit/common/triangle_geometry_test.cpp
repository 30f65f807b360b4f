// Closest points on triangles against a brute-force search, degenerate triangles included, and
// the shape measures on triangles whose answers are known.
#include <delone_geometry/closest_point.hpp>
#include <delone_common/triangle_quality.hpp>

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace delone {
namespace {

// The closest of a dense barycentric sampling, refined: a reference independent of the
// region tests in closest_point_on_triangle.
double brute_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double best = std::numeric_limits<double>::infinity();
  const int n = 400;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double u = double(i) / n, v = double(j) / n;
      const Vec3 q = add(a, add(scale(u, sub(b, a)), scale(v, sub(c, a))));
      best = std::min(best, norm(sub(p, q)));
    }
  return best;
}

TEST(ClosestPointOnTriangle, MatchesABruteForceSearchInEveryRegion) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0.3, 0.8, 0.1};
  for (int i = 0; i < 300; ++i) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    const Vec3 q = closest_point_on_triangle(p, a, b, c);
    // q lies in the triangle's plane, within it, and no sample of the triangle is closer.
    EXPECT_NEAR(dot(sub(q, a), cross(sub(b, a), sub(c, a))), 0, 1e-12);
    EXPECT_LE(norm(sub(p, q)), brute_distance(p, a, b, c) + 1e-12);
    EXPECT_GE(norm(sub(p, q)), brute_distance(p, a, b, c) - 0.01);
  }
  EXPECT_EQ(closest_point_on_triangle({-1, -1, 0}, a, b, c), a);
  EXPECT_EQ(closest_point_on_triangle({0.5, -1, 0}, a, b, c), (Vec3{0.5, 0, 0}));
  EXPECT_NEAR(point_triangle_distance({0.25, 0.25, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}), 0, 1e-15);
  EXPECT_NEAR(point_triangle_distance({0.25, 0.25, 2}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}), 2, 1e-15);
}

TEST(ClosestPointOnTriangle, DegenerateTrianglesGiveTheClosestPointOfTheirSegments) {
  // Two corners equal, three corners equal, three collinear corners: each is a segment or a
  // point, and its closest point is that of the segment (never NaN).
  struct Case {
    Vec3 p, a, b, c;
    double distance;
  };
  const Case cases[] = {
      {{0.5, 1, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}, 1},             // a == b
      {{0.5, 1, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, 1},             // b == c
      {{0.5, 1, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}, 1},             // c == a
      {{2, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}, 1},               // beyond the segment's end
      {{3, 4, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 5},               // a point
      {{1.5, 1, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}, 1},             // collinear
      {{-1, 0, 1}, {0, 0, 0}, {2, 0, 0}, {1, 0, 0}, std::sqrt(2.0)}, // collinear, outside
  };
  for (const Case& k : cases) {
    const Vec3 q = closest_point_on_triangle(k.p, k.a, k.b, k.c);
    for (double x : q)
      ASSERT_TRUE(std::isfinite(x));
    EXPECT_NEAR(norm(sub(k.p, q)), k.distance, 1e-12) << "p " << k.p[0] << " " << k.p[1] << " " << k.p[2];
  }
}

TEST(TriangleQuality, KnownTriangles) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, e{0.5, std::sqrt(3.0) / 2, 0};
  for (double x : triangle_angles(a, b, e))
    EXPECT_NEAR(x, 60, 1e-12);
  EXPECT_NEAR(triangle_aspect_ratio(a, b, e), 1, 1e-12);
  EXPECT_NEAR(triangle_area(a, b, e), std::sqrt(3.0) / 4, 1e-15);
  const auto right = triangle_angles(a, b, {0, 1, 0});
  EXPECT_NEAR(right[0], 90, 1e-12);
  EXPECT_NEAR(right[1], 45, 1e-12);
  EXPECT_NEAR(right[2], 45, 1e-12);
  EXPECT_EQ(triangle_area(a, b, {2, 0, 0}), 0);
  EXPECT_TRUE(std::isinf(triangle_aspect_ratio(a, b, {2, 0, 0})));
  const auto flat = triangle_angles(a, a, b);
  for (double x : flat)
    EXPECT_TRUE(std::isfinite(x));
}

} // namespace
} // namespace delone
