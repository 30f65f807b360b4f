#include "parameter_schema.hpp"

#include <delone_formats/error.hpp>

#include <algorithm>
#include <cmath>

namespace delone {
namespace {

const char* kTypes[] = {"integer", "number", "boolean", "string", "array"};

// A schema's "type": a plugin's schema is untrusted, and json::value() throws a type_error
// (not a refusal) on a type that is not a string.
std::string type_of(const nlohmann::json& schema) {
  const auto t = schema.find("type");
  return t != schema.end() && t->is_string() ? t->get<std::string>() : std::string();
}

std::string describe(const nlohmann::json& v) {
  if (v.is_string()) return "the string " + v.dump();
  if (v.is_boolean()) return std::string("the boolean ") + (v.get<bool>() ? "true" : "false");
  if (v.is_number()) return "the number " + v.dump();
  if (v.is_null()) return "null";
  if (v.is_array()) return "an array";
  return "an object";
}

std::string join_enum(const nlohmann::json& e) {
  std::string s;
  for (const auto& x : e)
    s += (s.empty() ? "" : ", ") + (x.is_string() ? x.get<std::string>() : x.dump());
  return s;
}

bool type_matches(const std::string& type, const nlohmann::json& v) {
  if (type == "integer") {
    if (v.is_number_integer()) return true;
    if (v.is_number_float()) {
      const double d = v.get<double>();
      return std::isfinite(d) && std::floor(d) == d;
    }
    return false;
  }
  if (type == "number") return v.is_number();
  if (type == "boolean") return v.is_boolean();
  if (type == "string") return v.is_string();
  if (type == "array") return v.is_array();
  return false;
}

void check_value(const std::string& key, const nlohmann::json& prop, const nlohmann::json& v,
                 const std::string& op_id) {
  const std::string where = "parameter '" + key + "' of '" + op_id + "'";
  const std::string type = type_of(prop);
  if (!type_matches(type, v))
    fail(DELONE_ERROR_INVALID_ARGUMENT, where + ": expected " +
                                            (type == "integer" ? "an integer"
                                             : type == "array" ? "an array"
                                                               : "a " + type) +
                                            ", got " + describe(v));
  if (type == "integer" || type == "number") {
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(DELONE_ERROR_INVALID_ARGUMENT, where + ": must be finite");
    if (type == "integer" && v.is_number_float() && std::abs(d) >= 9.2e18)
      fail(DELONE_ERROR_INVALID_ARGUMENT, where + ": " + v.dump() + " is too large for an integer");
    if (prop.contains("minimum") && d < prop["minimum"].get<double>())
      fail(DELONE_ERROR_INVALID_ARGUMENT,
           where + ": " + v.dump() + " is below the minimum " + prop["minimum"].dump());
    if (prop.contains("maximum") && d > prop["maximum"].get<double>())
      fail(DELONE_ERROR_INVALID_ARGUMENT,
           where + ": " + v.dump() + " is above the maximum " + prop["maximum"].dump());
    if (prop.contains("exclusiveMinimum") && d <= prop["exclusiveMinimum"].get<double>())
      fail(DELONE_ERROR_INVALID_ARGUMENT,
           where + ": " + v.dump() + " must be greater than " + prop["exclusiveMinimum"].dump());
    if (prop.contains("exclusiveMaximum") && d >= prop["exclusiveMaximum"].get<double>())
      fail(DELONE_ERROR_INVALID_ARGUMENT,
           where + ": " + v.dump() + " must be less than " + prop["exclusiveMaximum"].dump());
  }
  if (type == "array" && prop.contains("items")) {
    for (size_t i = 0; i < v.size(); ++i)
      check_value(key + "[" + std::to_string(i) + "]", prop["items"], v[i], op_id);
    if (prop.contains("minItems") && v.size() < prop["minItems"].get<size_t>())
      fail(DELONE_ERROR_INVALID_ARGUMENT, where + ": needs at least " + prop["minItems"].dump() + " items");
    if (prop.contains("maxItems") && v.size() > prop["maxItems"].get<size_t>())
      fail(DELONE_ERROR_INVALID_ARGUMENT, where + ": takes at most " + prop["maxItems"].dump() + " items");
  }
  if (prop.contains("enum")) {
    bool found = false;
    for (const auto& e : prop["enum"])
      found |= (e == v);
    if (!found)
      fail(DELONE_ERROR_INVALID_ARGUMENT, where + ": " +
                                              (v.is_string() ? "'" + v.get<std::string>() + "'" : v.dump()) +
                                              " is not one of " + join_enum(prop["enum"]));
  }
}

// The keywords check_value reads have the types it reads them as (a plugin's schema is
// untrusted input: fuzz_parameters found a string "minimum" escaping as a JSON type error).
void check_property(const std::string& key, const nlohmann::json& prop, const std::string& op_id) {
  const auto bad = [&](const std::string& what) {
    fail(DELONE_ERROR_INVALID_ARGUMENT, "schema of '" + op_id + "': property '" + key + "' " + what);
  };
  if (!prop.is_object()) bad("is not an object");
  const auto type_it = prop.find("type");
  const std::string type = type_of(prop);
  bool known = false;
  for (const char* t : kTypes)
    known |= (type == t);
  if (!known) bad("has unsupported type '" + (type_it == prop.end() ? std::string() : type_it->dump()) + "'");
  for (const char* bound : {"minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"})
    if (const auto b = prop.find(bound); b != prop.end() && !b->is_number())
      bad(std::string("has a ") + bound + " that is not a number");
  for (const char* count : {"minItems", "maxItems"})
    if (const auto c = prop.find(count); c != prop.end() && !c->is_number_unsigned())
      bad(std::string("has a ") + count + " that is not a count");
  if (const auto e = prop.find("enum"); e != prop.end() && !e->is_array())
    bad("has an enum that is not a list");
  if (const auto i = prop.find("items"); i != prop.end()) check_property(key + "[]", *i, op_id);
}

} // namespace

void check_schema(const nlohmann::json& schema, const std::string& op_id) {
  if (!schema.is_object() || type_of(schema) != "object")
    fail(DELONE_ERROR_INVALID_ARGUMENT, "schema of '" + op_id + "' is not an object schema");
  if (const auto r = schema.find("required");
      r != schema.end() &&
      (!r->is_array() || !std::all_of(r->begin(), r->end(), [](const auto& k) { return k.is_string(); })))
    fail(DELONE_ERROR_INVALID_ARGUMENT, "schema of '" + op_id + "': required is not a list of names");
  if (!schema.contains("properties")) return;
  if (!schema["properties"].is_object())
    fail(DELONE_ERROR_INVALID_ARGUMENT, "schema of '" + op_id + "': properties is not an object");
  const nlohmann::json required = schema.value("required", nlohmann::json::array());
  for (const auto& [key, prop] : schema["properties"].items()) {
    check_property(key, prop, op_id);
    if (prop.contains("default"))
      check_value(key, prop, prop["default"], op_id + " (its default)");
    else if (std::find(required.begin(), required.end(), key) == required.end())
      // A host cannot show, and a run cannot use, a value nobody chose: an optional key
      // without a default would reach the plugin absent.
      fail(DELONE_ERROR_INVALID_ARGUMENT, "schema of '" + op_id + "': optional parameter '" + key +
                                              "' has no default (give it one, or list it in required)");
  }
}

nlohmann::json validate_params(const nlohmann::json& schema, const nlohmann::json& params,
                               const std::string& op_id) {
  if (!params.is_object())
    fail(DELONE_ERROR_INVALID_ARGUMENT,
         "parameters of '" + op_id + "' must be a JSON object, got " + describe(params));
  const nlohmann::json props = schema.value("properties", nlohmann::json::object());
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, value] : params.items()) {
    if (!props.contains(key)) {
      std::string known;
      for (const auto& [k, p] : props.items())
        known += (known.empty() ? "" : ", ") + k;
      fail(DELONE_ERROR_INVALID_ARGUMENT, "unknown parameter '" + key + "' for '" + op_id +
                                              "' (known: " + (known.empty() ? "none" : known) + ")");
    }
    check_value(key, props[key], value, op_id);
    // Integers given as 3.0 are stored as integers so plugins can read them as such.
    if (type_of(props[key]) == "integer" && value.is_number_float())
      out[key] = static_cast<int64_t>(value.get<double>());
    else
      out[key] = value;
  }
  for (const auto& [key, prop] : props.items())
    if (!out.contains(key) && prop.contains("default")) out[key] = prop["default"];
  if (schema.contains("required"))
    for (const auto& r : schema["required"])
      if (!out.contains(r.get<std::string>()))
        fail(DELONE_ERROR_INVALID_ARGUMENT,
             "missing required parameter '" + r.get<std::string>() + "' for '" + op_id + "'");
  return out;
}

} // namespace delone
