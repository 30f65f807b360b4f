// The C ABI called wrongly, as a careless host would: null handles, null buffers and out
// pointers, short capacities, wrong struct sizes, null strings. Every call returns an error
// with a message (or, for queries, a neutral value); none crashes.
#include "test_paths.hpp"

#include <delone/delone.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace delone;

namespace {

void expect_invalid(delone_status s, const std::string& message_part) {
  EXPECT_EQ(s, DELONE_ERROR_INVALID_ARGUMENT) << delone_last_error();
  EXPECT_NE(std::string(delone_last_error()).find(message_part), std::string::npos)
      << "message: '" << delone_last_error() << "', expected it to contain '" << message_part << "'";
}

struct Triangle {
  delone_mesh m = nullptr;
  Triangle() {
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t tri[] = {0, 1, 2};
    EXPECT_EQ(delone_mesh_create(&m), DELONE_OK);
    EXPECT_EQ(delone_mesh_set_positions(m, xyz, 3), DELONE_OK);
    EXPECT_EQ(delone_mesh_set_triangles(m, tri, 1), DELONE_OK);
  }
  ~Triangle() { delone_mesh_destroy(m); }
};

} // namespace

TEST(AbiMisuse, NullMeshHandles) {
  EXPECT_EQ(delone_mesh_vertex_count(nullptr), 0u);
  EXPECT_EQ(delone_mesh_triangle_count(nullptr), 0u);
  EXPECT_EQ(delone_mesh_attribute_count(nullptr), 0u);
  delone_mesh_destroy(nullptr);
  delone_free(nullptr);
  double xyz[9] = {};
  uint32_t tri[3] = {0, 1, 2};
  delone_mesh out = nullptr;
  EXPECT_NE(delone_mesh_clone(nullptr, &out), DELONE_OK);
  EXPECT_EQ(out, nullptr);
  EXPECT_NE(delone_mesh_set_positions(nullptr, xyz, 3), DELONE_OK);
  EXPECT_NE(delone_mesh_get_positions(nullptr, xyz, 3), DELONE_OK);
  EXPECT_NE(delone_mesh_set_triangles(nullptr, tri, 1), DELONE_OK);
  EXPECT_NE(delone_mesh_get_triangles(nullptr, tri, 1), DELONE_OK);
  delone_attribute_info info{sizeof info, nullptr, DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 0, 0};
  EXPECT_NE(delone_mesh_attribute_info(nullptr, 0, &info), DELONE_OK);
  EXPECT_NE(delone_mesh_find_attribute(nullptr, "x", DELONE_DOMAIN_VERTEX, &info), DELONE_OK);
  EXPECT_NE(delone_mesh_set_attribute(nullptr, "_x", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 1, xyz, 3),
            DELONE_OK);
  EXPECT_NE(delone_mesh_get_attribute(nullptr, "_x", DELONE_DOMAIN_VERTEX, xyz, sizeof xyz), DELONE_OK);
  EXPECT_NE(delone_mesh_remove_attribute(nullptr, "_x", DELONE_DOMAIN_VERTEX), DELONE_OK);
  EXPECT_NE(delone_mesh_write(nullptr, test::scratch("null.off").c_str(), nullptr), DELONE_OK);
  EXPECT_FALSE(std::string(delone_last_error()).empty());
}

TEST(AbiMisuse, NullBuffersAndOutPointers) {
  Triangle t;
  EXPECT_NE(delone_mesh_create(nullptr), DELONE_OK);
  EXPECT_NE(delone_mesh_clone(t.m, nullptr), DELONE_OK);
  EXPECT_NE(delone_mesh_set_positions(t.m, nullptr, 3), DELONE_OK);
  EXPECT_NE(delone_mesh_get_positions(t.m, nullptr, 3), DELONE_OK);
  EXPECT_NE(delone_mesh_set_triangles(t.m, nullptr, 1), DELONE_OK);
  EXPECT_NE(delone_mesh_get_triangles(t.m, nullptr, 1), DELONE_OK);
  EXPECT_NE(delone_mesh_set_attribute(t.m, "_x", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 1, nullptr, 3),
            DELONE_OK);
  EXPECT_NE(
      delone_mesh_set_attribute(t.m, nullptr, DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 1, nullptr, 3),
      DELONE_OK);
  EXPECT_NE(delone_mesh_attribute_info(t.m, 0, nullptr), DELONE_OK);
  EXPECT_NE(delone_mesh_read(nullptr, nullptr, nullptr), DELONE_OK);
  delone_mesh out = nullptr;
  EXPECT_NE(delone_mesh_read(nullptr, nullptr, &out), DELONE_OK);
  EXPECT_NE(delone_mesh_read(test::mesh_path("fandisk.off").c_str(), nullptr, nullptr), DELONE_OK);
  EXPECT_NE(delone_mesh_write(t.m, nullptr, nullptr), DELONE_OK);
  EXPECT_NE(delone_engine_create(nullptr, nullptr), DELONE_OK);
  EXPECT_NE(delone_job_create(nullptr), DELONE_OK);
  // Zero counts with null buffers are a valid empty set, not an error.
  EXPECT_EQ(delone_mesh_set_triangles(t.m, nullptr, 0), DELONE_OK);
  EXPECT_EQ(delone_mesh_triangle_count(t.m), 0u);
}

