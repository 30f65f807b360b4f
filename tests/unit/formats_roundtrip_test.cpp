// Every format written and read back on real meshes from libcgal-demo, plus the glTF
// features a host depends on: index types, strips and fans, node transforms, attributes.
#include "gltf_composer.hpp"
#include "shape_mesh.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

using namespace delone;

namespace {

double diagonal(const std::vector<double>& p) {
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < p.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], p[i]), hi[i % 3] = std::max(hi[i % 3], p[i]);
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

struct FormatCase {
  const char* extension;
  uint32_t flags;
  bool keeps_order; // vertex and triangle order survive (STL stores a triangle soup)
};

class RoundTrip : public ::testing::TestWithParam<std::tuple<const char*, FormatCase>> {};

TEST_P(RoundTrip, CountsPositionsAndTrianglesSurvive) {
  const auto [name, fmt] = GetParam();
  const Mesh original = Mesh::read(test::mesh_path(name));
  ASSERT_GT(original.triangle_count(), 1000u);
  const std::string path =
      test::scratch(std::string("rt_") + name + "." + fmt.extension + (fmt.flags ? "x" : ""));
  const std::string file = path + "." + fmt.extension;
  original.write(file, nullptr, fmt.flags);
  const Mesh back = Mesh::read(file);
  EXPECT_EQ(back.triangle_count(), original.triangle_count());
  const auto p0 = original.positions(), p1 = back.positions();
  const double diag = diagonal(p0);
  if (fmt.keeps_order) {
    ASSERT_EQ(back.vertex_count(), original.vertex_count());
    EXPECT_EQ(back.triangles(), original.triangles());
    // glTF and binary STL/PLY store float: relative error within float rounding.
    EXPECT_LE(max_abs_difference(p0, p1), 1e-6 * diag) << fmt.extension;
  } else {
    EXPECT_LE(std::abs(diagonal(p1) - diag), 1e-6 * diag);
  }
  std::filesystem::remove(file);
}

const FormatCase kFormats[] = {{"glb", 0, true}, {"gltf", 0, true}, {"gltf", DELONE_IO_EMBED, true},
                               {"obj", 0, true}, {"ply", 0, true},  {"ply", DELONE_IO_ASCII, true},
                               {"off", 0, true}, {"stl", 0, false}, {"stl", DELONE_IO_ASCII, false}};

