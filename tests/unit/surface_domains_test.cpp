// surface.mesh on its other domains: user expressions, 3D images (NRRD, OpenVDB) of a torus,
// point sets sampled from a torus (oriented, unoriented, with 10 percent outliers), and
// sizing fields. Every answer is checked against the analytic torus or sphere.
#include "noisy_samples.hpp"
#include "shape_mesh.hpp"
#include "test_engine.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
// OpenVDB's headers need default visibility: with -fvisibility=hidden, initialize() crashes
// registering its grid types (measured with Debian's OpenVDB 10).
#pragma GCC visibility push(default)
#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#pragma GCC visibility pop

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace delone;

namespace {

using test::engine;

struct Meshed {
  Mesh mesh{nullptr};
  nlohmann::json report, topology;
};

Meshed run_surface(const nlohmann::json& params, std::vector<const Mesh*> inputs = {},
                   double angle_floor = 30) {
  Meshed m;
  RunResult r = engine().run("surface.mesh", params.dump(), inputs);
  EXPECT_EQ(r.status, DELONE_OK) << r.message;
  if (r.status != DELONE_OK) return m;
  m.report = nlohmann::json::parse(r.report_json)["surface"];
  m.mesh = std::move(r.output);
  RunResult q = engine().run("measure.quality", "{}", {&m.mesh});
  m.topology = nlohmann::json::parse(q.report_json)["topology"];
  EXPECT_EQ(m.topology["closed"], true);
  EXPECT_EQ(m.topology["manifold"], true);
  EXPECT_EQ(m.topology["consistently_oriented"], true);
  EXPECT_EQ(m.report["converged"], true);
  EXPECT_GE(m.report["min_angle"].get<double>(), angle_floor - 1e-9);
  return m;
}

// Signed distance to the torus R = 1, r = 0.4 around z.
double torus_distance(double x, double y, double z) {
  const double q = std::sqrt(x * x + y * y) - 1.0;
  return std::sqrt(q * q + z * z) - 0.4;
}

// The largest |signed distance to the torus - offset| over the output's vertices.
double worst_vertex_error(const Mesh& m, double offset = 0) {
  const std::vector<double> p = m.positions();
  double worst = 0;
  for (size_t i = 0; i < p.size(); i += 3)
    worst = std::max(worst, std::abs(std::abs(torus_distance(p[i], p[i + 1], p[i + 2])) - offset));
  return worst;
}

// The two-sided Hausdorff distance (measure.hausdorff) to a fine mesh of the torus whose
// vertices lie on it; the mesh's own chords are within 0.0004 of the torus.
double hausdorff_to_torus(const Mesh& m, double offset = 0) {
  const Mesh torus = test::to_mesh(test::torus(1.0, 0.4 + offset, 512, 256));
  RunResult h = engine().run("measure.hausdorff", R"({"samples": 100000})", {&m, &torus});
  EXPECT_EQ(h.status, DELONE_OK) << h.message;
  return nlohmann::json::parse(h.report_json)["hausdorff"]["max"].get<double>();
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("delone_surface_" + name)).string();
}

// --- expressions -------------------------------------------------------------------------

TEST(Expression, TorusExpressionIsMeshedOnTheTorus) {
  const Meshed m = run_surface({{"domain", "implicit"},
                                {"expression", "(sqrt(x^2 + y^2) - 1)^2 + z^2 - 0.16"},
                                {"bounding_radius", 1.8}});
  EXPECT_EQ(m.topology["genus"], 1);
  EXPECT_EQ(m.topology["components"], 1);
  // Every vertex is an oracle hit, bisected to 1e-12 of the ball: on the surface.
  EXPECT_LE(worst_vertex_error(m.mesh), 1e-9);
  EXPECT_LE(m.report["max_distance_to_surface"].get<double>(),
            2.5 * m.report["distance_bound"].get<double>());
  EXPECT_EQ(m.report["surface"], "expression '(sqrt(x^2 + y^2) - 1)^2 + z^2 - 0.16'");
}

