// One table per operation for its parameters: each row names a key, the member of the
// operation's parameter struct it fills, bounds, a title and a tooltip. The struct's own
// initialisers are the defaults, and the JSON Schema the engine validates and the hosts draw
// is written from the table, so the schema, the struct and its defaults cannot disagree (as
// CGAL's named parameters keep one default per option).
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace delone {

// Tooltips stay this short; the long text belongs in the plugin's README.
constexpr size_t kMaxParameterDescription = 160;

template <class Params> struct Parameter {
  using Member = std::variant<bool Params::*, int Params::*, size_t Params::*, double Params::*,
                              std::string Params::*, std::vector<double> Params::*, nlohmann::json Params::*>;
  const char* key;
  Member member;
  const char* title;
  const char* description;
  std::optional<double> minimum = std::nullopt;
  std::optional<double> maximum = std::nullopt;
  bool exclusive_minimum = false;
  const char* choices = nullptr;     // a string's allowed values, separated by |
  const char* unit = nullptr;        // x-unit: "length" (model units) or "diagonal" (relative to it)
  bool advanced = false;             // x-advanced: hosts may fold it away
  size_t length = 0;                 // a list: exactly this many entries (0: any number)
  const char* item_schema = nullptr; // a list held as JSON: the schema of its entries
};

template <class Params> using ParameterTable = std::vector<Parameter<Params>>;

// An operation's table from its groups of rows (as its README groups the keys), in order.
template <class Params>
ParameterTable<Params> concatenate(std::initializer_list<ParameterTable<Params>> groups) {
  ParameterTable<Params> rows;
  for (const ParameterTable<Params>& g : groups)
    rows.insert(rows.end(), g.begin(), g.end());
  return rows;
}

// A whole number as a JSON integer (3, not 3.0: messages and reports quote the schema's bounds
// and defaults as the user wrote them).
inline nlohmann::json schema_number(double x) {
  if (x == std::floor(x) && std::abs(x) < 9007199254740992.0) return static_cast<int64_t>(x);
  return x;
}

// Rows more than one operation shares, with one text.
template <class Params> Parameter<Params> isophotic_scale_parameter(double Params::*member) {
  return {.key = "isophotic_scale",
          .member = member,
          .title = "Isophotic scale",
          .description = "isophotic: s in I + s^2 III, relative to the bounding-box diagonal.",
          .minimum = 0,
          .maximum = 100,
          .exclusive_minimum = true,
          .unit = "diagonal"};
}

// The schema's "properties" (an object schema titled `title`), defaults from Params{}.
template <class Params>
nlohmann::json parameter_schema(const char* title, const ParameterTable<Params>& table) {
  const Params defaults; // default-initialised: the members' own initialisers
  nlohmann::json properties = nlohmann::json::object();
  for (const Parameter<Params>& p : table) {
    nlohmann::json s = nlohmann::json::object();
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(defaults.*member)>;
          if constexpr (std::is_same_v<T, bool>)
            s["type"] = "boolean";
          else if constexpr (std::is_integral_v<T>)
            s["type"] = "integer";
          else if constexpr (std::is_floating_point_v<T>)
            s["type"] = "number";
          else if constexpr (std::is_same_v<T, std::vector<double>>)
            s["type"] = "array", s["items"] = {{"type", "number"}};
          else if constexpr (std::is_same_v<T, nlohmann::json>)
            s["type"] = "array", s["items"] = nlohmann::json::parse(p.item_schema ? p.item_schema : "{}");
          else
            s["type"] = "string";
          if constexpr (std::is_floating_point_v<T>)
            s["default"] = schema_number(defaults.*member);
          else if constexpr (std::is_same_v<T, std::vector<double>>) {
            nlohmann::json list = nlohmann::json::array();
            for (double x : defaults.*member)
              list.push_back(schema_number(x));
            s["default"] = std::move(list);
          } else
            s["default"] = defaults.*member;
        },
        p.member);
    if (p.choices) {
      nlohmann::json values = nlohmann::json::array();
      for (std::string_view rest = p.choices;;) {
        const size_t bar = rest.find('|');
        values.push_back(std::string(rest.substr(0, bar)));
        if (bar == std::string_view::npos) break;
        rest.remove_prefix(bar + 1);
      }
      s["enum"] = std::move(values);
    }
    if (p.minimum) s[p.exclusive_minimum ? "exclusiveMinimum" : "minimum"] = schema_number(*p.minimum);
    if (p.maximum) s["maximum"] = schema_number(*p.maximum);
    if (p.unit) s["x-unit"] = p.unit;
    if (p.advanced) s["x-advanced"] = true;
    if (p.length) s["minItems"] = p.length, s["maxItems"] = p.length;
    s["title"] = p.title;
    s["description"] = p.description;
    properties[p.key] = std::move(s);
  }
  return {{"type", "object"}, {"title", title}, {"properties", std::move(properties)}};
}

// Params filled from parameters the engine validated against that schema (so every key is
// there, within its bounds).
template <class Params>
Params read_parameters(const ParameterTable<Params>& table, const nlohmann::json& values) {
  Params out;
  for (const Parameter<Params>& p : table)
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(out.*member)>;
          out.*member = values.at(p.key).template get<T>();
        },
        p.member);
  return out;
}

} // namespace delone
