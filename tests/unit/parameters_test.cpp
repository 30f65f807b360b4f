// Parameters are validated against each operation's JSON Schema before a plugin sees them;
// every rejection names the key.
#include "test_paths.hpp"

#include <delone/delone.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace delone;

namespace {

class Parameters : public ::testing::Test {
protected:
  Engine engine{test::test_plugin_dir("misbehaving").c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS};

  std::string error_of(const std::string& params) {
    char* out = nullptr;
    const delone_status s = delone_validate_params(engine.get(), "test.echo", params.c_str(), &out);
    EXPECT_EQ(s, DELONE_ERROR_INVALID_ARGUMENT) << params;
    EXPECT_EQ(out, nullptr);
    return delone_last_error();
  }
};

TEST_F(Parameters, DefaultsAreFilledIn) {
  const auto j = nlohmann::json::parse(engine.validate("test.echo", R"({"mode": "fast"})"));
  EXPECT_EQ(j, nlohmann::json::parse(
                   R"({"count": 5, "ratio": 0.5, "flag": false, "mode": "fast", "weights": [1, 2]})"));
  // Integers written as 7.0 are accepted and handed on as integers.
  EXPECT_EQ(nlohmann::json::parse(engine.validate("test.echo", R"({"mode": "exact", "count": 7.0})"))["count"]
                .dump(),
            "7");
}

TEST_F(Parameters, EachRejectionNamesTheKey) {
  EXPECT_EQ(error_of(R"({"mode": "fast", "colour": 1})"),
            "unknown parameter 'colour' for 'test.echo' (known: count, flag, mode, ratio, weights)");
  EXPECT_EQ(error_of(R"({"mode": "fast", "count": "many"})"),
            "parameter 'count' of 'test.echo': expected an integer, got the string \"many\"");
  EXPECT_EQ(error_of(R"({"mode": "fast", "count": 2.5})"),
            "parameter 'count' of 'test.echo': expected an integer, got the number 2.5");
  EXPECT_EQ(error_of(R"({"mode": "fast", "count": 0})"),
            "parameter 'count' of 'test.echo': 0 is below the minimum 1");
  EXPECT_EQ(error_of(R"({"mode": "fast", "count": 101})"),
            "parameter 'count' of 'test.echo': 101 is above the maximum 100");
  EXPECT_EQ(error_of(R"({"mode": "fast", "ratio": 0})"),
            "parameter 'ratio' of 'test.echo': 0 must be greater than 0");
  EXPECT_EQ(error_of(R"({"mode": "fast", "flag": 1})"),
            "parameter 'flag' of 'test.echo': expected a boolean, got the number 1");
  EXPECT_EQ(error_of(R"({"mode": "slow"})"),
            "parameter 'mode' of 'test.echo': 'slow' is not one of fast, exact");
  EXPECT_EQ(error_of(R"({"mode": "fast", "weights": [1, "x"]})"),
            "parameter 'weights[1]' of 'test.echo': expected a number, got the string \"x\"");
  EXPECT_EQ(error_of(R"({})"), "missing required parameter 'mode' for 'test.echo'");
  EXPECT_EQ(error_of(R"([1, 2])"), "parameters of 'test.echo' must be a JSON object, got an array");
  EXPECT_EQ(error_of(R"({"mode": )").rfind("parameters of 'test.echo' are not valid JSON: ", 0), 0u);
}

TEST_F(Parameters, RunValidatesBeforeThePluginSeesThem) {
  Mesh m;
  m.set_positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  RunResult r = engine.run("test.echo", R"({"mode": "fast", "count": 1000})", {&m});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message, "parameter 'count' of 'test.echo': 1000 is above the maximum 100");
  EXPECT_EQ(nlohmann::json::parse(r.report_json).count("echo"), 0u); // the plugin never ran
  r = engine.run("test.echo", R"({"mode": "exact"})", {&m});
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  EXPECT_EQ(nlohmann::json::parse(r.report_json)["echo"]["count"], 5);
}

TEST_F(Parameters, UnknownOperationListsTheAvailableOnes) {
  char* out = nullptr;
  EXPECT_EQ(delone_validate_params(engine.get(), "remesh.nothing", "{}", &out), DELONE_ERROR_NOT_FOUND);
  EXPECT_EQ(std::string(delone_last_error()),
            "unknown operation 'remesh.nothing' (available: test.throw, "
            "test.no_mesh, test.fail, test.slow, test.silent, test.echo, test.attributes)");
}

} // namespace

// Every operation with parameters writes its schema from a table (plugins/common/
// parameter_table.hpp): every key has a default, a title and a tooltip-length description, the
// shared input-repair, time-limit and SEG keys included.
TEST(TabledParameters, EveryKeyHasADefaultAndATooltip) {
  const Engine engine;
  for (const char* id : {"remesh.enet", "normals.estimate", "mesh.repair", "measure.hausdorff",
                         "surface.mesh", "voronoi.diagram", "voronoi.fit_embedding"}) {
    const nlohmann::json schema = nlohmann::json::parse(engine.operation(id).schema_json);
    ASSERT_FALSE(schema.at("properties").empty()) << id;
    EXPECT_FALSE(schema.value("title", std::string()).empty()) << id;
    for (const auto& [key, p] : schema.at("properties").items()) {
      EXPECT_TRUE(p.contains("default")) << id << " " << key;
      EXPECT_TRUE(p.contains("title")) << id << " " << key;
      EXPECT_LE(p.value("description", std::string()).size(), 160u) << id << " " << key << ": not a tooltip";
      EXPECT_FALSE(p.value("description", std::string()).empty()) << id << " " << key;
    }
  }
  const nlohmann::json adapt =
      nlohmann::json::parse(engine.operation("remesh.enet").schema_json).at("properties").at("adapt");
  EXPECT_EQ(adapt.at("type"), "boolean");
  EXPECT_EQ(adapt.at("default"), true);
}
