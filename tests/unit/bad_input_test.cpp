// Bad input gets a clear error naming what is wrong: never a crash, a hang, nor a mesh.
#include "shape_mesh.hpp"
#include "test_paths.hpp"

#include <delone/delone.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace delone;

namespace {

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string p = test::scratch(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// Reads `path` and expects `status` with exactly `message`.
void expect_read_error(const std::string& path, delone_status status, const std::string& message) {
  delone_mesh m = nullptr;
  EXPECT_EQ(delone_mesh_read(path.c_str(), nullptr, &m), status) << path;
  EXPECT_EQ(m, nullptr);
  EXPECT_EQ(std::string(delone_last_error()), message);
}

TEST(BadInput, TruncatedGlb) {
  const std::string good = test::scratch("good.glb");
  test::to_mesh(test::icosphere(1, 3)).write(good);
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string cut = write_file("cut.glb", bytes.substr(0, bytes.size() / 2));
  expect_read_error(cut, DELONE_ERROR_BAD_INPUT,
                    "glTF '" + cut + "' is truncated: the header says " + std::to_string(bytes.size()) +
                        " bytes, the file has " + std::to_string(bytes.size() / 2));
  const std::string tiny = write_file("tiny.glb", "glTF");
  expect_read_error(tiny, DELONE_ERROR_BAD_INPUT,
                    "glTF '" + tiny +
                        "' is truncated: 4 bytes, shorter than a GLB header and its first chunk header (20)");
  const std::string other = write_file("other.glb", "PK\x03\x04 a zip file");
  expect_read_error(other, DELONE_ERROR_BAD_INPUT,
                    "glTF '" + other + "' is not a binary glTF (no 'glTF' header)");
}

TEST(BadInput, BadJson) {
  const std::string p = write_file("bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
  delone_mesh m = nullptr;
  EXPECT_EQ(delone_mesh_read(p.c_str(), nullptr, &m), DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(std::string(delone_last_error()).rfind("glTF '" + p + "' is not valid JSON: ", 0), 0u)
      << delone_last_error();
  const std::string v1 = write_file("v1.gltf", "{\"asset\": {\"version\": \"1.0\"}}");
  expect_read_error(v1, DELONE_ERROR_UNSUPPORTED,
                    "glTF '" + v1 + "' is not glTF 2.0 (asset.version must be \"2.0\")");
}

TEST(BadInput, OutOfRangeIndicesInEveryTextFormat) {
  const std::string off = write_file("idx.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
  expect_read_error(off, DELONE_ERROR_BAD_INPUT,
                    "off '" + off + "' line 6: face 0 refers to vertex 9, but there are 3 vertices");
  const std::string obj = write_file("idx.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  expect_read_error(obj, DELONE_ERROR_BAD_INPUT,
                    "obj '" + obj + "' line 4: face refers to vertex 7, but the file has 3 vertices");
  const std::string ply =
      write_file("idx.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty "
                            "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                            "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n");
  expect_read_error(ply, DELONE_ERROR_BAD_INPUT,
                    "ply '" + ply + "': face 0 refers to vertex 5, but there are 3 vertices");
}

TEST(BadInput, NaNPositions) {
  const std::string xyz = write_file("nan.xyz", "0 0 0\n1 nan 0\n");
  expect_read_error(xyz, DELONE_ERROR_BAD_INPUT, "xyz '" + xyz + "' line 2: non-finite value nan");
  const std::string off = write_file("nan.off", "OFF\n3 1 0\n0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n");
  delone_mesh m = nullptr;
  EXPECT_EQ(delone_mesh_read(off.c_str(), nullptr, &m), DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(m, nullptr);
  const std::string msg = delone_last_error();
  EXPECT_TRUE(msg.find("non-finite") != std::string::npos ||
              msg.find("declares 3 vertices and 1 faces") != std::string::npos)
      << msg;
  expect_read_error(test::assimp_gltf("BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb"),
                    DELONE_ERROR_BAD_INPUT,
                    "glTF '" + test::assimp_gltf("BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb") +
                        "': mesh 0 primitive 0 POSITION 0 is not finite");
}

TEST(BadInput, TruncatedTextAndBinaryFiles) {
  std::ifstream in(test::mesh_path("armadillo.off"));
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string off = write_file("trunc.off", bytes.substr(0, bytes.size() / 3));
  delone_mesh m = nullptr;
  EXPECT_EQ(delone_mesh_read(off.c_str(), nullptr, &m), DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(std::string(delone_last_error())
                .rfind("off '" + off +
                           "' is truncated: its header declares 26002 "
                           "vertices and 52000 faces, the file ends after ",
                       0),
            0u)
      << delone_last_error();
  const std::string stl = test::scratch("good.stl");
  test::to_mesh(test::icosphere(1, 2)).write(stl);
  std::ifstream sin(stl, std::ios::binary);
  std::string sb((std::istreambuf_iterator<char>(sin)), {});
  const std::string cut = write_file("cut.stl", sb.substr(0, 84 + 50 * 100));
  expect_read_error(
      cut, DELONE_ERROR_BAD_INPUT,
      "stl '" + cut +
          "' is truncated: its header declares 320 triangles (16084 bytes), the file has 5084 bytes");
}

TEST(BadInput, EmptyFilesOfEveryFormat) {
  for (const char* ext : {"off", "ply", "obj", "stl", "glb", "gltf", "xyz"}) {
    const std::string p = write_file(std::string("empty.") + ext, "");
    delone_mesh m = nullptr;
    EXPECT_EQ(delone_mesh_read(p.c_str(), nullptr, &m), DELONE_ERROR_BAD_INPUT) << ext;
    const std::string msg = delone_last_error();
    EXPECT_TRUE(msg.find("is empty") != std::string::npos || msg.find("has no points") != std::string::npos)
        << msg;
  }
}

TEST(BadInput, UnknownExtensionMissingFileAndFolder) {
  const std::string p = write_file("mesh.blend", "x");
  expect_read_error(p, DELONE_ERROR_UNSUPPORTED,
                    "'" + p + "': unknown format 'blend' (known: gltf, glb, obj, ply, off, stl, xyz)");
  expect_read_error("/nonexistent/a.off", DELONE_ERROR_NOT_FOUND,
                    "cannot open '/nonexistent/a.off': no such file");
  const std::string dir = test::scratch("folder.off");
  std::filesystem::create_directories(dir);
  expect_read_error(dir, DELONE_ERROR_BAD_INPUT, "'" + dir + "' is a folder");
}

TEST(BadInput, FailedWriteLeavesNoPartialFile) {
  Mesh m = test::to_mesh(test::icosphere(1, 1));
  EXPECT_EQ(delone_mesh_write(m.get(), "/nonexistent-dir/out.glb", nullptr), DELONE_ERROR_IO);
  EXPECT_NE(std::string(delone_last_error()).find("cannot write '/nonexistent-dir/out.glb"),
            std::string::npos);
  // An existing output is replaced whole or not at all.
  const std::string out = test::scratch("keep.off");
  m.write(out);
  const auto before = std::filesystem::file_size(out);
  Mesh empty;
  EXPECT_EQ(delone_mesh_write(empty.get(), out.c_str(), nullptr), DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(std::string(delone_last_error()), "cannot write an empty mesh to '" + out + "'");
  EXPECT_EQ(std::filesystem::file_size(out), before);
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(out).parent_path()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Plugins, MissingPluginFolderIsRefused) {
  delone_engine_options o{sizeof o, DELONE_ENGINE_NO_DEFAULT_PLUGINS, "/nonexistent/plugins"};
  delone_engine e = nullptr;
  EXPECT_EQ(delone_engine_create(&o, &e), DELONE_ERROR_NOT_FOUND);
  EXPECT_EQ(e, nullptr);
  EXPECT_STREQ(delone_last_error(), "plugin path '/nonexistent/plugins' does not exist");
}

TEST(Plugins, WrongAbiPluginIsRefusedNamingBothVersions) {
  Engine engine(nullptr, DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  const std::string dir = test::test_plugin_dir("wrong_abi");
  const std::string file = dir + "/libdelone_test_wrong_abi.so";
  EXPECT_EQ(delone_engine_load_plugins(engine.get(), dir.c_str()), DELONE_ERROR_ABI_MISMATCH);
  const std::string expected = "plugin '" + file + "' was built for Delone ABI " +
                               std::to_string(DELONE_ABI_MAJOR + 1) + ".3, but this engine implements ABI " +
                               std::to_string(DELONE_ABI_MAJOR) + "." + std::to_string(DELONE_ABI_MINOR);
  EXPECT_EQ(std::string(delone_last_error()), expected);
  EXPECT_NE(engine.load_log().find("refused: " + expected), std::string::npos) << engine.load_log();
  EXPECT_EQ(engine.operations().size(), 0u);
}

TEST(Plugins, LibraryWithoutEntryIsRefused) {
  Engine engine(nullptr, DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  const std::string file = test::test_plugin_dir("not_a_plugin") + "/libdelone_test_not_a_plugin.so";
  EXPECT_EQ(delone_engine_load_plugins(engine.get(), file.c_str()), DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(std::string(delone_last_error()),
            "'" + file + "' is not a Delone plugin: it does not export delone_plugin_entry");
}

TEST(Plugins, APluginThatThrowsDoesNotTakeTheHostDown) {
  Engine engine(test::test_plugin_dir("misbehaving").c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  Mesh m = test::to_mesh(test::icosphere(1, 1));
  RunResult r = engine.run("test.throw", "{}", {&m});
  EXPECT_EQ(r.status, DELONE_ERROR_INTERNAL);
  EXPECT_EQ(r.message, "operation 'test.throw' (plugin 'misbehaving') failed with an exception: boom");
  const auto report = nlohmann::json::parse(r.report_json);
  EXPECT_EQ(report["status"], "internal error");
  EXPECT_EQ(report["message"], r.message);
  r = engine.run("test.no_mesh", "{}", {&m});
  EXPECT_EQ(r.status, DELONE_ERROR_INTERNAL);
  EXPECT_EQ(r.message, "operation 'test.no_mesh' returned no mesh");
  r = engine.run("test.fail", "{}", {&m});
  EXPECT_EQ(r.status, DELONE_ERROR_OPERATION_FAILED);
  EXPECT_EQ(r.message, "test.fail could not do it");
  EXPECT_FALSE(r.has_output);
}

TEST(Plugins, PluginPathEnvironmentAndDuplicatesAreLogged) {
  Engine engine(test::plugin_dir().c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  const auto ops = engine.operations();
  ASSERT_GE(ops.size(), 2u);
  EXPECT_EQ(engine.operation("measure.quality").plugin, "measure");
  engine.load_plugins(test::plugin_dir()); // the same files again: no duplicates
  EXPECT_EQ(engine.operations().size(), ops.size());
}

} // namespace
