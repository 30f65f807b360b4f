// Fitting SEG embeddings to distance graphs (paper 002 section 4): a graph of uniform lengths
// fits an almost flat embedding; an 11-point complete graph (as the paper's Example 1) fits to a
// relative error of a few percent, falling as the dimension or the control net grows; the
// polygon inequality is checked; bad graphs are refused with the reason.
#include <delone_common/embedding_fit.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace delone {
namespace {

TEST(EmbeddingFit, UniformLengthsFitAnAlmostFlatEmbedding) {
  DistanceGraph g;
  const int n = 6;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      g.points.push_back({double(i) / (n - 1), double(j) / (n - 1)});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = uint32_t(i * n + j);
      if (i + 1 < n) g.edges.push_back({a, uint32_t(a + n), 1.0 / (n - 1)});
      if (j + 1 < n) g.edges.push_back({a, a + 1, 1.0 / (n - 1)});
    }
  EmbeddingFitOptions o;
  o.dimension = 4;
  const EmbeddingFit fit = fit_embedding(g, o);
  EXPECT_LT(fit.relative_error, 1e-3);
  // The spline coordinates vary by little over the square: the fit is the flat square.
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const std::vector<double> x = fit.evaluate(i / 20.0, j / 20.0);
      ASSERT_EQ(x.size(), 4u);
      EXPECT_DOUBLE_EQ(x[0], i / 20.0);
      for (int k = 0; k < 2; ++k)
        lo[k] = std::min(lo[k], x[2 + size_t(k)]), hi[k] = std::max(hi[k], x[2 + size_t(k)]);
    }
  EXPECT_LT(hi[0] - lo[0], 0.05);
  EXPECT_LT(hi[1] - lo[1], 0.05);
  EXPECT_TRUE(polygon_inequality_violations(g).empty());
}

// Eleven points of the unit square, every pair an edge, the lengths those of a surface in R^5
// (x = (u, v, 0.25 sin 2 pi u, 0.25 sin 2 pi v, 0.2 cos pi (u + v))): the lengths are a metric
// (the polygon inequality holds), realised exactly only with m = 5.
DistanceGraph example_one() {
  DistanceGraph g;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 11; ++i)
    g.points.push_back({u(rng), u(rng)});
  const double pi = std::numbers::pi;
  auto x = [&](const std::array<double, 2>& q) {
    return std::array<double, 5>{q[0], q[1], 0.25 * std::sin(2 * pi * q[0]), 0.25 * std::sin(2 * pi * q[1]),
                                 0.2 * std::cos(pi * (q[0] + q[1]))};
  };
  for (uint32_t a = 0; a < 11; ++a)
    for (uint32_t b = a + 1; b < 11; ++b) {
      const auto xa = x(g.points[a]), xb = x(g.points[b]);
      double s = 0;
      for (int k = 0; k < 5; ++k)
        s += (xa[size_t(k)] - xb[size_t(k)]) * (xa[size_t(k)] - xb[size_t(k)]);
      g.edges.push_back({a, b, std::sqrt(s)});
    }
  return g;
}

TEST(EmbeddingFit, ACompleteElevenPointGraphFitsAndTheErrorFallsWithDimensionAndControlNet) {
  const DistanceGraph g = example_one();
  ASSERT_EQ(g.edges.size(), 55u);
  EXPECT_TRUE(polygon_inequality_violations(g).empty());
  EmbeddingFitOptions o;
  o.control = 4;
  double previous = 1e300;
  for (size_t m : {3, 4, 5}) {
    o.dimension = m;
    const EmbeddingFit fit = fit_embedding(g, o);
    std::printf("m = %zu: relative error %.4f after %zu iterations\n", m, fit.relative_error, fit.iterations);
    EXPECT_LE(fit.relative_error, previous * 1.001) << "m = " << m;
    EXPECT_EQ(fit.start_errors.size(), o.starts);
    EXPECT_GT(fit.iterations, 0u);
    previous = fit.relative_error;
    if (m == 5) {
      EXPECT_LT(fit.relative_error, 0.05); // a few percent, as the paper's Example 1
    }
  }
  o.dimension = 3;
  o.control = 4;
  const double coarse = fit_embedding(g, o).relative_error;
  o.control = 7;
  const double fine = fit_embedding(g, o).relative_error;
  EXPECT_LT(fine, coarse) << "4 control points " << coarse << ", 7: " << fine;
}

TEST(EmbeddingFit, ThePolygonInequalityIsCheckedAndBadGraphsAreRefused) {
  DistanceGraph g;
  g.points = {{0, 0}, {1, 0}, {0.5, 0.5}};
  g.edges = {{0, 1, 3.0}, {0, 2, 1.0}, {2, 1, 1.0}}; // 3 > 1 + 1
  double worst = 0;
  const std::vector<size_t> bad = polygon_inequality_violations(g, &worst);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0], 0u);
  EXPECT_DOUBLE_EQ(worst, 1.5);

  auto message = [](const DistanceGraph& x) {
    try {
      fit_embedding(x, {});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  DistanceGraph outside = g;
  outside.points[2] = {1.5, 0.5};
  EXPECT_EQ(message(outside), "the distance graph has point 2 at (1.5, 0.5), outside [0, 1]^2");
  DistanceGraph missing = g;
  missing.edges.push_back({0, 7, 1.0});
  EXPECT_EQ(message(missing), "the distance graph has edge 3 to a missing point (7 of 3)");
  DistanceGraph zero = g;
  zero.edges[1].length = 0;
  EXPECT_EQ(message(zero), "the distance graph has edge 1 of length 0.000000 (lengths must be > 0)");
}

} // namespace
} // namespace delone
