// normals.estimate on points sampled from a sphere, a torus and armadillo with their true
// normals, clean, noisy (0.1% and 0.5% of the bounding-box diagonal) and with 5% outliers;
// per-vertex normals of meshes; orientation.
#include "noisy_samples.hpp"
#include "shape_mesh.hpp"
#include "test_engine.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace delone;

namespace {

using test::engine;

nlohmann::json estimate(const Mesh& m, const std::string& params) {
  RunResult r = engine().run("normals.estimate", params, {&m});
  EXPECT_EQ(r.status, DELONE_OK) << r.message;
  if (r.status != DELONE_OK) return {};
  EXPECT_TRUE(r.has_output);
  EXPECT_TRUE(r.output.has_attribute("NORMAL"));
  return nlohmann::json::parse(r.report_json)["normals"];
}

Mesh points_of(const test::PointSample& s) {
  Mesh m;
  m.set_positions(s.xyz);
  m.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, s.normals);
  return m;
}

struct Case {
  const char* shape;
  double noise, outliers;
  const char* method;
  int k;
  double max_mean, max_p90; // degrees, unoriented angle to the true normal
};

test::PointSample sample(const std::string& shape, double noise, double outliers) {
  if (shape == "sphere") {
    const auto s = test::icosphere(1, 5);
    return test::sample_points(s.positions, s.triangles, s.normals, 20000, noise, outliers, 7);
  }
  if (shape == "torus") {
    const auto s = test::torus(2, 0.5, 200, 100);
    return test::sample_points(s.positions, s.triangles, s.normals, 40000, noise, outliers, 7);
  }
  static const Mesh arm = Mesh::read(test::mesh_path("armadillo.off"));
  return test::sample_points(arm.positions(), arm.triangles(), {}, 100000, noise, outliers, 7);
}

class PointNormals : public ::testing::TestWithParam<Case> {};

