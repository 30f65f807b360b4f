// plugins/common's Host over the engine's real service table: an error keeps the engine's
// message across the table (ABI 1.1), and a plugin asks only for the 1.0 table's size.
#include "engine_handle.hpp"

#include <delone_common/plugin_host.hpp>

#include <gtest/gtest.h>

#include <vector>

using namespace delone;

TEST(PluginHost, AFailingServiceCallNamesTheEnginesCause) {
  const delone_services& s = engine_services();
  ASSERT_GE(s.struct_size, DELONE_SERVICES_SIZE_1_1);
  EXPECT_EQ(s.abi_minor, 1u);
  delone_mesh mesh = nullptr;
  ASSERT_EQ(s.mesh_create(&mesh), DELONE_OK);
  const std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  ASSERT_EQ(s.mesh_set_positions(mesh, xyz.data(), 3), DELONE_OK);
  const Host host(&s, nullptr);
  try {
    host.set_attribute(mesh, "_X", DELONE_DOMAIN_VERTEX, 1, {1.0f, 2.0f}); // two values, three vertices
    FAIL() << "no error";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.status(), DELONE_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(std::string(e.what()),
              "writing attribute _X failed: attribute '_X' has 2 elements, the mesh has 3 vertices");
  }
  s.mesh_destroy(mesh);
}

TEST(PluginHost, TheServiceTableGrowsAtItsEnd) {
  // 1.0's entries keep their offsets; 1.1 appends last_error.
  EXPECT_EQ(DELONE_SERVICES_SIZE_1_0, offsetof(delone_services, oracle_inside) + sizeof(void*));
  EXPECT_EQ(DELONE_SERVICES_SIZE_1_1, sizeof(delone_services));
}