INSTANTIATE_TEST_SUITE_P(CgalMeshes, RoundTrip,
                         ::testing::Combine(::testing::Values("armadillo.off", "fandisk.off", "elephant.off"),
                                            ::testing::ValuesIn(kFormats)),
                         [](const auto& info) {
                           std::string n = std::string(std::get<0>(info.param)) + "_" +
                                           std::get<1>(info.param).extension +
                                           (std::get<1>(info.param).flags ? "_variant" : "");
                           std::replace(n.begin(), n.end(), '.', '_');
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(Formats, NormalsSurviveEveryFormatThatStoresThem) {
  Mesh m = test::to_mesh(test::torus(2, 0.5, 24, 12), true);
  const auto n0 = m.attribute<float>("NORMAL");
  for (const char* ext : {"glb", "gltf", "ply", "obj", "off"}) {
    const std::string f = test::scratch(std::string("normals.") + ext);
    m.write(f);
    const Mesh back = Mesh::read(f);
    ASSERT_TRUE(back.has_attribute("NORMAL")) << ext;
    const auto n1 = back.attribute<float>("NORMAL");
    ASSERT_EQ(n1.size(), n0.size());
    float worst = 0;
    for (size_t i = 0; i < n0.size(); ++i)
      worst = std::max(worst, std::abs(n0[i] - n1[i]));
    EXPECT_LT(worst, 1e-5f) << ext;
  }
}

TEST(Formats, GltfCarriesCustomVertexAndFaceAttributes) {
  Mesh m = test::to_mesh(test::icosphere(1, 2), true);
  std::vector<float> curvature(m.vertex_count());
  std::vector<uint32_t> ids(m.vertex_count()), region(m.triangle_count());
  std::vector<float> uv(2 * m.vertex_count()), colour(4 * m.vertex_count(), 0.25f),
      face_value(m.triangle_count());
  for (size_t i = 0; i < curvature.size(); ++i)
    curvature[i] = float(i) * 0.5f, ids[i] = uint32_t(70000 + i);
  for (size_t i = 0; i < uv.size(); ++i)
    uv[i] = float(i % 17) / 17.0f;
  for (size_t i = 0; i < region.size(); ++i)
    region[i] = uint32_t(i % 5), face_value[i] = float(i) / 3.0f;
  m.set_attribute("_EPSILON", DELONE_DOMAIN_VERTEX, 1, curvature);
  m.set_attribute("_SITE", DELONE_DOMAIN_VERTEX, 1, ids);
  m.set_attribute("TEXCOORD_0", DELONE_DOMAIN_VERTEX, 2, uv);
  m.set_attribute("COLOR_0", DELONE_DOMAIN_VERTEX, 4, colour);
  m.set_attribute("_REGION", DELONE_DOMAIN_FACE, 1, region);
  m.set_attribute("_AREA", DELONE_DOMAIN_FACE, 1, face_value);
  for (const char* ext : {"glb", "gltf"}) {
    const std::string f = test::scratch(std::string("attrs.") + ext);
    m.write(f);
    const Mesh back = Mesh::read(f);
    EXPECT_EQ(back.attribute<float>("_EPSILON"), curvature) << ext;
    EXPECT_EQ(back.attribute<uint32_t>("_SITE"), ids) << ext;
    EXPECT_EQ(back.attribute<float>("TEXCOORD_0"), uv) << ext;
    EXPECT_EQ(back.attribute<float>("COLOR_0"), colour) << ext;
    EXPECT_EQ(back.attribute<uint32_t>("_REGION", DELONE_DOMAIN_FACE), region) << ext;
    EXPECT_EQ(back.attribute<float>("_AREA", DELONE_DOMAIN_FACE), face_value) << ext;
  }
}

TEST(Formats, GltfIndexTypesAndPrimitiveModes) {
  const std::vector<float> quad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  for (int component : {5121, 5123, 5125}) {
    test::GltfCase c;
    c.positions = quad;
    c.indices = {0, 1, 2, 0, 2, 3};
    c.index_component = component;
    const std::string f = test::scratch("index" + std::to_string(component) + ".gltf");
    test::write_gltf_case(c, f);
    const Mesh m = Mesh::read(f);
    EXPECT_EQ(m.triangles(), (std::vector<uint32_t>{0, 1, 2, 0, 2, 3})) << component;
  }
  test::GltfCase strip;
  strip.positions = quad;
  strip.indices = {0, 1, 3, 2};
  strip.mode = 5;
  const std::string strip_file = test::scratch("strip.gltf");
  test::write_gltf_case(strip, strip_file);
  EXPECT_EQ(Mesh::read(strip_file).triangles(), (std::vector<uint32_t>{0, 1, 3, 3, 1, 2}));
  test::GltfCase fan;
  fan.positions = quad;
  fan.mode = 6; // non-indexed fan
  const std::string fan_file = test::scratch("fan.gltf");
  test::write_gltf_case(fan, fan_file);
  EXPECT_EQ(Mesh::read(fan_file).triangles(), (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  test::GltfCase points;
  points.positions = quad;
  points.mode = 0;
  const std::string points_file = test::scratch("points.gltf");
  test::write_gltf_case(points, points_file);
  const Mesh p = Mesh::read(points_file);
  EXPECT_EQ(p.vertex_count(), 4u);
  EXPECT_EQ(p.triangle_count(), 0u);
}

TEST(Formats, SparseAccessorsAreRejectedByName) {
  test::GltfCase c;
  c.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  c.indices = {0, 1, 2};
  const std::string f = test::scratch("sparse.gltf");
  test::write_gltf_case(c, f);
  nlohmann::json j;
  std::ifstream(f) >> j;
  j["accessors"][0]["sparse"] = {{"count", 1},
                                 {"indices", {{"bufferView", 1}, {"componentType", 5125}}},
                                 {"values", {{"bufferView", 0}}}};
  std::ofstream(f) << j.dump();
  delone_mesh m = nullptr;
  EXPECT_EQ(delone_mesh_read(f.c_str(), nullptr, &m), DELONE_ERROR_UNSUPPORTED);
  EXPECT_EQ(std::string(delone_last_error()),
            "glTF '" + f + "': sparse accessors are not supported (mesh 0 primitive 0 POSITION)");
}

TEST(Formats, GltfNodeTransformsAreAppliedUnlessKeptLocal) {
  test::GltfCase c;
  c.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  c.indices = {0, 1, 2};
  // Parent: translate (10, 0, 0) and scale 2; child: rotate 90 degrees about z, holds the mesh.
  c.nodes = nlohmann::json::array({{{"translation", {10, 0, 0}}, {"scale", {2, 2, 2}}, {"children", {1}}},
                                   {{"rotation", {0, 0, std::sqrt(0.5), std::sqrt(0.5)}}, {"mesh", 0}}});
  const std::string f = test::scratch("nodes.gltf");
  test::write_gltf_case(c, f);
  const auto world = Mesh::read(f).positions();
  const std::vector<double> expected = {10, 0, 0, 10, 2, 0, 8, 0, 0};
  for (size_t i = 0; i < 9; ++i)
    EXPECT_NEAR(world[i], expected[i], 1e-6) << i;
  const auto local = Mesh::read(f, nullptr, DELONE_IO_KEEP_LOCAL).positions();
  for (size_t i = 0; i < 9; ++i)
    EXPECT_NEAR(local[i], c.positions[i], 1e-7) << i;
}

TEST(Formats, PointSetsInXyzPlyAndGltf) {
  const auto s = test::icosphere(3, 3);
  Mesh m;
  m.set_positions(s.positions);
  m.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, s.normals);
  for (const char* ext : {"xyz", "ply", "glb"}) {
    const std::string f = test::scratch(std::string("cloud.") + ext);
    m.write(f);
    const Mesh back = Mesh::read(f);
    EXPECT_EQ(back.vertex_count(), m.vertex_count()) << ext;
    EXPECT_EQ(back.triangle_count(), 0u) << ext;
    EXPECT_LE(max_abs_difference(back.positions(), s.positions), 1e-6) << ext;
    ASSERT_TRUE(back.has_attribute("NORMAL")) << ext;
  }
  EXPECT_EQ(delone_mesh_write(m.get(), test::scratch("cloud.stl").c_str(), nullptr),
            DELONE_ERROR_UNSUPPORTED);
}

TEST(Formats, FormatOverrideBeatsTheExtension) {
  Mesh m = test::to_mesh(test::icosphere(1, 1));
  const std::string f = test::scratch("really_a_ply.dat");
  m.write(f, "ply");
  EXPECT_EQ(Mesh::read(f, "ply").triangle_count(), m.triangle_count());
  delone_mesh out = nullptr;
  EXPECT_EQ(delone_mesh_read(f.c_str(), nullptr, &out), DELONE_ERROR_UNSUPPORTED);
  EXPECT_EQ(std::string(delone_last_error()),
            "'" + f + "': unknown format 'dat' (known: gltf, glb, obj, ply, off, stl, xyz)");
  EXPECT_EQ(out, nullptr);
}

// The total area of a mesh's triangles.
double total_area(const Mesh& m) {
  const std::vector<double> p = m.positions();
  const std::vector<uint32_t> t = m.triangles();
  double area = 0;
  for (size_t f = 0; f < t.size() / 3; ++f) {
    const auto n = test::triangle_normal(p, t, f);
    area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
  return area;
}

// Non-convex polygons are cut into ears, not fanned: CGAL's corner_poly.off (an L-shaped
// prism, 2 x 2 minus a unit corner, 2 high: area 6 + 16) and mpi.off against its own
// triangulated copy mpi_triang.off. A fan of the L-shaped hexagons overlaps itself (the area
// comes out 1 too large per hexagon: 24) and the surface mesher could not close it.
TEST(Formats, NonConvexPolygonsAreTriangulatedInsideThemselves) {
  const Mesh corner = Mesh::read(test::mesh_path("corner_poly.off"));
  EXPECT_EQ(corner.triangle_count(), 20u);
  EXPECT_NEAR(total_area(corner), 22.0, 1e-12);
  const Mesh mpi = Mesh::read(test::mesh_path("mpi.off")),
             triangulated = Mesh::read(test::mesh_path("mpi_triang.off"));
  EXPECT_NEAR(total_area(mpi), total_area(triangulated), 1e-9 * total_area(triangulated));
  // The same in OBJ and PLY: a four-pointed star from a tip (area 8 x 0.125 = 1, 6 triangles; fanned: 2).
  const std::string obj = test::scratch("star.obj"), ply = test::scratch("star.ply");
  const char* corners =
      "1 0 0\n0.25 0.25 0\n0 1 0\n-0.25 0.25 0\n-1 0 0\n-0.25 -0.25 0\n0 -1 0\n0.25 -0.25 0\n";
  {
    std::ofstream o(obj);
    for (const char* c = corners; *c;) {
      const char* e = std::strchr(c, '\n');
      o << "v " << std::string(c, e) << "\n";
      c = e + 1;
    }
    o << "f 1 2 3 4 5 6 7 8\n";
    std::ofstream y(ply);
    y << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      << corners << "8 0 1 2 3 4 5 6 7\n";
  }
  for (const std::string& f : {obj, ply}) {
    const Mesh star = Mesh::read(f);
    EXPECT_EQ(star.triangle_count(), 6u) << f;
    EXPECT_NEAR(total_area(star), 1.0, 1e-6) << f;
  }
}

} // namespace