TEST(AbiMisuse, ShortCapacitiesAreRefusedNotOverrun) {
  Triangle t;
  // A guard value after the short buffer shows nothing was written past it.
  std::vector<double> xyz(3 * 2 + 1, -7.0);
  expect_invalid(delone_mesh_get_positions(t.m, xyz.data(), 2), "capacity");
  EXPECT_EQ(xyz.back(), -7.0);
  std::vector<uint32_t> tri(1, 99);
  expect_invalid(delone_mesh_get_triangles(t.m, tri.data(), 0), "capacity");
  EXPECT_EQ(tri[0], 99u);
  const float q[3] = {1, 2, 3};
  ASSERT_EQ(delone_mesh_set_attribute(t.m, "_q", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 1, q, 3),
            DELONE_OK);
  float back[3] = {0, 0, -7};
  expect_invalid(delone_mesh_get_attribute(t.m, "_q", DELONE_DOMAIN_VERTEX, back, 2 * sizeof(float)),
                 "bytes");
  EXPECT_EQ(back[2], -7.0f);
  // Counts that do not match the mesh.
  EXPECT_NE(delone_mesh_set_attribute(t.m, "_q", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 1, q, 2),
            DELONE_OK);
  EXPECT_NE(delone_mesh_set_attribute(t.m, "_q", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 9, q, 3),
            DELONE_OK);
  const uint32_t bad[] = {0, 1, 3};
  EXPECT_NE(delone_mesh_set_triangles(t.m, bad, 1), DELONE_OK);
  EXPECT_EQ(delone_mesh_triangle_count(t.m), 1u); // unchanged by the refused call
}

TEST(AbiMisuse, WrongStructSizes) {
  Triangle t;
  delone_attribute_info info{};
  const float q[3] = {1, 2, 3};
  ASSERT_EQ(delone_mesh_set_attribute(t.m, "_q", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 1, q, 3),
            DELONE_OK);
  for (uint32_t size : {0u, 4u}) {
    info.struct_size = size;
    expect_invalid(delone_mesh_attribute_info(t.m, 0, &info), "struct_size");
    delone_io_options io{size, nullptr, 0};
    delone_mesh out = nullptr;
    expect_invalid(delone_mesh_read(test::mesh_path("fandisk.off").c_str(), &io, &out), "struct_size");
    EXPECT_EQ(out, nullptr);
    expect_invalid(delone_mesh_write(t.m, test::scratch("size.off").c_str(), &io), "struct_size");
    delone_engine_options eo{size, DELONE_ENGINE_NO_DEFAULT_PLUGINS, nullptr};
    delone_engine e = nullptr;
    expect_invalid(delone_engine_create(&eo, &e), "struct_size");
    EXPECT_EQ(e, nullptr);
  }
  delone_engine_options eo{sizeof eo, DELONE_ENGINE_NO_DEFAULT_PLUGINS, nullptr};
  delone_engine e = nullptr;
  ASSERT_EQ(delone_engine_create(&eo, &e), DELONE_OK);
  ASSERT_EQ(delone_engine_load_plugins(e, test::plugin_dir().c_str()), DELONE_OK);
  delone_operation_info op{};
  op.struct_size = 4;
  expect_invalid(delone_engine_operation(e, 0, &op), "struct_size");
  expect_invalid(delone_engine_find_operation(e, "measure.quality", &op), "struct_size");
  delone_run_options ro{};
  ro.struct_size = 4;
  delone_report report = nullptr;
  expect_invalid(delone_run(e, "measure.quality", "{}", &t.m, 1, nullptr, &ro, &report), "struct_size");
  EXPECT_EQ(std::string(delone_last_error()), "delone_run_options.struct_size is 4, below its 1.0 size " +
                                                  std::to_string(DELONE_RUN_OPTIONS_SIZE_1_0) +
                                                  " (set it to sizeof(delone_run_options))");
  delone_report_destroy(report);
  // The 1.0 size itself is enough (a struct without its tail padding); the init helper's too.
  ro.struct_size = uint32_t(DELONE_RUN_OPTIONS_SIZE_1_0);
  EXPECT_EQ(delone_run(e, "measure.quality", "{}", &t.m, 1, nullptr, &ro, nullptr), DELONE_OK)
      << delone_last_error();
  delone_run_options_init(&ro);
  EXPECT_EQ(ro.struct_size, sizeof(delone_run_options));
  EXPECT_EQ(ro.progress, nullptr);
  EXPECT_EQ(delone_run(e, "measure.quality", "{}", &t.m, 1, nullptr, &ro, nullptr), DELONE_OK);
  delone_engine_destroy(e);
}

