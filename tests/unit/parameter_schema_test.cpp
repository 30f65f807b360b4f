// The engine's checks of a plugin's schema (untrusted input: fuzz_parameters found these) and
// of parameter values at the edge of their types.
#include "parameter_schema.hpp"

#include <delone_formats/error.hpp>

#include <gtest/gtest.h>

#include <string>

namespace {

std::string schema_error(const char* text) {
  try {
    delone::check_schema(nlohmann::json::parse(text), "t.op");
  } catch (const delone::Error& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(ParameterSchema, KeywordsOfTheWrongTypeAreRefusedByName) {
  EXPECT_EQ(schema_error(R"({"type": "object", "properties": {"k": {"type": "number", "minimum": "a"}}})"),
            "schema of 't.op': property 'k' has a minimum that is not a number");
  EXPECT_EQ(schema_error(R"({"type": "object", "properties": {"k": {"type": 7}}})"),
            "schema of 't.op': property 'k' has unsupported type '7'");
  EXPECT_EQ(schema_error(R"({"type": "object", "properties": {"k": {"type": "array", "items": 3}}})"),
            "schema of 't.op': property 'k[]' is not an object");
  EXPECT_EQ(schema_error(R"({"type": "object", "properties": {"k": {"type": "array", "minItems": -1}}})"),
            "schema of 't.op': property 'k' has a minItems that is not a count");
  EXPECT_EQ(schema_error(R"({"type": "object", "properties": {"k": {"type": "string", "enum": "a"}}})"),
            "schema of 't.op': property 'k' has an enum that is not a list");
  EXPECT_EQ(schema_error(R"({"type": "object", "required": [1], "properties": {}})"),
            "schema of 't.op': required is not a list of names");
  EXPECT_EQ(schema_error(R"({"type": "object", "properties": {"k": {"type": "integer", "default": 3}}})"),
            "");
  // The schema's own type a number (fuzz_parameters, 2026-12-22): refused, not a type_error.
  EXPECT_EQ(schema_error(R"({"type": 4444444444444444444444, "title": "x"})"),
            "schema of 't.op' is not an object schema");
  EXPECT_EQ(schema_error(R"({"type": ["object"]})"), "schema of 't.op' is not an object schema");
}

TEST(ParameterSchema, AnOptionalKeyWithoutADefaultIsRefused) {
  EXPECT_EQ(schema_error(R"({"type": "object", "properties": {"k": {"type": "number", "minimum": 0}}})"),
            "schema of 't.op': optional parameter 'k' has no default (give it one, or list it in required)");
  EXPECT_EQ(schema_error(R"({"type": "object", "required": ["k"], "properties": {"k": {"type": "number"}}})"),
            "");
  EXPECT_EQ(schema_error(R"({"type": "object", "properties": {"k": {"type": "boolean", "default": false}}})"),
            "");
}

TEST(ParameterSchema, AnIntegerBeyondInt64IsRefused) {
  const auto schema =
      nlohmann::json::parse(R"({"type": "object", "properties": {"n": {"type": "integer"}}})");
  try {
    delone::validate_params(schema, nlohmann::json::parse(R"({"n": 1e300})"), "t.op");
    FAIL() << "accepted";
  } catch (const delone::Error& e) {
    EXPECT_EQ(std::string(e.what()), "parameter 'n' of 't.op': 1e+300 is too large for an integer");
  }
  EXPECT_EQ(delone::validate_params(schema, nlohmann::json::parse(R"({"n": 3.0})"), "t.op")["n"], 3);
}
