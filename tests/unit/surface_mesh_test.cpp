// surface.mesh: restricted Delaunay refinement on implicit surfaces with known topology and
// on real closed meshes; the guarantees of paper 000 Theorem 7.2 and Exercise 7.12 checked
// independently with measure.quality and measure.hausdorff.
#include "progress_recorder.hpp"
#include "shape_mesh.hpp"
#include "test_engine.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace delone;

namespace {

using test::engine;

struct Meshed {
  Mesh mesh{nullptr};
  nlohmann::json report, quality;
};

Meshed mesh_surface(const std::string& params, std::vector<const Mesh*> inputs) {
  Meshed m;
  RunResult r = engine().run("surface.mesh", params, inputs);
  EXPECT_EQ(r.status, DELONE_OK) << r.message;
  if (r.status != DELONE_OK) return m;
  m.report = nlohmann::json::parse(r.report_json)["surface"];
  m.mesh = std::move(r.output);
  RunResult q = engine().run("measure.quality", "{}", {&m.mesh});
  m.quality = nlohmann::json::parse(q.report_json);
  return m;
}

void expect_closed_manifold(const Meshed& m, int genus) {
  const auto& t = m.quality["topology"];
  EXPECT_EQ(t["closed"], true);
  EXPECT_EQ(t["manifold"], true);
  EXPECT_EQ(t["consistently_oriented"], true);
  EXPECT_EQ(t["components"], 1);
  EXPECT_EQ(t["genus"], genus);
  EXPECT_EQ(m.report["converged"], true);
}

struct ImplicitCase {
  const char* surface;
  int genus;
};

class Implicit : public ::testing::TestWithParam<ImplicitCase> {};

TEST_P(Implicit, ClosedManifoldOfTheRightGenusWithTheAngleBound) {
  const auto c = GetParam();
  const Meshed m = mesh_surface(nlohmann::json{{"domain", "implicit"}, {"surface", c.surface}}.dump(), {});
  expect_closed_manifold(m, c.genus);
  // Every facet angle at least the bound (measured independently of the refinement).
  EXPECT_GE(m.quality["quality"]["min_angle"].get<double>(), 30.0 - 1e-9);
  EXPECT_LE(m.report["max_ball_radius"].get<double>(), m.report["size_bound"].get<double>());
  EXPECT_LE(m.report["max_centre_distance"].get<double>(), m.report["distance_bound"].get<double>());
  // The distance criterion bounds each surface ball centre's distance to its facet's
  // circumcentre; the whole facet stays within 2.5 times that of the surface (first-order |f|/|grad f|;
  // measured: 0.7x sphere, 1.3x torus, 2.0x genus3).
  EXPECT_LE(m.report["max_distance_to_surface"].get<double>(),
            2.5 * m.report["distance_bound"].get<double>());
}

INSTANTIATE_TEST_SUITE_P(Surfaces, Implicit,
                         ::testing::Values(ImplicitCase{"sphere", 0}, ImplicitCase{"torus", 1},
                                           ImplicitCase{"ellipsoid", 0}, ImplicitCase{"genus3", 3},
                                           ImplicitCase{"trefoil", 1}),
                         [](const auto& info) { return std::string(info.param.surface); });

TEST(Implicit, FinerBoundsGiveMoreVerticesAndSmallerBalls) {
  const Meshed coarse = mesh_surface(R"({"domain": "implicit", "surface": "torus", "size": 0.05})", {});
  const Meshed fine = mesh_surface(R"({"domain": "implicit", "surface": "torus", "size": 0.02})", {});
  EXPECT_GT(fine.report["vertices"].get<int>(), 3 * coarse.report["vertices"].get<int>());
  EXPECT_LE(fine.report["max_ball_radius"].get<double>(), fine.report["size_bound"].get<double>());
  expect_closed_manifold(fine, 1);
}

class MeshDomain : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(MeshDomain, RealMeshesKeepTheirTopologyAndStayClose) {
  const auto [name, genus] = GetParam();
  const Mesh input = Mesh::read(test::mesh_path(name));
  const Meshed m = mesh_surface(R"({"size": 0.02, "distance": 0.002})", {&input});
  expect_closed_manifold(m, genus);
  // Every facet meets the angle bound (no facet is exempt, creases included), as
  // measure.quality sees it.
  EXPECT_GE(m.quality["quality"]["min_angle"].get<double>(), 30.0 - 1e-9);
  EXPECT_NEAR(m.quality["quality"]["min_angle"].get<double>(), m.report["min_angle"].get<double>(), 1e-6);
  // Hausdorff distance both ways, measured by measure.hausdorff: within the size bound (the
  // Frechet bound of Theorem 7.2 is phi0 rch(S); the ball radius is the practical proxy).
  RunResult h = engine().run("measure.hausdorff", R"({"samples": 100000})", {&m.mesh, &input});
  ASSERT_EQ(h.status, DELONE_OK) << h.message;
  const auto hd = nlohmann::json::parse(h.report_json)["hausdorff"];
  EXPECT_LE(hd["max"].get<double>(), m.report["size_bound"].get<double>());
  // The report's own distance to the input is measure.hausdorff's (same sampling size, other
  // samples: within 25 percent).
  EXPECT_NEAR(m.report["hausdorff"]["max"].get<double>(), hd["max"].get<double>(),
              0.25 * hd["max"].get<double>());
}

// fandisk has sharp creases; without protection they are sampled, not followed, so the
// output is a closed manifold of the right genus whose creases are rounded within the bounds.
INSTANTIATE_TEST_SUITE_P(Cgal, MeshDomain,
                         ::testing::Values(std::make_pair("armadillo.off", 0),
                                           std::make_pair("elephant.off", 3), std::make_pair("knot1.off", 1),
                                           std::make_pair("fandisk.off", 0)),
                         [](const auto& info) {
                           std::string n = info.param.first;
                           return n.substr(0, n.find('.'));
                         });

// Sizes below the input's edge lengths put many samples on one flat input triangle, whose
// Delaunay cells are nearly flat with circumcentres far away: the dual edges must be clipped
// without losing their digits, or the restricted surface gets holes and the manifold phase
// cascades (it did, on elephant at this size), and crossings of dual segments between two
// such far circumcentres must be checked for an empty ball (knot1 kept facets whose centre
// was already a vertex).
class MeshDomainFine : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(MeshDomainFine, SizesBelowTheInputsEdgeLengthsConverge) {
  const auto [name, genus] = GetParam();
  const Mesh input = Mesh::read(test::mesh_path(name));
  const Meshed m = mesh_surface(R"({"size": 0.005, "distance": 0.0005})", {&input});
  expect_closed_manifold(m, genus);
  EXPECT_LE(m.report["manifold_steps"].get<int>(), 10);
  EXPECT_EQ(m.report["bad_facets"], 0);
  EXPECT_GE(m.quality["quality"]["min_angle"].get<double>(), 30.0 - 1e-9);
  EXPECT_LE(m.report["max_ball_radius"].get<double>(), m.report["size_bound"].get<double>());
}

INSTANTIATE_TEST_SUITE_P(Cgal, MeshDomainFine,
                         ::testing::Values(std::make_pair("elephant.off", 3), std::make_pair("knot1.off", 1)),
                         [](const auto& info) {
                           std::string n = info.param.first;
                           return n.substr(0, n.find('.'));
                         });

// A mesh with fewer vertices than the initial sample needs: a tetrahedron's four vertices
// make one Delaunay cell whose dual rays all miss it ("found no restricted facet" until the
// initial points took the triangles' centroids too). Every output vertex lies on the
// tetrahedron (on one of its four planes, inside the unit corner).
TEST(MeshDomain, FewVertexMeshesAreMeshed) {
  Mesh tet;
  tet.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1});
  tet.set_triangles({0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3});
  const Meshed m = mesh_surface(R"({"size": 0.05})", {&tet});
  expect_closed_manifold(m, 0);
  EXPECT_GT(m.quality["quality"]["vertices"].get<int>(), 100);
  const std::vector<double> p = m.mesh.positions();
  for (size_t i = 0; i < p.size(); i += 3) {
    const double x = p[i], y = p[i + 1], z = p[i + 2];
    const double plane = std::min({std::abs(x), std::abs(y), std::abs(z), std::abs(x + y + z - 1)});
    EXPECT_LE(plane, 1e-9) << x << " " << y << " " << z;
    EXPECT_TRUE(x >= -1e-9 && y >= -1e-9 && z >= -1e-9 && x + y + z <= 1 + 1e-9);
  }
}

