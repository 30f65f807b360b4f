// One table per operation for its parameters: each row names a key, the member of the
// operation's parameter struct it fills, bounds, a title and a tooltip. The struct's own
// initialisers are the defaults, and the JSON Schema the engine validates and the hosts draw
// is written from the table, so the schema, the struct and its defaults cannot disagree (as
// CGAL's named parameters keep one default per option).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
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
                              std::string Params::*, std::vector<double> Params::*>;
  const char* key;
  Member member;
  const char* title;
  const char* description;
  std::optional<double> minimum = std::nullopt;
  std::optional<double> maximum = std::nullopt;
  bool exclusive_minimum = false;
  const char* choices = nullptr; // a string's allowed values, separated by |
  const char* unit = nullptr;    // x-unit: "length" (model units) or "diagonal" (relative to it)
  bool advanced = false;         // x-advanced: hosts may fold it away
  size_t items = 0;              // a list of numbers: exactly this many (0: any number)
};

template <class Params> using ParameterTable = std::vector<Parameter<Params>>;

// The schema's "properties" (an object schema titled `title`), defaults from Params{}.
template <class Params>
nlohmann::json parameter_schema(const char* title, const ParameterTable<Params>& table) {
  const Params defaults{};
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
          else
            s["type"] = "string";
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
    if (p.minimum) s[p.exclusive_minimum ? "exclusiveMinimum" : "minimum"] = *p.minimum;
    if (p.maximum) s["maximum"] = *p.maximum;
    if (p.unit) s["x-unit"] = p.unit;
    if (p.advanced) s["x-advanced"] = true;
    if (p.items) s["minItems"] = p.items, s["maxItems"] = p.items;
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
  Params out{};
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