// A hollow ball (inside: 0.5 < |x| < 1): its outer wall faces away from the centre and its
// inner wall towards it, out of the solid into the cavity, on every triangle (a signed
// volume per component would turn the inner wall the wrong way).
TEST(Expression, HollowBallWallsFaceOutOfTheSolid) {
  const Meshed m = run_surface({{"domain", "implicit"},
                                {"expression", "(sqrt(x^2 + y^2 + z^2) - 1) * (sqrt(x^2 + y^2 + z^2) - 0.5)"},
                                {"bounding_radius", 1.5},
                                {"size", 0.03}});
  EXPECT_EQ(m.topology["components"], 2);
  const std::vector<double> p = m.mesh.positions();
  const std::vector<uint32_t> t = m.mesh.triangles();
  size_t outer = 0, inner = 0, wrong = 0;
  for (size_t f = 0; f < t.size(); f += 3) {
    double a[3], b[3], c[3], centroid[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = p[3 * t[f] + k], b[k] = p[3 * t[f + 1] + k], c[k] = p[3 * t[f + 2] + k];
      centroid[k] = (a[k] + b[k] + c[k]) / 3;
    }
    const double n[3] = {(b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
                         (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
                         (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])};
    const double radial = n[0] * centroid[0] + n[1] * centroid[1] + n[2] * centroid[2];
    const bool is_outer = std::hypot(centroid[0], centroid[1], centroid[2]) > 0.75;
    (is_outer ? outer : inner) += 1;
    if (is_outer != (radial > 0)) ++wrong;
  }
  EXPECT_GT(outer, 100u);
  EXPECT_GT(inner, 100u);
  EXPECT_EQ(wrong, 0u);
}
TEST(Expression, ErrorsNameTheExpression) {
  RunResult r = engine().run("surface.mesh", R"({"domain": "implicit", "expression": "x^2 + (y"})", {});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message, "parameter 'expression' of 'surface.mesh': Missing parenthesis in 'x^2 + (y'");
  r = engine().run("surface.mesh", R"({"domain": "implicit", "expression": "x^2 + w"})", {});
  EXPECT_EQ(
      r.message,
      "parameter 'expression' of 'surface.mesh': Unexpected token \"w\" found at position 6. in 'x^2 + w'");
  r = engine().run("surface.mesh", R"({"domain": "implicit", "expression": "x^2 + y^2 + z^2 + 1"})", {});
  EXPECT_EQ(r.status, DELONE_ERROR_OPERATION_FAILED);
  EXPECT_EQ(r.message,
            "surface.mesh found no surface: the expression 'x^2 + y^2 + z^2 + 1' does not change sign "
            "in its bounding ball (centre [0.0,0.0,0.0], radius 2.0)");
  r = engine().run("surface.mesh", R"({"domain": "implicit", "size_expression": "0.1 +"})", {});
  EXPECT_EQ(r.message,
            "parameter 'size_expression' of 'surface.mesh': Unexpected end of expression at position 6 in "
            "'0.1 +'");
}

// --- sizing fields -----------------------------------------------------------------------

// Balls above z = 0 at most 0.04, below only the global bound: the upper half is much denser.
TEST(Sizing, ExpressionFieldRefinesWhereItIsSmall) {
  const Meshed m = run_surface({{"domain", "implicit"},
                                {"surface", "sphere"},
                                {"size", 0.2},
                                {"distance", 0.05},
                                {"size_expression", "z > 0 ? 0.04 : 10"}});
  EXPECT_LE(m.report["max_ball_radius_over_local_size"].get<double>(), 1.0);
  const std::vector<double> p = m.mesh.positions();
  size_t upper = 0, lower = 0;
  for (size_t i = 2; i < p.size(); i += 3)
    if (p[i] > 0.05)
      ++upper;
    else if (p[i] < -0.05)
      ++lower;
  EXPECT_GT(upper, 4 * lower) << upper << " above, " << lower << " below";
}

TEST(Sizing, MeshAttributeFieldRefinesWhereItIsSmall) {
  const test::Shape s = test::icosphere(1.0, 4);
  Mesh input = test::to_mesh(s);
  std::vector<float> size(s.positions.size() / 3);
  for (size_t i = 0; i < size.size(); ++i)
    size[i] = s.positions[3 * i] > 0 ? 0.04f : 1.0f;
  input.set_attribute("_SIZE", DELONE_DOMAIN_VERTEX, 1, size);
  // A mesh domain exempts balls under a tenth of the local size from the angle bound (the
  // input's own edges would make it cascade), so no angle floor here.
  const Meshed m = run_surface({{"size", 0.2}, {"distance", 0.05}, {"size_attribute", "_SIZE"}}, {&input}, 0);
  EXPECT_EQ(m.topology["genus"], 0);
  EXPECT_LE(m.report["max_ball_radius_over_local_size"].get<double>(), 1.0);
  const std::vector<double> p = m.mesh.positions();
  size_t right = 0, left = 0;
  for (size_t i = 0; i < p.size(); i += 3)
    if (p[i] > 0.1)
      ++right;
    else if (p[i] < -0.1)
      ++left;
  EXPECT_GT(right, 4 * left) << right << " right, " << left << " left";

  RunResult r = engine().run("surface.mesh", R"({"size_attribute": "_MISSING"})", {&input});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message,
            "parameter 'size_attribute' of 'surface.mesh': the input has no per-vertex float attribute "
            "'_MISSING' with one component");
  size[7] = -1;
  input.set_attribute("_SIZE", DELONE_DOMAIN_VERTEX, 1, size);
  r = engine().run("surface.mesh", R"({"size_attribute": "_SIZE"})", {&input});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message,
            "sizing attribute '_SIZE' is -1.000000 at vertex 7; sizes must be positive and finite");
}