// An axis-aligned box as 12 outward triangles.
void add_box(std::vector<double>& xyz, std::vector<uint32_t>& tris, const double lo[3], const double hi[3]) {
  const uint32_t base = uint32_t(xyz.size() / 3);
  for (int i = 0; i < 8; ++i)
    xyz.insert(xyz.end(), {i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]});
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads)
    tris.insert(tris.end(), {base + q[0], base + q[1], base + q[2], base + q[0], base + q[2], base + q[3]});
}

// CGAL's tet-shuffled: faces x = 0, z = 0 and x = y, a 45-degree wedge along the z axis.
// Aligned with the axes, the manifold phase gave up with 11,587 boundary edges on the x = y
// face; the rerun in the turned frame converges. Every output vertex lies on one of the four
// planes, within the tetrahedron.
TEST(MeshDomain, AnAxisAlignedWedgeConvergesInTheTurnedFrame) {
  Mesh tet;
  tet.set_positions({0, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1});
  tet.set_triangles({0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2});
  const Meshed m = mesh_surface(R"({"angle": 30, "size": 0.01, "distance": 0.001})", {&tet});
  expect_closed_manifold(m, 0);
  EXPECT_EQ(m.report["guarantees_hold"], true);
  EXPECT_EQ(m.report["frame"], "turned");
  EXPECT_GE(m.quality["quality"]["min_angle"].get<double>(), 30.0 - 1e-9);
  const std::vector<double> p = m.mesh.positions();
  for (size_t i = 0; i < p.size(); i += 3) {
    const double x = p[i], y = p[i + 1], z = p[i + 2];
    const double plane = std::min(
        {std::abs(x), std::abs(z), std::abs(x - y) / std::sqrt(2.0), std::abs(y + z - 1) / std::sqrt(2.0)});
    ASSERT_LE(plane, 1e-9) << x << " " << y << " " << z;
    ASSERT_TRUE(x >= -1e-9 && z >= -1e-9 && y >= x - 1e-9 && y + z <= 1 + 1e-9);
  }
  // A box stays in the aligned frame (its flat faces are cheaper there).
  std::vector<double> xyz;
  std::vector<uint32_t> tris;
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 2, 3};
  add_box(xyz, tris, lo, hi);
  Mesh box;
  box.set_positions(xyz);
  box.set_triangles(tris);
  EXPECT_EQ(mesh_surface(R"({"size": 0.02, "distance": 0.002})", {&box}).report["frame"], "aligned");
}