TEST(AbiMisuse, NullEngineOperationAndStrings) {
  EXPECT_EQ(delone_engine_operation_count(nullptr), 0u);
  EXPECT_NE(delone_engine_load_plugins(nullptr, "/tmp"), DELONE_OK);
  EXPECT_NE(delone_engine_load_log(nullptr), nullptr); // "" rather than null
  delone_operation_info op{sizeof op, nullptr, nullptr, nullptr, nullptr, nullptr, 0, 0, 0};
  EXPECT_NE(delone_engine_operation(nullptr, 0, &op), DELONE_OK);
  EXPECT_NE(delone_engine_find_operation(nullptr, "measure.quality", &op), DELONE_OK);
  char* normalized = nullptr;
  EXPECT_NE(delone_validate_params(nullptr, "measure.quality", "{}", &normalized), DELONE_OK);
  EXPECT_EQ(normalized, nullptr);
  Triangle t;
  EXPECT_NE(delone_run(nullptr, "measure.quality", "{}", &t.m, 1, nullptr, nullptr, nullptr), DELONE_OK);

  delone_engine_options eo{sizeof eo, DELONE_ENGINE_NO_DEFAULT_PLUGINS, nullptr};
  delone_engine e = nullptr;
  ASSERT_EQ(delone_engine_create(&eo, &e), DELONE_OK);
  ASSERT_EQ(delone_engine_load_plugins(e, test::plugin_dir().c_str()), DELONE_OK);
  EXPECT_NE(delone_engine_load_plugins(e, nullptr), DELONE_OK);
  EXPECT_NE(delone_engine_operation(e, 1u << 30, &op), DELONE_OK);
  EXPECT_NE(delone_engine_operation(e, 0, nullptr), DELONE_OK);
  EXPECT_NE(delone_engine_find_operation(e, nullptr, &op), DELONE_OK);
  EXPECT_NE(delone_validate_params(e, nullptr, "{}", &normalized), DELONE_OK);
  EXPECT_EQ(delone_validate_params(e, "measure.quality", "{}", nullptr), DELONE_OK); // validation only
  EXPECT_NE(delone_validate_params(e, "measure.quality", "{\"nope\": 1}", nullptr), DELONE_OK);
  EXPECT_NE(delone_validate_params(e, "measure.quality", "{not json", &normalized), DELONE_OK);
  // A number beyond a double is a parse error too (nlohmann throws out_of_range for it).
  expect_invalid(delone_validate_params(e, "measure.quality", "{\"a\": 1e99999}", &normalized),
                 "are not valid JSON");
  EXPECT_EQ(normalized, nullptr);
  delone_report report = nullptr;
  EXPECT_NE(delone_run(e, nullptr, "{}", &t.m, 1, nullptr, nullptr, &report), DELONE_OK);
  delone_report_destroy(report);
  report = nullptr;
  EXPECT_NE(delone_run(e, "measure.quality", "{}", nullptr, 1, nullptr, nullptr, &report), DELONE_OK);
  delone_report_destroy(report);
  report = nullptr;
  const delone_mesh none[1] = {nullptr};
  EXPECT_NE(delone_run(e, "measure.quality", "{}", none, 1, nullptr, nullptr, &report), DELONE_OK);
  delone_report_destroy(report);
  report = nullptr;
  EXPECT_NE(delone_run(e, "measure.quality", "[1, 2]", &t.m, 1, nullptr, nullptr, &report), DELONE_OK);
  ASSERT_NE(report, nullptr);
  EXPECT_EQ(delone_report_status(report), DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_FALSE(std::string(delone_report_message(report)).empty());
  delone_report_destroy(report);
  delone_engine_destroy(e);

  EXPECT_NE(delone_report_json(nullptr), nullptr);
  EXPECT_NE(delone_report_message(nullptr), nullptr);
  delone_report_destroy(nullptr);
  delone_job_cancel(nullptr);
  EXPECT_EQ(delone_job_cancelled(nullptr), 0);
  delone_job_destroy(nullptr);
  delone_engine_destroy(nullptr);
  EXPECT_NE(delone_status_name(static_cast<delone_status>(12345)), nullptr);
}