// --- 3D images ---------------------------------------------------------------------------

// The torus's signed distance on a 72 x 72 x 24 grid over [-1.6, 1.6]^2 x [-0.55, 0.55]
// (node-centred, spacing h), x fastest, as a raw little-endian float NRRD.
constexpr int kNx = 72, kNy = 72, kNz = 26;
constexpr double kLo[3] = {-1.6, -1.6, -0.6};
constexpr double kH = 3.2 / (kNx - 1);

void write_torus_nrrd(const std::string& path, bool negate, size_t truncate_to = 0) {
  std::vector<float> v;
  for (int k = 0; k < kNz; ++k)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const double d = torus_distance(kLo[0] + kH * i, kLo[1] + kH * j, kLo[2] + kH * k);
        v.push_back(float(negate ? -d : d));
      }
  std::ofstream out(path, std::ios::binary);
  char header[512];
  std::snprintf(header, sizeof header,
                "NRRD0004\ntype: float\ndimension: 3\nspace dimension: 3\nsizes: %d %d %d\n"
                "space directions: (%.17g,0,0) (0,%.17g,0) (0,0,%.17g)\nspace origin: (%.17g,%.17g,%.17g)\n"
                "encoding: raw\nendian: little\n\n",
                kNx, kNy, kNz, kH, kH, kH, kLo[0], kLo[1], kLo[2]);
  out << header;
  const size_t bytes = truncate_to ? truncate_to : v.size() * sizeof(float);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(bytes));
}

// Trilinear interpolation of a distance sampled at spacing h errs by at most h^2 / 8 times
// the distance's second derivative (1 / (0.4 - 0) across the tube at worst): well under h / 4.
TEST(Image, NrrdSignedDistanceOfATorus) {
  const std::string path = temp_path("torus.nrrd");
  write_torus_nrrd(path, false);
  const Meshed m = run_surface({{"domain", "image"}, {"image", path}, {"inside", "below"}});
  EXPECT_EQ(m.topology["genus"], 1);
  EXPECT_EQ(m.topology["components"], 1);
  EXPECT_LE(worst_vertex_error(m.mesh), 0.25 * kH);
  // Both ways: facets within the distance criterion's reach (2.5 x its bound, as for the
  // analytic surfaces) plus the interpolation error.
  EXPECT_LE(hausdorff_to_torus(m.mesh), 2.5 * m.report["distance_bound"].get<double>() + 0.25 * kH);
  // The same surface as a density (inside above the iso value), the default for NRRD.
  write_torus_nrrd(path, true);
  const Meshed d = run_surface({{"domain", "image"}, {"image", path}});
  EXPECT_EQ(d.topology["genus"], 1);
  EXPECT_LE(worst_vertex_error(d.mesh), 0.25 * kH);
  // An iso value is an offset: the 0.1 level of the distance is the torus of tube radius 0.5.
  const Meshed o = run_surface({{"domain", "image"}, {"image", path}, {"iso", -0.1}});
  EXPECT_LE(worst_vertex_error(o.mesh, 0.1), 0.25 * kH);
  std::filesystem::remove(path);
}