// Two boxes pushed into each other (a CAD export's touching parts, an animal's leg in its
// body): the input intersects itself. Its solid is the union, a box with a bar sticking out
// (volume 8 + 1); the inside test's winding number finds it where the parity of crossings
// would hollow out the overlap and leave non-manifold curves where the walls cross. The
// faces are axis-aligned, the case the nudge of the ball centres is for.
TEST(MeshDomain, OverlappingPartsAreMeshedAsTheirUnion) {
  std::vector<double> xyz;
  std::vector<uint32_t> tris;
  const double a_lo[3] = {0, 0, 0}, a_hi[3] = {2, 2, 2}, b_lo[3] = {1, 0.5, 0.5}, b_hi[3] = {3, 1.5, 1.5};
  add_box(xyz, tris, a_lo, a_hi);
  add_box(xyz, tris, b_lo, b_hi);
  Mesh boxes;
  boxes.set_positions(xyz);
  boxes.set_triangles(tris);
  const Meshed m = mesh_surface(R"({"size": 0.01, "distance": 0.001})", {&boxes});
  expect_closed_manifold(m, 0);
  EXPECT_EQ(m.report["guarantees_hold"], true);
  EXPECT_GE(m.quality["quality"]["min_angle"].get<double>(), 30.0 - 1e-9);
  EXPECT_NEAR(m.quality["quality"]["volume"].get<double>(), 9.0, 0.09);
}

// CGAL's corner.off, an L-shaped block with integer coordinates: before the nudge, ball
// centres on the midpoints of right triangles put samples on lines of its faces, and the
// manifold phase cascaded to 50k points without closing.
TEST(MeshDomain, AxisAlignedBlockConvergesClosed) {
  const Mesh input = Mesh::read(test::mesh_path("corner.off"));
  const Meshed m = mesh_surface(R"({"angle": 30, "size": 0.01, "distance": 0.001})", {&input});
  expect_closed_manifold(m, 0);
  EXPECT_GE(m.quality["quality"]["min_angle"].get<double>(), 30.0 - 1e-9);
  EXPECT_LT(m.quality["quality"]["vertices"].get<int>(), 30000);
}