// Thresholds: about 1.4 times what each method achieved when the test was written (k = 18),
// so a regression of a few degrees fails; outliers are excluded from the error, not from
// the input. On clean closed shapes 99% of the normals must be oriented like the truth.
TEST_P(PointNormals, AngularErrorAndOrientation) {
  const Case c = GetParam();
  const Mesh m = points_of(sample(c.shape, c.noise, c.outliers));
  nlohmann::json params = {{"method", c.method}};
  if (c.k > 0) params["k"] = c.k; // adaptive chooses its own
  const auto n = estimate(m, params.dump());
  const auto ref = n["reference"];
  EXPECT_LE(ref["mean_error_degrees"].get<double>(), c.max_mean);
  EXPECT_LE(ref["p90_error_degrees"].get<double>(), c.max_p90);
  EXPECT_EQ(n["not_estimated"], 0);
  if (c.noise <= 0.001) {
    EXPECT_GE(ref["oriented_like_reference"].get<double>(), 0.99);
  }
  if (c.noise == 0 && c.outliers == 0) {
    EXPECT_EQ(n["unoriented"], 0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, PointNormals,
    ::testing::Values(
        Case{"sphere", 0, 0, "pca", 18, 0.6, 1.0}, Case{"sphere", 0, 0, "jet", 18, 0.1, 0.15},
        Case{"sphere", 0, 0, "robust", 18, 0.8, 1.4}, Case{"sphere", 0, 0, "poles", 18, 0.7, 1.2},
        Case{"sphere", 0.001, 0, "pca", 18, 3.5, 6}, Case{"sphere", 0.001, 0, "jet", 18, 4.3, 7.7},
        Case{"sphere", 0.001, 0, "robust", 18, 4, 7}, Case{"sphere", 0.001, 0, "poles", 18, 8, 17},
        Case{"sphere", 0.005, 0, "pca", 18, 21, 38}, Case{"sphere", 0.005, 0, "robust", 64, 8, 14},
        Case{"sphere", 0.001, 0.05, "robust", 18, 4, 7}, Case{"sphere", 0.001, 0.05, "pca", 18, 4, 7},
        Case{"torus", 0, 0, "pca", 18, 1.3, 2.4}, Case{"torus", 0, 0, "jet", 18, 0.12, 0.2},
        Case{"torus", 0, 0, "robust", 18, 1.8, 3.3}, Case{"torus", 0, 0, "poles", 18, 1, 2},
        Case{"torus", 0.001, 0, "pca", 18, 6, 10.5}, Case{"torus", 0.001, 0, "jet", 18, 7, 12.7},
        Case{"torus", 0.001, 0, "robust", 18, 7, 12}, Case{"torus", 0.005, 0, "robust", 64, 16, 30},
        Case{"torus", 0.001, 0.05, "robust", 18, 7, 12}, Case{"armadillo", 0, 0, "pca", 18, 12.7, 24},
        Case{"armadillo", 0, 0, "jet", 18, 11.7, 22.3}, Case{"armadillo", 0, 0, "robust", 18, 12.3, 24},
        Case{"armadillo", 0, 0, "poles", 18, 12.2, 26}, Case{"armadillo", 0.001, 0, "pca", 18, 17.8, 32},
        Case{"armadillo", 0.001, 0, "robust", 18, 19, 34}, Case{"armadillo", 0.005, 0, "robust", 64, 40, 70},
        Case{"armadillo", 0.001, 0.05, "robust", 18, 19, 34}, Case{"sphere", 0, 0, "vcm", 18, 1.1, 1.85},
        Case{"sphere", 0.001, 0, "vcm", 18, 3.1, 5.3}, Case{"sphere", 0.005, 0, "vcm", 18, 8.5, 15},
        Case{"sphere", 0.001, 0.05, "vcm", 18, 2.4, 4.2}, Case{"torus", 0, 0, "vcm", 18, 1.3, 2.3},
        Case{"torus", 0.001, 0, "vcm", 18, 4.3, 7.5}, Case{"armadillo", 0.001, 0, "vcm", 18, 16, 30},
        Case{"armadillo", 0.001, 0.05, "vcm", 18, 18, 34}, Case{"sphere", 0, 0, "adaptive", 0, 0.76, 1.4},
        Case{"sphere", 0.001, 0, "adaptive", 0, 1.25, 2.2}, Case{"sphere", 0.005, 0, "adaptive", 0, 4.5, 7.7},
        Case{"sphere", 0.001, 0.05, "adaptive", 0, 1.7, 2.9}, Case{"torus", 0, 0, "adaptive", 0, 1.5, 2.8},
        Case{"torus", 0.001, 0, "adaptive", 0, 3.3, 5.7}, Case{"torus", 0.005, 0, "adaptive", 0, 5.9, 10.9},
        Case{"armadillo", 0, 0, "adaptive", 0, 10.2, 20.5},
        Case{"armadillo", 0.001, 0, "adaptive", 0, 15.8, 29.4},
        Case{"armadillo", 0.005, 0, "adaptive", 0, 27, 52.2},
        Case{"armadillo", 0.001, 0.05, "adaptive", 0, 16, 29.8}),
    [](const auto& info) {
      std::string n = std::string(info.param.shape) + "_" + info.param.method + "_k" +
                      std::to_string(info.param.k) + "_noise" +
                      std::to_string(int(info.param.noise * 10000)) + "_outliers" +
                      std::to_string(int(info.param.outliers * 100));
      return n;
    });

// method vcm: the radii in average spacings are reported as lengths; the distance to the
// measure of the 12 nearest gives better normals than the distance to the points at 0.5%
// noise (22.2 against 24.9 degrees when written); equal points share one cell, so doubling
// every point changes no normal.
TEST(PointNormalsVcm, RadiiDistanceToMeasureAndEqualPoints) {
  const Mesh noisy = points_of(sample("armadillo", 0.005, 0));
  const auto plain = estimate(noisy, R"({"method": "vcm"})");
  const auto dtm = estimate(noisy, R"({"method": "vcm", "dtm_k": 12})");
  EXPECT_NEAR(plain["offset_radius"].get<double>(), 3 * plain["average_spacing"].get<double>(), 1e-12);
  EXPECT_NEAR(plain["convolution_radius"].get<double>(), 2 * plain["average_spacing"].get<double>(), 1e-12);
  EXPECT_EQ(plain["failed_cells"], 0);
  EXPECT_EQ(dtm["failed_cells"], 0);
  EXPECT_GT(dtm["empty_cells"].get<int>(), 0); // hidden power sites, counted
  EXPECT_LT(dtm["reference"]["mean_error_degrees"].get<double>(),
            plain["reference"]["mean_error_degrees"].get<double>() - 1.0);

  const test::PointSample s = sample("sphere", 0.001, 0);
  test::PointSample twice = s;
  twice.xyz.insert(twice.xyz.end(), s.xyz.begin(), s.xyz.end());
  twice.normals.insert(twice.normals.end(), s.normals.begin(), s.normals.end());
  const std::string params = R"({"method": "vcm", "orientation": "none"})";
  const Mesh single = points_of(s), pairs = points_of(twice);
  RunResult once = engine().run("normals.estimate", params, {&single});
  RunResult doubled = engine().run("normals.estimate", params, {&pairs});
  ASSERT_EQ(once.status, DELONE_OK) << once.message;
  ASSERT_EQ(doubled.status, DELONE_OK) << doubled.message;
  const auto a = once.output.attribute<float>("NORMAL"), b = doubled.output.attribute<float>("NORMAL");
  ASSERT_EQ(b.size(), 2 * a.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); i += 3)
    for (size_t copy : {size_t(0), a.size()}) {
      const double c = a[i] * b[copy + i] + a[i + 1] * b[copy + i + 1] + a[i + 2] * b[copy + i + 2];
      worst = std::max(worst, 1 - std::abs(c));
    }
  EXPECT_LT(worst, 1e-6);
}

// The default for point sets chooses its neighbourhood: as accurate as the best of the fixed
// k = 6, 10, 25, 64 (within 7%: the bench's 52 cases are within 6%; at 0.5% noise, averaged
// once past k = 64, better than all of them), more neighbours as the noise grows, and at least as accurate as
// the VCM at CGAL's radii on noisy points (which Delone's vcm equals:
// NormalsAgainstCgal.VcmEqualsVcmEstimateNormalsAtEqualRadii).
TEST(PointNormalsAdaptive, AsAccurateAsTheBestFixedKAndTheVcm) {
  size_t previous_k = 0;
  for (const double noise : {0.0, 0.001, 0.005}) {
    SCOPED_TRACE(noise);
    const Mesh m = points_of(sample("armadillo", noise, 0));
    const auto a = estimate(m, "{}");
    EXPECT_EQ(a["method"], "adaptive");
    const size_t k = a["adaptive"]["k"];
    EXPECT_EQ(a["k"], k);
    EXPECT_GT(k, previous_k);
    previous_k = k;
    EXPECT_EQ(a["adaptive"]["max_k"], 64);
    EXPECT_EQ(a["adaptive"]["measured"], true);
    // At 0.5% the noise asks for 81 neighbours, more than the 64 allowed: averaged once.
    EXPECT_EQ(a["adaptive"]["averaging_passes"], noise == 0.005 ? 1 : 0);
    EXPECT_EQ(a["not_estimated"], 0);
    const double error = a["reference"]["mean_error_degrees"];
    double best = 180;
    for (const int fixed : {6, 10, 25, 64}) {
      const auto f = estimate(m, nlohmann::json{{"method", "pca"}, {"k", fixed}}.dump());
      best = std::min(best, f["reference"]["mean_error_degrees"].get<double>());
    }
    EXPECT_LE(error, 1.07 * best);
    if (noise > 0) {
      const auto v = estimate(m, R"({"method": "vcm"})");
      EXPECT_LE(error, v["reference"]["mean_error_degrees"].get<double>());
      // The noise measured across the surface: 0.1% and 0.5% of the diagonal (229) are 0.23
      // and 1.15; a 64-point patch underestimates the larger (its radius is about 2 noises).
      const double truth = noise * 229.0, measured = a["adaptive"]["noise"];
      EXPECT_GT(measured, (noise < 0.005 ? 0.7 : 0.4) * truth);
      EXPECT_LT(measured, 1.2 * truth);
    }
  }
}

// A sparse clean sampling: 64 neighbours span a bending part of the surface, which must not
// read as noise (3000 points of elephant: k 28 and 40% worse than k = 6 before the third
// scale; 8 and 8.7% worse after).
TEST(PointNormalsAdaptive, SparseCleanSamplingsStaySmall) {
  const Mesh elephant = Mesh::read(test::mesh_path("elephant.off"));
  const Mesh m =
      points_of(test::sample_points(elephant.positions(), elephant.triangles(), {}, 3000, 0, 0, 7));
  const auto a = estimate(m, "{}");
  EXPECT_LE(a["adaptive"]["k"].get<int>(), 10);
  const auto fixed = estimate(m, R"({"method": "pca", "k": 6})");
  EXPECT_LE(a["reference"]["mean_error_degrees"].get<double>(),
            1.12 * fixed["reference"]["mean_error_degrees"].get<double>());
}

// The neighbourhood is bounded by max_k, and sets too small to measure get the smallest.
TEST(PointNormalsAdaptive, BoundedAndSmallSets) {
  const Mesh noisy = points_of(sample("sphere", 0.005, 0));
  const auto capped = estimate(noisy, R"({"max_k": 20})");
  EXPECT_EQ(capped["adaptive"]["k"], 20);
  EXPECT_EQ(capped["adaptive"]["max_k"], 20);
  std::vector<double> few;
  for (int i = 0; i < 100; ++i)
    few.insert(few.end(), {std::cos(0.3 * i) * (1 + 0.01 * i), std::sin(0.3 * i), 0.02 * i});
  Mesh m;
  m.set_positions(few);
  const auto small = estimate(m, "{}");
  EXPECT_EQ(small["adaptive"]["measured"], false);
  EXPECT_EQ(small["adaptive"]["k"], 6);
  EXPECT_FALSE(small["adaptive"].contains("noise"));
  Mesh four;
  four.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0.1});
  const auto tiny = estimate(four, "{}");
  EXPECT_EQ(tiny["adaptive"]["k"], 3);
  EXPECT_EQ(tiny["not_estimated"], 0);
}

