// measure.hausdorff and measure.quality on shapes with known answers and on real meshes.
#include "shape_mesh.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace delone;

namespace {

class Measure : public ::testing::Test {
protected:
  Engine engine{test::plugin_dir().c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS};

  nlohmann::json run(const std::string& op, const std::string& params, std::vector<const Mesh*> inputs) {
    RunResult r = engine.run(op, params, inputs);
    EXPECT_EQ(r.status, DELONE_OK) << r.message;
    return nlohmann::json::parse(r.report_json.empty() ? "{}" : r.report_json);
  }
};

// A copy moved by d along the exact normals of a sphere of radius r is the sphere of radius
// r + d: both one-sided distances are d up to the chordal error of the tessellation.
TEST_F(Measure, HausdorffOfAnOffsetSphereIsTheOffset) {
  const double r = 1.0, d = 0.05;
  const auto s = test::icosphere(r, 5);
  Mesh a = test::to_mesh(s);
  auto moved = s.positions;
  for (size_t i = 0; i < moved.size(); ++i)
    moved[i] += d * s.normals[i];
  Mesh b = test::to_mesh(s);
  b.set_positions(moved);
  const auto h = run("measure.hausdorff", R"({"samples": 50000})", {&a, &b})["hausdorff"];
  // Chordal error of a level-5 icosphere of radius 1: below 1e-3.
  EXPECT_NEAR(h["a_to_b"]["max"].get<double>(), d, 1.5e-3);
  EXPECT_NEAR(h["b_to_a"]["max"].get<double>(), d, 1.5e-3);
  EXPECT_NEAR(h["a_to_b"]["mean"].get<double>(), d, 1.5e-3);
  EXPECT_NEAR(h["relative"].get<double>(), h["max"].get<double>() / h["diagonal"].get<double>(), 1e-12);
}

TEST_F(Measure, HausdorffOfAMeshToItselfIsZero) {
  const Mesh m = Mesh::read(test::mesh_path("armadillo.off"));
  const auto h = run("measure.hausdorff", R"({"samples": 100000})", {&m, &m})["hausdorff"];
  EXPECT_LT(h["max"].get<double>(), 1e-9 * h["diagonal"].get<double>());
  EXPECT_EQ(h["a_to_b"]["samples"], 100000 + 26002);
}

// CGAL's cube-ouvert has a ninth vertex, 1.0 off the surface and in no triangle: not a point
// of the surface, so it is not sampled (it was the whole "distance" of a remesh of it).
TEST_F(Measure, HausdorffIgnoresVerticesOfNoTriangle) {
  const Mesh with = Mesh::read(test::mesh_path("cube-ouvert.off"));
  ASSERT_EQ(with.vertex_count(), 9u);
  const auto h = run("measure.hausdorff", R"({"samples": 20000})", {&with, &with})["hausdorff"];
  EXPECT_LT(h["max"].get<double>(), 1e-9);
  EXPECT_EQ(h["a_to_b"]["samples"], 20000 + 8);
}

TEST_F(Measure, HausdorffOfRealMeshOffsetAlongVertexNormals) {
  // Offsetting every vertex by d along its (area-weighted) normal moves the surface by about d:
  // the measured distance must be d within the sampling and normal-estimation tolerance.
  Mesh m = Mesh::read(test::mesh_path("elephant.off"));
  const auto p = m.positions();
  const auto t = m.triangles();
  std::vector<double> n(p.size(), 0.0);
  for (size_t f = 0; f < t.size(); f += 3) {
    const auto fn = test::triangle_normal(p, t, f / 3);
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        n[3 * t[f + k] + j] += fn[size_t(j)];
  }
  const double d = 1e-3; // the elephant's bounding box diagonal is about 1.3
  auto q = p;
  for (size_t i = 0; i < p.size() / 3; ++i) {
    const double l =
        std::sqrt(n[3 * i] * n[3 * i] + n[3 * i + 1] * n[3 * i + 1] + n[3 * i + 2] * n[3 * i + 2]);
    for (int k = 0; k < 3; ++k)
      q[3 * i + k] += d * n[3 * i + k] / l;
  }
  Mesh moved = m;
  moved.set_positions(q);
  const auto h = run("measure.hausdorff", R"({"samples": 200000})", {&m, &moved})["hausdorff"];
  // Vertices move by exactly d; faces between them by at most d; the reverse side likewise.
  EXPECT_NEAR(h["a_to_b"]["max"].get<double>(), d, 0.15 * d);
  EXPECT_NEAR(h["b_to_a"]["max"].get<double>(), d, 0.15 * d);
}

TEST_F(Measure, HausdorffNeedsASecondMesh) {
  const Mesh m = test::to_mesh(test::icosphere(1, 1));
  RunResult r = engine.run("measure.hausdorff", "{}", {&m});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message, "measure.hausdorff needs a second mesh: a second input or the 'reference' parameter");
  const std::string ref = test::scratch("ref.glb");
  m.write(ref);
  const auto h = run("measure.hausdorff", nlohmann::json{{"reference", ref}}.dump(), {&m})["hausdorff"];
  EXPECT_LT(h["max"].get<double>(), 1e-6);
}

