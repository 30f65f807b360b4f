// remesh.enet through the public ABI: the guarantees the report claims, checked independently
// (measure.quality for topology and angles, measure.hausdorff for the distance), on analytic
// shapes and on real meshes from libcgal-demo; determinism, targets, progress and bad input.
#include "crease_angles.hpp"
#include "progress_recorder.hpp"
#include "shape_mesh.hpp"
#include "test_engine.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

using namespace delone;

namespace {

using test::engine;

struct Remeshed {
  Mesh mesh{nullptr};
  nlohmann::json report, quality;
};

Remeshed remesh(const Mesh& input, nlohmann::json params) {
  Remeshed r;
  RunResult run = engine().run("remesh.enet", params.dump(), {&input});
  EXPECT_EQ(run.status, DELONE_OK) << run.message;
  if (run.status != DELONE_OK) return r;
  r.report = nlohmann::json::parse(run.report_json)["remesh"];
  r.mesh = std::move(run.output);
  r.quality = nlohmann::json::parse(engine().run("measure.quality", "{}", {&r.mesh}).report_json);
  return r;
}

nlohmann::json quality_of(const Mesh& m) {
  return nlohmann::json::parse(engine().run("measure.quality", "{}", {&m}).report_json);
}

// The output has the input's topology, measured by measure.quality on both.
void expect_same_topology(const Remeshed& r, const Mesh& input) {
  const auto in = quality_of(input)["topology"], out = r.quality["topology"];
  EXPECT_EQ(out["manifold"], true);
  EXPECT_EQ(out["consistently_oriented"], true);
  EXPECT_EQ(out["components"], in["components"]);
  EXPECT_EQ(out["genus"], in["genus"]);
  EXPECT_EQ(out["boundary_loops"], in["boundary_loops"]);
  EXPECT_EQ(r.report["topology_preserved"], true);
  EXPECT_EQ(r.report["repair"]["manifold"], true);
}

// The reported Hausdorff distance equals measure.hausdorff's on the written result (same
// samples), and one with twice the samples agrees within the sampling's resolution (the
// sampled maximum converges slowly beside creases: 25 percent).
void expect_hausdorff_confirmed(const Remeshed& r, const Mesh& input) {
  const double reported = r.report["hausdorff"]["max"];
  RunResult same = engine().run("measure.hausdorff", R"({"seed": 1})", {&r.mesh, &input});
  ASSERT_EQ(same.status, DELONE_OK) << same.message;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(same.report_json)["hausdorff"]["max"].get<double>(), reported);
  RunResult other = engine().run("measure.hausdorff", R"({"seed": 7, "samples": 400000})", {&r.mesh, &input});
  const double again = nlohmann::json::parse(other.report_json)["hausdorff"]["max"];
  EXPECT_NEAR(again, reported, 0.25 * reported);
}

// No triangle has an angle under 20 degrees, except where the input's creases meet at a
// smaller angle: there the triangle's smallest angle sits at that input vertex and is no
// smaller than the creases' angle (less half a degree).
void expect_angles_at_least_20_but_at_input_corners(const Remeshed& r, const Mesh& input) {
  EXPECT_EQ(r.report["angle_repair"]["remaining"], 0);
  const auto& p = r.mesh.positions();
  const auto& t = r.mesh.triangles();
  size_t exempt = 0;
  for (size_t f = 0; f < t.size(); f += 3) {
    std::array<test::Vec3, 3> c;
    for (int j = 0; j < 3; ++j)
      c[size_t(j)] = {p[3 * t[f + size_t(j)]], p[3 * t[f + size_t(j)] + 1], p[3 * t[f + size_t(j)] + 2]};
    const auto angles = test::triangle_angles(c[0], c[1], c[2]);
    const size_t j = size_t(std::min_element(angles.begin(), angles.end()) - angles.begin());
    if (angles[j] >= 20) continue;
    ++exempt;
    EXPECT_LE(test::smallest_crease_angle_at(input, c[j], 75), angles[j] + 0.5)
        << "triangle " << f / 3 << " has a " << angles[j] << " degree angle";
  }
  EXPECT_EQ(exempt, r.report["angle_repair"]["corner_exempt"].get<size_t>());
}

} // namespace

