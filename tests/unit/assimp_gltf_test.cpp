// Debian's assimp-testmodels: the valid glTF 2.0 samples load with the right counts, the
// deliberately invalid ones are rejected (or handled) with a message saying what is wrong.
#include "test_paths.hpp"

#include <delone/delone.hpp>

#include <gtest/gtest.h>

using namespace delone;

namespace {

struct Valid {
  const char* file;
  size_t vertices, triangles;
};

class AssimpValid : public ::testing::TestWithParam<Valid> {};

TEST_P(AssimpValid, LoadsWithTheRightCounts) {
  const Valid v = GetParam();
  const Mesh m = Mesh::read(test::assimp_gltf(v.file));
  EXPECT_EQ(m.vertex_count(), v.vertices);
  EXPECT_EQ(m.triangle_count(), v.triangles);
}

// Counts: every primitive instantiated by the default scene's nodes (instanced meshes count
// once per instance), as the Khronos validator's totalVertexCount/totalTriangleCount.
INSTANTIATE_TEST_SUITE_P(
    Samples, AssimpValid,
    ::testing::Values(Valid{"2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 84657, 121496},
                      Valid{"BoxTextured-glTF/BoxTextured.gltf", 24, 12},
                      Valid{"BoxTextured-glTF-Binary/BoxTextured.glb", 24, 12},
                      Valid{"BoxTextured-glTF-Embedded/BoxTextured.gltf", 24, 12},
                      Valid{"BoxTexcoords-glTF/boxTexcoords.gltf", 24, 12},
                      Valid{"glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", 24, 12},
                      Valid{"ClearCoat-glTF/ClearCoatTest.gltf", 20106, 37116},
                      Valid{"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf", 4, 2},
                      Valid{"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", 4, 2},
                      Valid{"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", 6, 2},
                      Valid{"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", 1024, 0}),
    [](const auto& info) { return "case" + std::to_string(info.index); });

struct Invalid {
  const char* file;
  delone_status status;
  const char* message; // what the message must contain, after the file name
};

class AssimpInvalid : public ::testing::TestWithParam<Invalid> {};

TEST_P(AssimpInvalid, RejectedWithAClearMessage) {
  const Invalid v = GetParam();
  const std::string path = test::assimp_gltf(v.file);
  delone_mesh m = nullptr;
  EXPECT_EQ(delone_mesh_read(path.c_str(), nullptr, &m), v.status);
  EXPECT_EQ(m, nullptr);
  const std::string msg = delone_last_error();
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find(v.message), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Samples, AssimpInvalid,
    ::testing::Values(
        Invalid{"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", DELONE_ERROR_BAD_INPUT,
                "mesh 0 primitive 0 POSITION 0 is not finite"},
        Invalid{"IndexOutOfRange/IndexOutOfRange.gltf", DELONE_ERROR_BAD_INPUT,
                "index 255 at position 0 is out of range (24 vertices)"},
        Invalid{"IndexOutOfRange/AllIndicesOutOfRange.gltf", DELONE_ERROR_BAD_INPUT,
                "is out of range (24 vertices)"},
        Invalid{"IncorrectVertexArrays/Cube.gltf", DELONE_ERROR_BAD_INPUT,
                "has 35 indices, not a multiple of 3"},
        Invalid{"MissingBin/BoxTextured.gltf", DELONE_ERROR_BAD_INPUT, "File not found : BoxTextured0.bin"},
        Invalid{"RecursiveNodes/RecursiveNodes.gltf", DELONE_ERROR_BAD_INPUT,
                "node 0 is its own ancestor (a cycle)"},
        Invalid{"draco/2CylinderEngine.gltf", DELONE_ERROR_UNSUPPORTED,
                "requires extension KHR_draco_mesh_compression, which Delone does not support"},
        Invalid{"BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", DELONE_ERROR_UNSUPPORTED,
                "requires extension KHR_technique_webgl"},
        Invalid{"TestNoRootNode/NoScene.gltf", DELONE_ERROR_BAD_INPUT, "the file has no meshes"},
        Invalid{"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf",
                DELONE_ERROR_UNSUPPORTED, "has only line primitives"}),
    [](const auto& info) { return "case" + std::to_string(info.index); });

// Files with schema type errors that tinygltf tolerates: each either loads the box or fails
// with a message, and never crashes.
TEST(AssimpWrongTypes, LoadOrFailCleanly) {
  for (const char* f :
       {"wrongTypes/badArray.gltf", "wrongTypes/badExtension.gltf", "wrongTypes/badNumber.gltf",
        "wrongTypes/badObject.gltf", "wrongTypes/badString.gltf", "wrongTypes/badUint.gltf",
        "SchemaFailures/sceneWrongType.gltf", "BoxBadNormals-glTF-Binary/BoxBadNormals.glb"}) {
    delone_mesh m = nullptr;
    const delone_status s = delone_mesh_read(test::assimp_gltf(f).c_str(), nullptr, &m);
    if (s == DELONE_OK) {
      EXPECT_EQ(delone_mesh_triangle_count(m), 12u) << f;
      delone_mesh_destroy(m);
    } else {
      EXPECT_GT(std::string(delone_last_error()).size(), 10u) << f;
    }
  }
}

} // namespace