TEST_F(Measure, QualityOfClosedShapes) {
  const Mesh sphere = test::to_mesh(test::icosphere(2, 4));
  auto rep = run("measure.quality", "{}", {&sphere});
  EXPECT_EQ(rep["topology"]["genus"], 0);
  EXPECT_EQ(rep["topology"]["euler_characteristic"], 2);
  EXPECT_EQ(rep["topology"]["closed"], true);
  EXPECT_EQ(rep["topology"]["manifold"], true);
  EXPECT_NEAR(rep["quality"]["volume"].get<double>(), 4.0 / 3.0 * M_PI * 8, 0.01 * 4.0 / 3.0 * M_PI * 8);
  EXPECT_GT(rep["quality"]["min_angle"].get<double>(), 45.0);

  const Mesh torus = test::to_mesh(test::torus(3, 1, 64, 32));
  rep = run("measure.quality", "{}", {&torus});
  EXPECT_EQ(rep["topology"]["genus"], 1);
  EXPECT_EQ(rep["topology"]["euler_characteristic"], 0);
  EXPECT_NEAR(rep["quality"]["area"].get<double>(), 4 * M_PI * M_PI * 3, 0.01 * 4 * M_PI * M_PI * 3);
  EXPECT_NEAR(rep["quality"]["volume"].get<double>(), 2 * M_PI * M_PI * 3, 0.01 * 2 * M_PI * M_PI * 3);

  const Mesh elephant = Mesh::read(test::mesh_path("elephant.off"));
  rep = run("measure.quality", "{}", {&elephant});
  EXPECT_EQ(rep["topology"]["components"], 1);
  EXPECT_EQ(rep["topology"]["closed"], true);
  EXPECT_EQ(rep["topology"]["genus"], 3); // the trunk and the legs close loops in this model
}

TEST_F(Measure, QualityOfOpenAndNonManifoldMeshes) {
  Mesh grid = test::to_mesh(test::grid(10));
  auto rep = run("measure.quality", "{}", {&grid});
  EXPECT_EQ(rep["topology"]["boundary_loops"], 1);
  EXPECT_EQ(rep["topology"]["boundary_edges"], 40);
  EXPECT_EQ(rep["topology"]["genus"], 0);
  EXPECT_EQ(rep["quality"]["volume"], nullptr);
  EXPECT_NEAR(rep["quality"]["min_angle"].get<double>(), 45.0, 1e-9);
  EXPECT_NEAR(rep["quality"]["max_angle"].get<double>(), 90.0, 1e-9);
  EXPECT_EQ(rep["quality"]["min_angle_histogram"]["counts"][4], 200);

  // Three triangles on one edge: a non-manifold edge; two tetrahedra sharing a vertex only:
  // a non-manifold vertex.
  Mesh fin;
  fin.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1});
  fin.set_triangles({0, 1, 2, 1, 0, 3, 0, 1, 4});
  rep = run("measure.quality", "{}", {&fin});
  EXPECT_EQ(rep["topology"]["non_manifold_edges"], 1);
  EXPECT_EQ(rep["topology"]["manifold"], false);
  EXPECT_EQ(rep["topology"]["genus"], nullptr);

  Mesh bowtie;
  bowtie.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0});
  bowtie.set_triangles({0, 1, 2, 0, 3, 4});
  rep = run("measure.quality", "{}", {&bowtie});
  EXPECT_EQ(rep["topology"]["non_manifold_vertices"], 1);
  EXPECT_EQ(rep["topology"]["components"], 2);
}

TEST_F(Measure, QualityRefusesPointSets) {
  Mesh cloud;
  cloud.set_positions({0, 0, 0, 1, 0, 0});
  RunResult r = engine.run("measure.quality", "{}", {&cloud});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message, "'measure.quality' needs a triangle mesh, but the input is a point set");
}

} // namespace