// Points on a line have no normal under the VCM either (their cells are slabs of the ball,
// with no principal axis), and a set of one repeated point has no spacing to measure in.
TEST(PointNormalsVcm, DegenerateSetsAreReportedNotInvented) {
  std::vector<double> line;
  for (int i = 0; i < 50; ++i)
    line.insert(line.end(), {double(i), 0, 0});
  Mesh m;
  m.set_positions(line);
  const auto n = estimate(m, R"({"method": "vcm"})");
  EXPECT_EQ(n["not_estimated"], 50);
  Mesh same;
  same.set_positions({1, 2, 3, 1, 2, 3, 1, 2, 3, 1, 2, 3});
  RunResult r = engine().run("normals.estimate", R"({"method": "vcm"})", {&same});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message, "method vcm: every point is at the same place (average spacing 0)");
}

TEST(PointNormalsRadius, OnlyNeighboursWithinTheRadiusCount) {
  const Mesh m = points_of(sample("sphere", 0.001, 0));
  // Spacing is about 0.025: a radius of 0.08 keeps about 30 of the 64 nearest, which averages
  // the noise better than the 18 nearest but worse than all 64.
  const auto wide = estimate(m, R"({"method": "pca", "k": 64})");
  const auto limited = estimate(m, R"({"method": "pca", "k": 64, "radius": 0.08})");
  const auto narrow = estimate(m, R"({"method": "pca", "k": 18})");
  EXPECT_EQ(limited["radius"], 0.08);
  const double w = wide["reference"]["mean_error_degrees"], l = limited["reference"]["mean_error_degrees"],
               n = narrow["reference"]["mean_error_degrees"];
  EXPECT_LT(w, l);
  EXPECT_LT(l, n);
  EXPECT_EQ(limited["not_estimated"], 0);
}