TEST(Image, BadImagesAreRefusedWithTheReason) {
  const std::string path = temp_path("truncated.nrrd");
  write_torus_nrrd(path, false, 1000);
  RunResult r = engine().run("surface.mesh", nlohmann::json{{"domain", "image"}, {"image", path}}.dump(), {});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message, "cannot read the 3D image '" + path +
                           "': fread got only 250 4-sized things, not 134784 (0.185482% of expected)");
  std::ofstream(path) << "NRRD0004\ntype: float\ndimension: 2\nsizes: 2 2\nencoding: ascii\n\n1 2 3 4\n";
  r = engine().run("surface.mesh", nlohmann::json{{"domain", "image"}, {"image", path}}.dump(), {});
  EXPECT_EQ(r.message, "cannot read the 3D image '" + path + "': it has 2 dimensions, not 3");
  std::filesystem::remove(path);
  r = engine().run("surface.mesh", R"({"domain": "image", "image": "/nonexistent/volume.vdb"})", {});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message, "cannot read the 3D image '/nonexistent/volume.vdb': IoError: could not open file "
                       "/nonexistent/volume.vdb");
  r = engine().run("surface.mesh", R"({"domain": "image", "image": "volume.png"})", {});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message,
            "parameter 'image' of 'surface.mesh': 'volume.png' is not a .nrrd, .nhdr or .vdb file");
  r = engine().run("surface.mesh", R"({"domain": "image"})", {});
  EXPECT_EQ(r.message,
            "surface.mesh with domain 'image' needs the parameter 'image' (a .nrrd, .nhdr or .vdb file)");
}

// A narrow-band level set of the torus, as Blender and Houdini write them (interior tiles
// flood-filled negative), voxel size h.
TEST(Image, OpenVdbLevelSetOfATorus) {
  openvdb::initialize();
  const double h = 0.04;
  auto grid = openvdb::FloatGrid::create(float(3 * h));
  grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName("torus");
  auto acc = grid->getAccessor();
  for (int i = -40; i <= 40; ++i)
    for (int j = -40; j <= 40; ++j)
      for (int k = -15; k <= 15; ++k) {
        const double d = torus_distance(h * i, h * j, h * k);
        if (std::abs(d) < 3 * h) acc.setValue(openvdb::Coord(i, j, k), float(d));
      }
  openvdb::tools::signedFloodFill(grid->tree());
  const std::string path = temp_path("torus.vdb");
  openvdb::io::File(path).write({grid});
  const Meshed m = run_surface({{"domain", "image"}, {"image", path}});
  EXPECT_EQ(m.topology["genus"], 1);
  EXPECT_EQ(m.topology["components"], 1);
  EXPECT_EQ(m.report["surface"], "OpenVDB grid 'torus' of " + path);
  EXPECT_LE(worst_vertex_error(m.mesh), 0.25 * h);
  EXPECT_LE(hausdorff_to_torus(m.mesh), 2.5 * m.report["distance_bound"].get<double>() + 0.25 * h);
  RunResult r = engine().run(
      "surface.mesh", nlohmann::json{{"domain", "image"}, {"image", path}, {"grid", "density"}}.dump(), {});
  EXPECT_EQ(r.message, "cannot read the 3D image '" + path + "': it has no grid named 'density'");
  std::filesystem::remove(path);
}

// --- point sets --------------------------------------------------------------------------

Mesh torus_points(size_t count, double outliers, bool with_normals) {
  const test::Shape t = test::torus(1.0, 0.4, 96, 48);
  const test::PointSample s =
      test::sample_points(t.positions, t.triangles, t.normals, count, 0.0, outliers, 7);
  Mesh m;
  m.set_positions(s.xyz);
  if (with_normals) m.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, s.normals);
  return m;
}