// The input's creases, found here on their own: edges whose faces' normals differ by more
// than 60 degrees, as segments (6 coordinates each).
std::vector<double> crease_segments(const Mesh& m, double degrees) {
  const std::vector<double> p = m.positions();
  const std::vector<uint32_t> t = m.triangles();
  auto normal = [&](size_t f) {
    double a[3], b[3], n[3];
    for (int k = 0; k < 3; ++k)
      a[k] = p[3 * t[3 * f + 1] + k] - p[3 * t[3 * f] + k],
      b[k] = p[3 * t[3 * f + 2] + k] - p[3 * t[3 * f] + k];
    n[0] = a[1] * b[2] - a[2] * b[1], n[1] = a[2] * b[0] - a[0] * b[2], n[2] = a[0] * b[1] - a[1] * b[0];
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    return std::array<double, 3>{n[0] / l, n[1] / l, n[2] / l};
  };
  std::map<std::pair<uint32_t, uint32_t>, std::vector<size_t>> faces;
  for (size_t f = 0; f < t.size() / 3; ++f)
    for (int k = 0; k < 3; ++k)
      faces[std::minmax(t[3 * f + k], t[3 * f + (k + 1) % 3])].push_back(f);
  std::vector<double> out;
  for (const auto& [e, fs] : faces) {
    if (fs.size() != 2) continue;
    const auto n0 = normal(fs[0]), n1 = normal(fs[1]);
    if (n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2] < std::cos(degrees * M_PI / 180))
      out.insert(out.end(), {p[3 * e.first], p[3 * e.first + 1], p[3 * e.first + 2], p[3 * e.second],
                             p[3 * e.second + 1], p[3 * e.second + 2]});
  }
  return out;
}

double point_segment_distance(const double* x, const double* s) {
  double d[3], w[3], dd = 0, dw = 0;
  for (int k = 0; k < 3; ++k)
    d[k] = s[3 + k] - s[k], w[k] = x[k] - s[k], dd += d[k] * d[k], dw += d[k] * w[k];
  const double t = dd > 0 ? std::clamp(dw / dd, 0.0, 1.0) : 0.0;
  double r = 0;
  for (int k = 0; k < 3; ++k)
    r += (w[k] - t * d[k]) * (w[k] - t * d[k]);
  return std::sqrt(r);
}

// fandisk's creases and corners are protected: output edges run along all of them (issue 18),
// and the angle bound holds on every facet, next to them too.
TEST(MeshDomain, FandiskCreasesAreCoveredByOutputEdges) {
  const Mesh input = Mesh::read(test::mesh_path("fandisk.off"));
  const std::vector<double> creases = crease_segments(input, 60);
  double crease_length = 0;
  for (size_t i = 0; i < creases.size(); i += 6)
    crease_length += std::hypot(creases[i + 3] - creases[i], creases[i + 4] - creases[i + 1],
                                creases[i + 5] - creases[i + 2]);
  ASSERT_GT(creases.size(), 6u * 100);
  const Meshed m =
      mesh_surface(R"({"angle": 30, "size": 0.01, "distance": 0.001, "feature_angle": 60})", {&input});
  expect_closed_manifold(m, 0);
  EXPECT_GE(m.quality["quality"]["min_angle"].get<double>(), 30.0 - 1e-9);
  EXPECT_GT(m.report["features"]["curves"].get<int>(), 10);
  const std::vector<double> p = m.mesh.positions();
  const std::vector<uint32_t> t = m.mesh.triangles();
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < p.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], p[i]), hi[i % 3] = std::max(hi[i % 3], p[i]);
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]), tol = 1e-7 * diagonal;
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (size_t f = 0; f < t.size(); f += 3)
    for (int k = 0; k < 3; ++k)
      edges.insert(std::minmax(t[f + k], t[f + (k + 1) % 3]));
  auto on_crease = [&](const double* x, double within) {
    for (size_t i = 0; i < creases.size(); i += 6)
      if (point_segment_distance(x, &creases[i]) <= within) return true;
    return false;
  };
  // The output edges with both ends on a crease; a point of a crease is covered when one of
  // them passes within the distance bound of it (a chord of a curved crease). The input's
  // creases, sampled every 1/50 of their segments, must be covered but for 0.2 percent of the
  // diagonal in all.
  std::vector<double> chords;
  for (const auto& [a, b] : edges)
    if (on_crease(&p[3 * a], tol) && on_crease(&p[3 * b], tol))
      chords.insert(chords.end(),
                    {p[3 * a], p[3 * a + 1], p[3 * a + 2], p[3 * b], p[3 * b + 1], p[3 * b + 2]});
  ASSERT_GT(chords.size(), 6u * 100);
  double uncovered = 0;
  for (size_t i = 0; i < creases.size(); i += 6) {
    const double length = std::hypot(creases[i + 3] - creases[i], creases[i + 4] - creases[i + 1],
                                     creases[i + 5] - creases[i + 2]);
    for (int k = 0; k < 50; ++k) {
      const double t = (k + 0.5) / 50, x[3] = {creases[i] + t * (creases[i + 3] - creases[i]),
                                               creases[i + 1] + t * (creases[i + 4] - creases[i + 1]),
                                               creases[i + 2] + t * (creases[i + 5] - creases[i + 2])};
      bool covered = false;
      for (size_t j = 0; j < chords.size() && !covered; j += 6)
        covered = point_segment_distance(x, &chords[j]) <= m.report["distance_bound"].get<double>();
      if (!covered) uncovered += length / 50;
    }
  }
  EXPECT_LE(uncovered, 0.002 * diagonal) << "of " << crease_length;
}

