// A parameter table writes the schema (types, defaults from the struct's initialisers, bounds,
// enums, units) and fills the struct back; remesh.enet's table agrees with the remesher's own
// defaults, `adapt` included (once a boolean in the schema and a count in the options).
#include <delone_common/parameter_table.hpp>
#include <enet_parameters.hpp>

#include <gtest/gtest.h>

namespace delone {
namespace {

struct Options {
  bool on = true;
  int steps = 3;
  size_t count = 7;
  double share = 0.25;
  std::string kind = "b";
};

const ParameterTable<Options> table = {
    {.key = "on", .member = &Options::on, .title = "On", .description = "a flag"},
    {.key = "steps",
     .member = &Options::steps,
     .title = "Steps",
     .description = "n",
     .minimum = 0,
     .maximum = 9},
    {.key = "count",
     .member = &Options::count,
     .title = "Count",
     .description = "c",
     .minimum = 0,
     .exclusive_minimum = true,
     .advanced = true},
    {.key = "share", .member = &Options::share, .title = "Share", .description = "s", .unit = "diagonal"},
    {.key = "kind", .member = &Options::kind, .title = "Kind", .description = "k", .choices = "a|b|c"},
};

TEST(ParameterTable, WritesTheSchemaFromTheStructsDefaults) {
  const nlohmann::json s = parameter_schema("Test", table);
  EXPECT_EQ(s["type"], "object");
  EXPECT_EQ(s["title"], "Test");
  const nlohmann::json& p = s["properties"];
  EXPECT_EQ(p["on"], nlohmann::json::parse(R"({"type": "boolean", "default": true, "title": "On",
                                                "description": "a flag"})"));
  EXPECT_EQ(p["steps"]["type"], "integer");
  EXPECT_EQ(p["steps"]["default"], 3);
  EXPECT_EQ(p["steps"]["minimum"], 0);
  EXPECT_EQ(p["steps"]["maximum"], 9);
  EXPECT_EQ(p["count"]["exclusiveMinimum"], 0);
  EXPECT_FALSE(p["count"].contains("minimum"));
  EXPECT_EQ(p["count"]["x-advanced"], true);
  EXPECT_EQ(p["share"]["type"], "number");
  EXPECT_EQ(p["share"]["default"], 0.25);
  EXPECT_EQ(p["share"]["x-unit"], "diagonal");
  EXPECT_EQ(p["kind"]["enum"], nlohmann::json::parse(R"(["a", "b", "c"])"));
  EXPECT_EQ(p["kind"]["default"], "b");
}

TEST(ParameterTable, FillsTheStructFromValidatedValues) {
  const Options o = read_parameters(
      table, nlohmann::json::parse(R"({"on": false, "steps": 5, "count": 2, "share": 0.5, "kind": "c"})"));
  EXPECT_FALSE(o.on);
  EXPECT_EQ(o.steps, 5);
  EXPECT_EQ(o.count, 2u);
  EXPECT_EQ(o.share, 0.5);
  EXPECT_EQ(o.kind, "c");
  EXPECT_THROW(read_parameters(table, nlohmann::json::object()), nlohmann::json::exception); // a key missing
}

TEST(ParameterTable, RemeshEnetsSchemaDefaultsAreTheRemeshersOwn) {
  const nlohmann::json schema = remesh::enet_schema();
  nlohmann::json defaults = nlohmann::json::object();
  for (const auto& [key, p] : schema["properties"].items()) {
    ASSERT_TRUE(p.contains("default")) << key;
    EXPECT_LE(p["description"].get<std::string>().size(), kMaxParameterDescription)
        << key << ": not a tooltip";
    defaults[key] = p["default"];
  }
  EXPECT_EQ(schema["properties"]["adapt"]["type"], "boolean");
  const remesh::EnetParameters read = remesh::read_enet_parameters(defaults);
  const remesh::EnetOptions plain;
  EXPECT_EQ(read.adapt, plain.adapt);
  EXPECT_TRUE(read.adapt);
  EXPECT_EQ(read.vertices, plain.vertices);
  EXPECT_EQ(read.seed, plain.seed);
  EXPECT_EQ(read.smoothing, plain.smoothing);
  EXPECT_EQ(read.min_angle, plain.min_angle);
  EXPECT_EQ(read.max_anisotropy, plain.max_anisotropy);
  EXPECT_EQ(read.metric, plain.metric);
  EXPECT_EQ(read.metric_name, "curvature");
}

} // namespace
} // namespace delone
