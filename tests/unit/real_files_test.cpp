// Real files from graphics and CAD pipelines (assimp's test models, CGAL's demo meshes):
// the defects issue 17 names, each with a regression test on the file itself.
#include "test_engine.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

using namespace delone;
using delone::test::engine;

namespace {

const std::string kModels = "/usr/share/assimp/models/";

nlohmann::json report_of(const RunResult& r) {
  return nlohmann::json::parse(r.report_json.empty() ? "{}" : r.report_json);
}

double area(const std::vector<double>& p, const uint32_t* t, int dims) {
  double u[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (int k = 0; k < dims; ++k)
    u[k] = p[dims * t[1] + k] - p[dims * t[0] + k], v[k] = p[dims * t[2] + k] - p[dims * t[0] + k];
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2], z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}

TEST(RealFiles, StlKeepsItsFacetNormalsAndInventsNoUvsOrColours) {
  const Mesh m = Mesh::read(kModels + "STL/Wuson.stl");
  EXPECT_FALSE(m.has_attribute("TEXCOORD_0"));
  EXPECT_FALSE(m.has_attribute("COLOR_0"));
  EXPECT_FALSE(m.has_attribute("NORMAL"));
  const auto normals = m.attribute<float>("NORMAL", DELONE_DOMAIN_FACE);
  ASSERT_EQ(normals.size(), 3 * m.triangle_count());
  // The file's own facet normals, read back from its bytes.
  std::ifstream in(kModels + "STL/Wuson.stl", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  for (size_t t = 0; t < m.triangle_count(); ++t)
    for (size_t k = 0; k < 3; ++k) {
      float f;
      std::memcpy(&f, bytes.data() + 84 + 50 * t + 4 * k, 4);
      ASSERT_EQ(normals[3 * t + k], f) << "triangle " << t;
    }
  // mesh.repair keeps face attributes, each face with its source face's values.
  RunResult repaired = engine().run("mesh.repair", "{}", {&m});
  ASSERT_EQ(repaired.status, DELONE_OK) << repaired.message;
  const auto kept = repaired.output.attribute<float>("NORMAL", DELONE_DOMAIN_FACE);
  ASSERT_EQ(kept.size(), 3 * repaired.output.triangle_count());
  std::set<std::array<float, 3>> given;
  for (size_t t = 0; t < m.triangle_count(); ++t)
    given.insert({normals[3 * t], normals[3 * t + 1], normals[3 * t + 2]});
  for (size_t t = 0; t < repaired.output.triangle_count(); ++t)
    EXPECT_TRUE(given.count({kept[3 * t], kept[3 * t + 1], kept[3 * t + 2]})) << "face " << t;
  const std::string back = test::scratch("wuson_back.stl");
  m.write(back);
  EXPECT_EQ(Mesh::read(back).attribute<float>("NORMAL", DELONE_DOMAIN_FACE), normals);
}

TEST(RealFiles, ObjFilesWithNonManifoldFacesAreReadWhole) {
  // WusonOBJ has six non-manifold vertices; it is the same model as Wuson.stl.
  const Mesh wuson = Mesh::read(kModels + "OBJ/WusonOBJ.obj");
  EXPECT_EQ(wuson.triangle_count(), Mesh::read(kModels + "STL/Wuson.stl").triangle_count());
  EXPECT_TRUE(wuson.has_attribute("TEXCOORD_0"));
  const Mesh spider = Mesh::read(kModels + "OBJ/spider.obj");
  EXPECT_EQ(spider.triangle_count(), 1368u);
}

TEST(RealFiles, OffWithCommentsBeforeItsHeaderIsRead) {
  const std::string p = test::scratch("commented.off");
  std::ofstream(p)
      << "# exported by a CAD tool\n# units: mm\nOFF\n# counts\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
         "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  const Mesh m = Mesh::read(p);
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.triangle_count(), 4u);
}

TEST(RealFiles, Gltf1IsNamedAsSuch) {
  const std::string p = kModels + "glTF/BoxTextured-glTF/BoxTextured.gltf";
  delone_mesh m = nullptr;
  EXPECT_EQ(delone_mesh_read(p.c_str(), nullptr, &m), DELONE_ERROR_UNSUPPORTED);
  EXPECT_EQ(std::string(delone_last_error()),
            "glTF '" + p + "' is not glTF 2.0 (asset.version must be \"2.0\")");
}

TEST(RealFiles, UvsAndColoursSurviveEveryFormatThatHoldsThem) {
  Mesh box = Mesh::read(test::assimp_gltf("BoxTextured-glTF-Binary/BoxTextured.glb"));
  const auto uv = box.attribute<float>("TEXCOORD_0");
  std::vector<float> colour;
  for (size_t v = 0; v < box.vertex_count(); ++v)
    colour.insert(colour.end(), {float(v % 5) / 4, float(v % 3) / 2, 1.0f - float(v % 7) / 6, 1.0f});
  box.set_attribute("COLOR_0", DELONE_DOMAIN_VERTEX, 4, colour);
  for (const char* ext : {"ply", "obj", "off", "glb"}) {
    const std::string p = test::scratch(std::string("box_attrs.") + ext);
    box.write(p);
    const Mesh back = Mesh::read(p);
    ASSERT_EQ(back.vertex_count(), box.vertex_count()) << ext;
    const auto uv2 = back.attribute<float>("TEXCOORD_0");
    ASSERT_EQ(uv2.size(), uv.size()) << ext;
    for (size_t i = 0; i < uv.size(); ++i)
      EXPECT_NEAR(uv2[i], uv[i], 1e-6) << ext;
    const auto c2 = back.attribute<float>("COLOR_0");
    ASSERT_GE(c2.size(), 3 * box.vertex_count()) << ext;
    const size_t n = c2.size() / box.vertex_count();
    for (size_t v = 0; v < box.vertex_count(); ++v)
      for (size_t k = 0; k < 3; ++k) // PLY stores bytes: within half a step of 1/255
        EXPECT_NEAR(c2[n * v + k], colour[4 * v + k], 0.5 / 255 + 1e-6) << ext;
  }
}

TEST(RealFiles, ATexturedGltfBoxRemeshesIntoOneClosedCubeKeepingItsTexture) {
  const Mesh box = Mesh::read(test::assimp_gltf("BoxTextured-glTF-Binary/BoxTextured.glb"));
  RunResult r = engine().run("remesh.enet", R"({"vertices": 1000})", {&box});
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  const nlohmann::json rep = report_of(r);
  EXPECT_EQ(rep["input_repair"]["welded_vertices"], 16);
  const auto& after = rep["remesh"]["topology_after"];
  EXPECT_TRUE(after["closed"].get<bool>() && after["manifold"].get<bool>());
  EXPECT_EQ(after["components"], 1);
  EXPECT_EQ(after["genus"], 0);
  EXPECT_GT(rep["remesh"]["attributes"]["seam_vertices"].get<size_t>(), 0u);
  // Welded again by position, the output is one closed cube (seams split only the indices).
  RunResult welded = engine().run("mesh.repair", R"({"seams": "merge"})", {&r.output});
  ASSERT_EQ(welded.status, DELONE_OK) << welded.message;
  const nlohmann::json t = report_of(welded)["repair"]["topology"];
  EXPECT_TRUE(t["closed"].get<bool>());
  EXPECT_EQ(t["components"], 1);
  // The texture is affine on each cube face: every output triangle (none crosses a seam or a
  // cube edge) has the UV-to-3D area ratio of the face it lies on.
  const auto uv_in = box.attribute<float>("TEXCOORD_0");
  const auto p_in = box.positions();
  const auto t_in = box.triangles();
  std::map<long, double> ratio_of_face; // keyed by the face's outward axis
  auto axis_of = [](const std::vector<double>& p, const uint32_t* t) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      c[k] = (p[3 * t[0] + k] + p[3 * t[1] + k] + p[3 * t[2] + k]) / 3;
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(c[k]) > std::abs(c[best])) best = k;
    return long(2 * best + (c[best] > 0));
  };
  for (size_t f = 0; f < box.triangle_count(); ++f) {
    std::vector<double> uv(uv_in.begin(), uv_in.end());
    ratio_of_face[axis_of(p_in, &t_in[3 * f])] = area(uv, &t_in[3 * f], 2) / area(p_in, &t_in[3 * f], 3);
  }
  const Mesh& out = r.output;
  const auto uv_out = out.attribute<float>("TEXCOORD_0");
  const std::vector<double> uvd(uv_out.begin(), uv_out.end());
  const auto p_out = out.positions();
  const auto t_out = out.triangles();
  size_t checked = 0;
  for (size_t f = 0; f < out.triangle_count(); ++f) {
    const double expected = ratio_of_face[axis_of(p_out, &t_out[3 * f])];
    const double got = area(uvd, &t_out[3 * f], 2) / area(p_out, &t_out[3 * f], 3);
    EXPECT_NEAR(got, expected, 1e-3 * expected) << "triangle " << f;
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

TEST(RealFiles, ManyPartsRemeshWithEachPartsTopology) {
  // ClearCoatTest: 54 open parts once welded, some a strip one cell wide at 5000 vertices
  // (where the dual used to miss a piece and split a part in two).
  const Mesh coat = Mesh::read(test::assimp_gltf("ClearCoat-glTF/ClearCoatTest.gltf"));
  RunResult r = engine().run("remesh.enet", "{}", {&coat});
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  const nlohmann::json rep = report_of(r)["remesh"];
  EXPECT_EQ(rep["topology_after"]["components"], rep["topology_before"]["components"]);
  EXPECT_EQ(rep["topology_after"]["boundary_loops"], rep["topology_before"]["boundary_loops"]);
  EXPECT_TRUE(rep["guarantees_hold"].get<bool>());
}

TEST(RealFiles, ACadAssemblyIsRepairedOrRefusedWithWhatIsWrong) {
  const Mesh engine_glb = Mesh::read(test::assimp_gltf("2CylinderEngine-glTF-Binary/2CylinderEngine.glb"));
  RunResult r = engine().run("mesh.repair", "{}", {&engine_glb});
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  const nlohmann::json rep = report_of(r)["repair"];
  EXPECT_EQ(rep["repeated_vertex_faces"], 11160);
  EXPECT_EQ(rep["split_vertices"], 697);
  EXPECT_TRUE(rep["topology"]["manifold"].get<bool>());
  EXPECT_TRUE(rep["topology"]["consistently_oriented"].get<bool>());
  EXPECT_EQ(r.output.triangle_count(), rep["output"]["triangles"].get<size_t>());
  // Remeshed with the topology of its 96 parts: 962 boundary loops (holes smaller than a cell
  // get three sites each) and genus 157. The small-angle repair changed the topology of parts
  // thinner than a cell and was undone: the report says the angle bound does not hold.
  r = engine().run("remesh.enet", "{}", {&engine_glb});
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  const nlohmann::json remeshed = report_of(r)["remesh"];
  EXPECT_TRUE(remeshed["angle_repair"]["reverted"].get<bool>());
  EXPECT_GT(remeshed["angle_repair"]["remaining"].get<size_t>(), 0u);
  EXPECT_EQ(remeshed["angle_bound"]["holds"].get<std::string>(),
            "no: " + std::to_string(remeshed["angle_repair"]["remaining"].get<size_t>()) +
                " triangles stay under min_angle (angle_repair.remaining)");
  EXPECT_EQ(remeshed["topology_after"]["components"], 96);
  EXPECT_EQ(remeshed["topology_after"]["boundary_loops"], 962);
  EXPECT_EQ(remeshed["topology_after"]["genus"], remeshed["topology_before"]["genus"]);
  r = engine().run("remesh.enet", R"({"repair": "none"})", {&engine_glb});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message,
            "remesh.enet: the input is not a clean 2-manifold (11154 faces with a repeated vertex, "
            "11160 zero-area faces, 55 non-manifold vertices); set repair=auto or run mesh.repair");
}