TEST(MeshNormals, FaceNormalsOfASphereAreRadialAndOutward) {
  const auto s = test::icosphere(1, 4);
  const Mesh m = test::to_mesh(s, true);
  const auto n = estimate(m, R"({"method": "faces"})");
  EXPECT_LT(n["reference"]["mean_error_degrees"].get<double>(), 0.5);
  EXPECT_EQ(n["reference"]["oriented_like_reference"], 1.0);
  EXPECT_EQ(n["orientation"], "outward");
  EXPECT_EQ(n["flipped_outward"], false);
  // An inside-out sphere (every triangle's winding reversed) comes back outward.
  auto t = s.triangles;
  for (size_t i = 0; i < t.size(); i += 3)
    std::swap(t[i + 1], t[i + 2]);
  Mesh inverted = test::to_mesh(s, true);
  inverted.set_triangles(t);
  inverted.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, s.normals);
  const auto back = estimate(inverted, R"({"method": "faces", "weighting": "area"})");
  EXPECT_EQ(back["flipped_outward"], true);
  EXPECT_EQ(back["reference"]["oriented_like_reference"], 1.0);
}

TEST(MeshNormals, PointMethodsOnMeshVerticesAreOrientedOutward) {
  const Mesh arm = Mesh::read(test::mesh_path("armadillo.off"));
  RunResult faces = engine().run("normals.estimate", R"({"method": "faces"})", {&arm});
  ASSERT_EQ(faces.status, DELONE_OK);
  const auto n = estimate(faces.output, R"({"method": "jet"})");
  EXPECT_EQ(n["orientation"], "outward");
  EXPECT_GE(n["reference"]["oriented_like_reference"].get<double>(), 0.99);
  EXPECT_LT(n["reference"]["mean_error_degrees"].get<double>(), 10.0);
}