// Open surfaces are meshed with their boundary loops protected (issue 18): CGAL's open cube
// (one loop) and head (three), each output a 2-manifold with the input's loops, consistently
// oriented, every angle at least the bound. (A flat patch is refused: all its samples lie in
// one plane, and no 3D triangulation restricts to it.)
TEST(MeshDomain, OpenSurfacesKeepTheirBoundaryLoops) {
  const Mesh cube = Mesh::read(test::mesh_path("open_cube.off")),
             head = Mesh::read(test::mesh_path("head.off"));
  for (const auto& [mesh, loops] : {std::pair{&cube, 1}, std::pair{&head, 3}}) {
    const Meshed m = mesh_surface(R"({"size": 0.02, "distance": 0.002})", {mesh});
    const auto& t = m.quality["topology"];
    EXPECT_EQ(t["manifold"], true);
    EXPECT_EQ(t["consistently_oriented"], true);
    EXPECT_EQ(t["boundary_loops"], loops);
    EXPECT_EQ(m.report["guarantees_hold"], true);
    EXPECT_EQ(m.report["input_boundary_loops"], loops);
    EXPECT_GE(m.quality["quality"]["min_angle"].get<double>(), 30.0 - 1e-9);
    EXPECT_GT(m.quality["quality"]["vertices"].get<int>(), 50);
  }
}

TEST(MeshDomainErrors, FlatPatchesMissingInputsAndBadParametersAreRefused) {
  const Mesh square = test::to_mesh(test::grid(4));
  RunResult r = engine().run("surface.mesh", "{}", {&square});
  EXPECT_EQ(r.status, DELONE_ERROR_OPERATION_FAILED);
  EXPECT_EQ(r.message,
            "surface.mesh found no restricted facet: the input lies in one plane (a flat patch has no 3D "
            "Delaunay triangulation to restrict)");
  EXPECT_FALSE(r.has_output);
  r = engine().run("surface.mesh", "{}", {});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message, "surface.mesh with domain 'mesh' needs a triangle mesh as input");
  r = engine().run("surface.mesh", R"({"domain": "implicit", "angle": 35})", {});
  EXPECT_EQ(r.message, "parameter 'angle' of 'surface.mesh': 35 is above the maximum 30");
}

// Progress through every stage, monotone, ending at 1; a cancel during the refinement stops
// the run with no output.
TEST(MeshDomain, ProgressCoversEveryStageAndCancelStops) {
  const Mesh input = Mesh::read(test::mesh_path("elephant.off"));
  test::ProgressRecorder progress;
  RunResult r = engine().run("surface.mesh", R"({"size": 0.01, "hausdorff_samples": 20000})", {&input},
                             progress.callback());
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  EXPECT_TRUE(progress.monotone);
  EXPECT_EQ(progress.last, 1.0);
  EXPECT_EQ(progress.stages, (std::vector<std::string>{"initialise", "refine", "hausdorff", "done"}));
  size_t calls = 0;
  RunResult cancelled =
      engine().run("surface.mesh", R"({"size": 0.01})", {&input}, [&](double, const char* stage) {
        ++calls;
        return std::string(stage) == "refine" && calls > 2;
      });
  EXPECT_EQ(cancelled.status, DELONE_ERROR_CANCELLED);
  EXPECT_FALSE(cancelled.has_output);
}

} // namespace