TEST(RealFiles, AResultMissingItsGuaranteesFailsUnlessABestEffortIsAsked) {
  // 300 sites on the genus-3 elephant with the dual's repairs off: the dual cannot keep the
  // input's topology, so nothing is written; allow_partial writes it and says so.
  const Mesh elephant = Mesh::read(test::mesh_path("elephant.off"));
  const std::string params = R"({"vertices": 300, "repair_rounds": 0)";
  RunResult r = engine().run("remesh.enet", params + "}", {&elephant});
  EXPECT_EQ(r.status, DELONE_ERROR_OPERATION_FAILED);
  EXPECT_FALSE(r.has_output);
  EXPECT_NE(r.message.find("nothing was written (allow_partial=true writes it anyway)"), std::string::npos)
      << r.message;
  std::vector<std::string> warnings;
  r = engine().run("remesh.enet", params + R"(, "allow_partial": true})", {&elephant}, {},
                   [&](delone_log_level level, const char* m) {
                     if (level == DELONE_LOG_WARNING) warnings.push_back(m);
                   });
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  EXPECT_TRUE(r.has_output);
  EXPECT_FALSE(report_of(r)["remesh"]["guarantees_hold"].get<bool>());
  // One of the warnings says so (others may follow: triangles left under min_angle).
  EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(), [](const std::string& w) {
    return w.find("allow_partial: the output is written anyway") != std::string::npos;
  }));
}

} // namespace