struct RealCase {
  const char* file;
  size_t vertices;
  double max_relative_hausdorff; // measured here, with a margin
};

class RealMeshes : public ::testing::TestWithParam<RealCase> {};

TEST_P(RealMeshes, CurvatureNetKeepsTopologyHitsTheCountAndReportsTheTruth) {
  const auto c = GetParam();
  const Mesh input = Mesh::read(test::mesh_path(c.file));
  const Remeshed r = remesh(input, {{"vertices", c.vertices}});
  ASSERT_TRUE(r.mesh.get());
  expect_same_topology(r, input);
  const double n = double(r.mesh.vertex_count());
  EXPECT_NEAR(n, double(c.vertices), 0.01 * double(c.vertices));
  EXPECT_EQ(r.report["vertices"], r.mesh.vertex_count());
  expect_hausdorff_confirmed(r, input);
  EXPECT_LT(r.report["hausdorff"]["relative"].get<double>(), c.max_relative_hausdorff);
  EXPECT_GT(r.report["packing_radius"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(r.report["min_angle"].get<double>(), r.quality["quality"]["min_angle"].get<double>());
  expect_angles_at_least_20_but_at_input_corners(r, input);
  // _EPSILON: every vertex's cell radius, at most the covering radius.
  const std::vector<float> eps = r.mesh.attribute<float>("_EPSILON", DELONE_DOMAIN_VERTEX);
  ASSERT_EQ(eps.size(), r.mesh.vertex_count());
  const double covering = r.report["covering_radius"];
  EXPECT_NEAR(*std::max_element(eps.begin(), eps.end()), covering, 1e-6 * covering);
}

INSTANTIATE_TEST_SUITE_P(Cgal, RealMeshes,
                         ::testing::Values(RealCase{"armadillo.off", 3000, 0.006},
                                           RealCase{"elephant.off", 3000, 0.006},
                                           RealCase{"fandisk.off", 3000, 0.004},
                                           RealCase{"knot1.off", 2000, 0.006}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

struct AnalyticCase {
  const char* name;
  test::Shape shape;
  long genus;
};

class Analytic : public ::testing::TestWithParam<AnalyticCase> {};

TEST_P(Analytic, HausdorffWithinHalfTheSquaredRootCurvatureRadius) {
  // Paper 001 Lemma 4.1: in the root-curvature metric the surface deviates from a chord
  // by at most D_II^2 / 2 up to third-order terms, so an epsilon-cover approximates within
  // about epsilon^2 / 2 (20 percent allowed for those terms at this density).
  const auto& c = GetParam();
  const Mesh input = test::to_mesh(c.shape);
  // The pure greedy net and its dual (no error-driven sites, Lloyd steps, flips or moves).
  const Remeshed r = remesh(
      input, {{"vertices", 1500}, {"adapt", false}, {"smoothing", 0}, {"flip_angle", 0}, {"min_angle", 0}});
  ASSERT_TRUE(r.mesh.get());
  expect_same_topology(r, input);
  EXPECT_EQ(r.quality["topology"]["genus"], c.genus);
  EXPECT_EQ(r.quality["topology"]["closed"], true);
  const double eps = r.report["covering_radius"];
  EXPECT_LE(r.report["hausdorff"]["max"].get<double>(), 0.6 * eps * eps);
  // Gonzalez: without repairs, the packing radius is at least the covering radius.
  if (r.report["sites"]["repairs"] == 0) {
    EXPECT_GE(r.report["packing_radius"].get<double>(), eps - 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, Analytic,
                         ::testing::Values(AnalyticCase{"sphere", test::icosphere(1, 6), 0},
                                           AnalyticCase{"torus", test::torus(1, 0.4, 300, 120), 1},
                                           AnalyticCase{"ellipsoid", test::ellipsoid(2, 1, 0.5, 6), 0}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(RemeshEnet, EveryMetricGivesAManifoldOfTheInputsTopology) {
  const Mesh input = Mesh::read(test::mesh_path("elephant.off"));
  for (const char* metric : {"euclidean", "curvature", "isophotic", "graded"}) {
    SCOPED_TRACE(metric);
    const Remeshed r = remesh(input, {{"metric", metric}, {"vertices", 1500}, {"hausdorff_samples", 20000}});
    ASSERT_TRUE(r.mesh.get());
    expect_same_topology(r, input);
    EXPECT_EQ(r.report["metric"], metric);
  }
}

TEST(RemeshEnet, EpsilonTargetIsACoveringRadius) {
  const Mesh input = test::to_mesh(test::torus(1, 0.4, 200, 80));
  const Remeshed r = remesh(input, {{"metric", "euclidean"},
                                    {"epsilon", 0.08},
                                    {"adapt", true},
                                    {"smoothing", 0},
                                    {"hausdorff_samples", 0}});
  ASSERT_TRUE(r.mesh.get());
  EXPECT_LE(r.report["covering_radius"].get<double>(), 0.08);
  EXPECT_EQ(r.report["sites"]["error"], 0); // no reserve without a count
  EXPECT_FALSE(r.report.contains("hausdorff")) << r.report.dump().substr(0, 3000);
  EXPECT_EQ(r.quality["topology"]["genus"], 1);
}

TEST(RemeshEnet, BoundariesStayOnTheInputsBoundary) {
  const double h = 3;
  const Mesh input = test::to_mesh(test::cylinder(1, h, 120, 180));
  const Remeshed r = remesh(input, {{"metric", "euclidean"}, {"vertices", 800}});
  ASSERT_TRUE(r.mesh.get());
  expect_same_topology(r, input);
  EXPECT_EQ(r.quality["topology"]["boundary_loops"], 2);
  // Every boundary edge of the output joins two vertices on a rim (z = 0 or z = h).
  const std::vector<double> p = r.mesh.positions();
  const std::vector<uint32_t> t = r.mesh.triangles();
  std::multiset<std::pair<uint32_t, uint32_t>> edges;
  for (size_t i = 0; i < t.size(); i += 3)
    for (int j = 0; j < 3; ++j) {
      const uint32_t a = t[i + size_t(j)], b = t[i + size_t(j + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  size_t boundary = 0;
  for (const auto& e : edges)
    if (edges.count(e) == 1) {
      ++boundary;
      for (uint32_t v : {e.first, e.second}) {
        const double z = p[3 * v + 2];
        EXPECT_TRUE(std::abs(z) < 1e-9 || std::abs(z - h) < 1e-9) << "boundary vertex at z = " << z;
      }
    }
  EXPECT_GT(boundary, 20u);
}

TEST(RemeshEnet, SameSeedSameBytesOtherSeedOtherNet) {
  const Mesh input = test::to_mesh(test::icosphere(1, 5));
  const nlohmann::json p = {{"vertices", 400}, {"seed", 3}, {"hausdorff_samples", 1000}};
  const Remeshed a = remesh(input, p), b = remesh(input, p);
  ASSERT_TRUE(a.mesh.get() && b.mesh.get());
  EXPECT_EQ(a.mesh.positions(), b.mesh.positions());
  EXPECT_EQ(a.mesh.triangles(), b.mesh.triangles());
  const std::string fa = test::scratch("a.glb"), fb = test::scratch("b.glb");
  a.mesh.write(fa);
  b.mesh.write(fb);
  std::ifstream sa(fa, std::ios::binary), sb(fb, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(sa), {}),
            std::string(std::istreambuf_iterator<char>(sb), {}));
  nlohmann::json q = p;
  q["seed"] = 4;
  const Remeshed c = remesh(input, q);
  EXPECT_NE(a.mesh.positions(), c.mesh.positions());
}

TEST(RemeshEnet, ProgressCoversEveryStageAndCancelStops) {
  const Mesh input = Mesh::read(test::mesh_path("elephant.off"));
  test::ProgressRecorder progress;
  RunResult r = engine().run("remesh.enet", R"({"vertices": 1000, "hausdorff_samples": 1000})", {&input},
                             progress.callback());
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  EXPECT_TRUE(progress.monotone);
  for (const char* s : {"curvature", "sampling", "farthest point", "dual", "angles", "packing", "hausdorff"})
    EXPECT_TRUE(progress.saw(s)) << s;
  RunResult cancelled =
      engine().run("remesh.enet", R"({"vertices": 1000})", {&input},
                   [&](double, const char* stage) { return std::string(stage) == "farthest point"; });
  EXPECT_EQ(cancelled.status, DELONE_ERROR_CANCELLED);
  EXPECT_FALSE(cancelled.has_output);
}

TEST(RemeshEnet, BadInputIsRefusedWithAMessage) {
  Mesh points;
  points.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  RunResult r = engine().run("remesh.enet", "{}", {&points});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message, "remesh.enet needs a triangle mesh; the input has no triangles");

  Mesh fin; // three triangles on one edge
  fin.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1});
  fin.set_triangles({0, 1, 2, 1, 0, 3, 0, 1, 4});
  r = engine().run("remesh.enet", R"({"repair": "none"})", {&fin});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message,
            "remesh.enet: the input is not a clean 2-manifold (1 non-manifold edges, 2 non-manifold "
            "vertices); set repair=auto or run mesh.repair");

  const Mesh sphere = test::to_mesh(test::icosphere(1, 3));
  r = engine().run("remesh.enet", R"({"vertices": 2})", {&sphere});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(r.message.find("vertices"), std::string::npos) << r.message;
  r = engine().run("remesh.enet", R"({"metric": "manhattan"})", {&sphere});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(r.message.find("metric"), std::string::npos) << r.message;
}

TEST(RemeshEnet, SubdivisionCageIsRemeshedOnItsLimitSurface) {
  Mesh cage;
  cage.set_positions({-1, -1, -1, -1, -1, 1, -1, 1, -1, -1, 1, 1, 1, -1, -1, 1, -1, 1, 1, 1, -1, 1, 1, 1});
  std::vector<uint32_t> t;
  const uint32_t quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads)
    t.insert(t.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  cage.set_triangles(t);
  for (const char* scheme : {"catmark", "loop"}) {
    SCOPED_TRACE(scheme);
    const Remeshed r = remesh(cage, {{"subdivision", scheme}, {"vertices", 1500}});
    ASSERT_TRUE(r.mesh.get());
    expect_same_topology(r, cage);
    EXPECT_EQ(r.report["hausdorff"]["reference"], "limit surface");
    EXPECT_LT(r.report["hausdorff"]["relative"].get<double>(), 0.002);
    EXPECT_NEAR(double(r.mesh.vertex_count()), 1500.0, 15.0);
    for (double c : r.mesh.positions()) // the limit surface lies inside the cage
      EXPECT_LT(std::abs(c), 1.0);
  }
}

TEST(RemeshEnet, SmallAnglesAreRepairedWithoutMovingTheHausdorffDistance) {
  // The error-driven sites leave triangles under 20 degrees; the repair (flips, moves onto
  // fine vertices, needle collapses) removes them all while the worst error stays put
  // (every touched cell's error stays within its own or 0.9 of the worst cell's). The largest
  // error is a single spot's, which moves with the seed by more than the repair moves it: the
  // mean over three seeds is compared (seeds 1-4 measured: 1.057, 1.055, 0.990, 1.008 times).
  const Mesh input = Mesh::read(test::mesh_path("armadillo.off"));
  double plain_sum = 0, repaired_sum = 0;
  for (int seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const Remeshed plain = remesh(input, {{"vertices", 5000}, {"min_angle", 0}, {"seed", seed}});
    const Remeshed repaired = remesh(input, {{"vertices", 5000}, {"seed", seed}});
    ASSERT_TRUE(plain.mesh.get() && repaired.mesh.get());
    EXPECT_LT(plain.quality["quality"]["min_angle"].get<double>(), 20.0);
    EXPECT_GE(repaired.quality["quality"]["min_angle"].get<double>(), 20.0);
    EXPECT_EQ(repaired.report["angle_repair"]["remaining"], 0);
    EXPECT_LE(repaired.report["hausdorff"]["max"].get<double>(),
              1.1 * plain.report["hausdorff"]["max"].get<double>());
    plain_sum += plain.report["hausdorff"]["max"].get<double>();
    repaired_sum += repaired.report["hausdorff"]["max"].get<double>();
    EXPECT_NEAR(double(repaired.mesh.vertex_count()), 5000.0, 50.0);
    expect_same_topology(repaired, input);
  }
  EXPECT_LE(repaired_sum, 1.05 * plain_sum);
}

TEST(RemeshEnet, FittedVerticesLowerTheHausdorffDistanceOnTheSameConnectivity) {
  // The fit moves vertices off the input along their normals where the error is largest, so
  // the output lies on both sides of the curved input instead of inside its chords. Same net,
  // same triangles; each vertex moved by at most half its shortest edge; the angle bound kept.
  const Mesh input = Mesh::read(test::mesh_path("elephant.off"));
  const Remeshed plain = remesh(input, {{"vertices", 5000}, {"fit", false}});
  const Remeshed fitted = remesh(input, {{"vertices", 5000}});
  ASSERT_TRUE(plain.mesh.get() && fitted.mesh.get());
  ASSERT_EQ(plain.mesh.triangles(), fitted.mesh.triangles());
  const double before = plain.report["hausdorff"]["max"], after = fitted.report["hausdorff"]["max"];
  // 0.8 on the float-rounded coordinates OpenMesh used to read; 0.88 on the file's exact ones
  // (the Hausdorff distance of one seed varies by some 20 percent with such perturbations).
  EXPECT_LE(after, 0.9 * before) << "from " << before << " to " << after;
  EXPECT_LE(fitted.report["hausdorff"]["input_to_output"]["mean"].get<double>(),
            plain.report["hausdorff"]["input_to_output"]["mean"].get<double>());
  EXPECT_EQ(plain.report["vertex_fit"]["moved"], 0);
  const size_t moved = fitted.report["vertex_fit"]["moved"];
  EXPECT_GT(moved, 50u);
  const auto& a = plain.mesh.positions();
  const auto& b = fitted.mesh.positions();
  const auto& t = plain.mesh.triangles();
  std::vector<double> shortest(plain.mesh.vertex_count(), 1e300);
  auto distance = [](const auto& p, uint32_t i, const auto& q, uint32_t j) {
    const double dx = p[3 * i] - q[3 * j], dy = p[3 * i + 1] - q[3 * j + 1], dz = p[3 * i + 2] - q[3 * j + 2];
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  for (size_t f = 0; f < t.size(); f += 3)
    for (int j = 0; j < 3; ++j) {
      const uint32_t u = t[f + size_t(j)], v = t[f + size_t(j + 1) % 3];
      shortest[u] = std::min(shortest[u], distance(a, u, a, v));
      shortest[v] = std::min(shortest[v], distance(a, u, a, v));
    }
  size_t changed = 0;
  for (uint32_t v = 0; v < plain.mesh.vertex_count(); ++v) {
    const double d = distance(a, v, b, v);
    changed += d > 0;
    EXPECT_LE(d, 0.5 * shortest[v] * (1 + 1e-9)) << "vertex " << v;
  }
  // Moved along their normals, or relocated to a fine vertex of their cell.
  EXPECT_GE(changed, moved);
  EXPECT_LE(changed, moved + fitted.report["vertex_fit"]["relocated"].get<size_t>());
  // The fit's own measure of the largest distance (fine vertices to the output, and the output's
  // points to the nearest point of the fine triangles) is what an independent measurement finds:
  // ten points per triangle instead of the 15 of its grid missed the worst spot (0.88 of it here).
  const double estimate = fitted.report["vertex_fit"]["local_error_after"];
  EXPECT_GE(estimate, 0.95 * after);
  EXPECT_LE(estimate, 1.25 * after);
  EXPECT_GE(fitted.quality["quality"]["min_angle"].get<double>(), 20.0);
  expect_same_topology(fitted, input);
  expect_hausdorff_confirmed(fitted, input);
}

TEST(RemeshEnet, FitMeasuresTheErrorWhereTheAngleRepairChangedTheCells) {
  // An ellipsoid at 32k vertices: after the angle repair's collapses and splits, a fine vertex's
  // nearest output triangle lay two rings from its cell's vertex; the fit measured it at nine
  // times its distance, worked on that spot alone, and left the error elsewhere (9.3e-5 of the
  // diagonal here, 1.2e-4 on bench/make_ellipsoid.py's, against 5.7e-5). The fit's estimate is
  // what is measured.
  const Mesh input = test::to_mesh(test::ellipsoid(2, 1, 0.5, 8));
  const Remeshed r = remesh(input, {{"vertices", 32000}});
  ASSERT_TRUE(r.mesh.get());
  EXPECT_GT(r.report["angle_repair"]["collapses"].get<size_t>(), 0u);
  const double after = r.report["hausdorff"]["max"], estimate = r.report["vertex_fit"]["local_error_after"];
  EXPECT_GE(estimate, 0.95 * after);
  EXPECT_LE(estimate, 1.25 * after);
  EXPECT_LE(r.report["hausdorff"]["relative"].get<double>(), 8e-5);
  expect_same_topology(r, input);
}

TEST(RemeshEnet, ErrorFallsAsOneOverTheVertexCountOnASmoothSurface) {
  // Paper 001 Theorem 4.2: under the root-curvature metric the Hausdorff error of an n-vertex net
  // goes as (total root curvature / n)^(2/d), 1/n on a surface. Four times the vertices on an
  // ellipsoid whose curvature varies 64-fold: close to a quarter of the error (1/3.65 measured
  // at 4k and 16k on this 164k-vertex mesh, slope -0.93; -0.84 allowed, Mesh_3's is -0.78).
  const Mesh input = test::to_mesh(test::ellipsoid(2, 1, 0.5, 7));
  const Remeshed coarse = remesh(input, {{"vertices", 4000}});
  const Remeshed fine = remesh(input, {{"vertices", 16000}});
  ASSERT_TRUE(coarse.mesh.get() && fine.mesh.get());
  const double h4 = coarse.report["hausdorff"]["max"], h16 = fine.report["hausdorff"]["max"];
  EXPECT_LE(h16, h4 / std::pow(4.0, 0.84)) << h4 << " at 4k, " << h16 << " at 16k";
  expect_same_topology(fine, input);
  expect_hausdorff_confirmed(fine, input);
}

namespace {

// Fraction of a torus's output vertices on its outer half (distance from the axis above R).
double outer_fraction(const Mesh& m) {
  const std::vector<double> x = m.positions();
  size_t outer = 0;
  for (size_t i = 0; i < x.size() / 3; ++i)
    outer += x[3 * i] * x[3 * i] + x[3 * i + 1] * x[3 * i + 1] > 1.0;
  return double(outer) / double(x.size() / 3);
}

} // namespace

// The normal lift x(p) = (p, w n(p)) pulls back to I + w^2 III, the isophotic metric with
// s = w: remesh.enet metric=seg on it places sites as metric=isophotic does (more of them on the
// torus's inner half, where the normal turns faster), unlike arc length.
TEST(RemeshEnet, SegOnTheNormalLiftPlacesSitesLikeTheIsophoticMetricOnATorus) {
  const Mesh torus = test::to_mesh(test::torus(1, 0.4, 120, 48));
  const double w = 0.3; // relative to the diagonal, for both
  const Remeshed seg = remesh(torus, {{"metric", "seg"},
                                      {"seg_weights", {w}},
                                      {"vertices", 1500},
                                      {"max_anisotropy", 6},
                                      {"hausdorff_samples", 0}});
  const Remeshed iso = remesh(torus, {{"metric", "isophotic"},
                                      {"isophotic_scale", w},
                                      {"vertices", 1500},
                                      {"max_anisotropy", 6},
                                      {"hausdorff_samples", 0}});
  const Remeshed arc = remesh(torus, {{"metric", "euclidean"}, {"vertices", 1500}, {"hausdorff_samples", 0}});
  ASSERT_TRUE(seg.report.is_object() && iso.report.is_object() && arc.report.is_object());
  expect_same_topology(seg, torus);
  EXPECT_EQ(seg.report["seg"]["dimension"], 6);
  const double fs = outer_fraction(seg.mesh), fi = outer_fraction(iso.mesh), fe = outer_fraction(arc.mesh);
  EXPECT_NEAR(fs, fi, 0.02) << "seg " << fs << " isophotic " << fi;
  EXPECT_GT(fe - fs, 0.04) << "seg " << fs << " arc length " << fe;
  EXPECT_NEAR(fe, (std::numbers::pi + 0.8) / (2 * std::numbers::pi), 0.02); // the outer half's share of area
}

// On a cylinder the curvature tensor is 1/r + delta around and delta along the axis: with its
// anisotropy allowed, cells and their dual's triangles stretch along the axis. The report says
// that no Euclidean angle bound holds there, and gives the aspect ratios reached.
TEST(RemeshEnet, AnAnisotropicRemeshOfACylinderAlignsItsLongEdgesWithTheAxis) {
  const Mesh cylinder = test::to_mesh(test::cylinder(1, 4, 96, 96));
  auto along_axis = [](const Mesh& m) {
    const std::vector<double> x = m.positions();
    const std::vector<uint32_t> t = m.triangles();
    size_t aligned = 0;
    for (size_t f = 0; f < t.size() / 3; ++f) {
      double best = -1, dz = 0;
      for (int j = 0; j < 3; ++j) {
        const uint32_t a = t[3 * f + j], b = t[3 * f + (j + 1) % 3];
        double e[3], l = 0;
        for (int k = 0; k < 3; ++k)
          e[k] = x[3 * b + k] - x[3 * a + k], l += e[k] * e[k];
        if (l > best) best = l, dz = std::abs(e[2]) / std::sqrt(l);
      }
      aligned += dz > std::cos(30 * std::numbers::pi / 180); // the longest edge within 30 degrees of z
    }
    return double(aligned) / double(t.size() / 3);
  };
  const Remeshed aniso = remesh(
      cylinder,
      {{"metric", "anisotropic"}, {"max_anisotropy", 4}, {"vertices", 1500}, {"hausdorff_samples", 0}});
  const Remeshed iso =
      remesh(cylinder,
             {{"metric", "curvature"}, {"max_anisotropy", 1}, {"vertices", 1500}, {"hausdorff_samples", 0}});
  ASSERT_TRUE(aniso.report.is_object() && iso.report.is_object());
  expect_same_topology(aniso, cylinder);
  const double a = along_axis(aniso.mesh), i = along_axis(iso.mesh);
  EXPECT_GT(a, 0.6) << "anisotropic " << a;
  EXPECT_LT(i, 0.5) << "isotropic " << i;
  EXPECT_GT(aniso.report["aspect_ratio"]["mean"].get<double>(),
            iso.report["aspect_ratio"]["mean"].get<double>() + 0.3);
  EXPECT_EQ(aniso.report["angle_bound"]["euclidean"], "none");
  EXPECT_EQ(iso.report["angle_bound"]["euclidean"], 20.0);
  EXPECT_EQ(aniso.report["max_anisotropy"], 4.0);
}