TEST(MeshNormals, FeatureAngleSplitsACubesCorners) {
  Mesh cube;
  cube.set_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1});
  cube.set_triangles({0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                      1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7});
  RunResult r = engine().run("normals.estimate", R"({"method": "faces", "feature_angle": 45})", {&cube});
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  EXPECT_EQ(r.output.vertex_count(), 24u); // each corner once per incident face
  EXPECT_EQ(r.output.triangle_count(), 12u);
  const auto normals = r.output.attribute<float>("NORMAL");
  for (size_t i = 0; i < normals.size(); i += 3) {
    const float big = std::max({std::abs(normals[i]), std::abs(normals[i + 1]), std::abs(normals[i + 2])});
    EXPECT_NEAR(big, 1.0f, 1e-6f); // axis-aligned
  }
  EXPECT_EQ(nlohmann::json::parse(r.report_json)["normals"]["split_vertices"], 8);
  RunResult smooth = engine().run("normals.estimate", R"({"method": "faces"})", {&cube});
  ASSERT_EQ(smooth.status, DELONE_OK);
  EXPECT_EQ(smooth.output.vertex_count(), 8u);
  const auto d = smooth.output.attribute<float>("NORMAL");
  EXPECT_NEAR(std::abs(d[0]), 1 / std::sqrt(3.0f), 0.2f); // a corner averages its three faces
}

TEST(PointOrientation, TowardsAViewpoint) {
  const Mesh m = points_of(sample("sphere", 0, 0));
  // From the centre, every normal turns inwards: exactly opposite to the truth.
  const auto n = estimate(m, R"({"method": "pca", "orientation": "viewpoint", "viewpoint": [0, 0, 0]})");
  EXPECT_EQ(n["reference"]["oriented_like_reference"], 0.0);
  const auto out = estimate(m, R"({"method": "pca", "orientation": "viewpoint", "viewpoint": [0, 0, 50]})");
  EXPECT_LT(out["reference"]["oriented_like_reference"].get<double>(), 0.6); // the far side faces away
}

TEST(PointOrientation, ClearErrorsForImpossibleRequests) {
  const Mesh m = points_of(sample("sphere", 0, 0));
  RunResult r = engine().run("normals.estimate", R"({"method": "faces"})", {&m});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message, "method 'faces' needs a triangle mesh; the input is a point set (use adaptive, pca, "
                       "jet, poles, robust or "
                       "vcm)");
  r = engine().run("normals.estimate", R"({"orientation": "outward"})", {&m});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(
      r.message,
      "orientation 'outward' needs a closed triangle mesh; the input is a point set (use mst or viewpoint)");
  r = engine().run("normals.estimate", R"({"k": 2})", {&m});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message, "parameter 'k' of 'normals.estimate': 2 is below the minimum 3");
  Mesh two;
  two.set_positions({0, 0, 0, 1, 0, 0});
  r = engine().run("normals.estimate", R"({"method": "pca"})", {&two});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message, "normals.estimate needs at least 3 points");
}

TEST(PointOrientation, DegenerateNeighbourhoodsAreCountedNotInvented) {
  // Points on a line have no normal: they must be reported, not given an arbitrary one.
  std::vector<double> line;
  for (int i = 0; i < 50; ++i)
    line.insert(line.end(), {double(i), 0, 0});
  Mesh m;
  m.set_positions(line);
  const auto n = estimate(m, R"({"method": "pca", "k": 5})");
  EXPECT_EQ(n["not_estimated"], 50);
  EXPECT_EQ(n["unoriented"], 50);
}

} // namespace