namespace {

TEST(RealFiles, ARunPastItsTimeLimitStopsAndWritesNothing) {
  const Mesh arm = Mesh::read(test::mesh_path("armadillo.off"));
  const auto start = std::chrono::steady_clock::now();
  RunResult r = engine().run("remesh.enet", R"({"vertices": 20000, "time_limit": 0.3})", {&arm});
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, DELONE_ERROR_OPERATION_FAILED);
  EXPECT_FALSE(r.has_output);
  EXPECT_EQ(r.message.rfind("operation 'remesh.enet' stopped at its time limit of 0.3 s (in stage '", 0), 0u)
      << r.message;
  EXPECT_LT(took, 2.0);
  // Every geometry operation and mesh.repair offer the bound.
  for (const char* op :
       {"remesh.enet", "surface.mesh", "normals.estimate", "mesh.repair", "measure.hausdorff"})
    EXPECT_NE(engine().operation(op).schema_json.find("\"time_limit\""), std::string::npos) << op;
}

} // namespace

namespace {

// The JSON chunk and the bytes of the first image of a .glb.
std::pair<nlohmann::json, std::string> glb_json_and_image(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  uint32_t json_len = 0;
  std::memcpy(&json_len, bytes.data() + 12, 4);
  const nlohmann::json doc = nlohmann::json::parse(bytes.substr(20, json_len));
  const size_t bin = 20 + json_len + 8;
  const auto& view = doc.at("bufferViews").at(doc.at("images").at(0).at("bufferView").get<size_t>());
  return {doc, bytes.substr(bin + view.value("byteOffset", size_t(0)), view.at("byteLength").get<size_t>())};
}

TEST(RealFiles, AResultOfATexturedGltfKeepsItsMaterialAndImage) {
  const std::string in = test::assimp_gltf("BoxTextured-glTF-Binary/BoxTextured.glb");
  const Mesh box = Mesh::read(in);
  RunResult r = engine().run("remesh.enet", R"({"vertices": 600})", {&box});
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  const std::string out = test::scratch("box_textured_enet.glb");
  r.output.write(out);
  const auto [doc_in, image_in] = glb_json_and_image(in);
  const auto [doc, image] = glb_json_and_image(out);
  EXPECT_EQ(doc.at("materials"), doc_in.at("materials"));
  EXPECT_EQ(doc.at("meshes").at(0).at("primitives").at(0).at("material"), 0);
  EXPECT_TRUE(doc.at("meshes").at(0).at("primitives").at(0).at("attributes").contains("TEXCOORD_0"));
  EXPECT_EQ(image, image_in); // the PNG, byte for byte
  EXPECT_EQ(image.substr(1, 3), "PNG");
}

} // namespace