// The interpolant passes through the samples and follows their tangent planes: the output
// stays within a few sample spacings (about 0.028 here) of the torus.
TEST(Points, OrientedSampleOfATorus) {
  const Mesh points = torus_points(8000, 0, true);
  const Meshed m = run_surface({{"domain", "points"}, {"distance", 0.01}}, {&points});
  EXPECT_EQ(m.topology["genus"], 1);
  EXPECT_EQ(m.topology["components"], 1);
  EXPECT_EQ(m.report["normals"], "input");
  EXPECT_LE(worst_vertex_error(m.mesh), 0.02);
  EXPECT_LE(hausdorff_to_torus(m.mesh), 2.5 * m.report["distance_bound"].get<double>() + 0.02);
}

TEST(Points, UnorientedSampleGetsEstimatedNormals) {
  const Mesh points = torus_points(8000, 0, false);
  const Meshed m = run_surface({{"domain", "points"}, {"distance", 0.01}}, {&points});
  EXPECT_EQ(m.topology["genus"], 1);
  EXPECT_EQ(m.topology["components"], 1);
  EXPECT_EQ(m.report["normals"]["unoriented"], 0);
  EXPECT_LE(worst_vertex_error(m.mesh), 0.02);
  EXPECT_LE(hausdorff_to_torus(m.mesh), 2.5 * m.report["distance_bound"].get<double>() + 0.02);
}

// 10 percent of the points replaced by outliers uniform in the bounding box: the level set of
// the distance to the measure is the boundary of a tube around the torus, two tori (Euler
// characteristic 0 each) at the level's distance on either side, and no component around an
// outlier.
TEST(Points, DistanceToMeasureIgnoresOutliers) {
  const Mesh points = torus_points(20000, 0.1, false);
  const Meshed m =
      run_surface({{"domain", "points"}, {"method", "distance_to_measure"}, {"distance", 0.01}}, {&points});
  EXPECT_EQ(m.topology["components"], 2);
  EXPECT_EQ(m.topology["euler_characteristic"], 0);
  const double level = m.report["level"];
  EXPECT_GT(level, 0.02);
  EXPECT_LT(level, 0.3);
  // The offset of a sampled surface lies near the offset of the surface: at distance t from a
  // densely sampled plane the distance to the measure is about sqrt(t^2 + c^2), c its value on
  // the plane (half the level by the default), so the sheets lie at about 0.87 level; with the
  // tube's curvature and the outliers, every vertex within a third of the level of that.
  EXPECT_LE(worst_vertex_error(m.mesh, 0.87 * level), level / 3);
}

TEST(Points, TooFewPointsAreRefused) {
  Mesh three;
  three.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  RunResult r = engine().run("surface.mesh", R"({"domain": "points"})", {&three});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message, "surface.mesh with domain 'points' needs a point set of at least 4 points as input");
}

// Flat sets bound no solid and end at once; a tiny set in general position ends by its
// refinement's limits with a message that says why, and writes nothing.
TEST(Points, FlatAndTinyPointSetsEndWithTheReason) {
  Mesh plane, line, cube;
  plane.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0.5, 0.5, 0});
  line.set_positions({0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4, 0, 0});
  cube.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 1, 0, 1, 0, 1, 1, 1, 1, 1});
  RunResult r = engine().run("surface.mesh", R"({"domain": "points"})", {&plane});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(
      r.message,
      "surface.mesh with domain 'points': the 5 input points lie in a plane; they bound no closed surface");
  r = engine().run("surface.mesh", R"({"domain": "points"})", {&line});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message,
            "surface.mesh with domain 'points': the 5 input points lie on a line; they bound no surface");
  r = engine().run("surface.mesh", R"({"domain": "points"})", {&cube});
  EXPECT_EQ(r.status, DELONE_ERROR_OPERATION_FAILED);
  EXPECT_NE(r.message.find("the implicit surface of 8 points need not be closed"), std::string::npos)
      << r.message;
  EXPECT_FALSE(r.has_output);
}

} // namespace
