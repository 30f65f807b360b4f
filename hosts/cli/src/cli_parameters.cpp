#include "cli_parameters.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace delone::cli {

nlohmann::json parameters_from_cli(const nlohmann::json& schema, const std::string& params_file,
                                   const std::vector<std::string>& sets, const std::string& params_json) {
  nlohmann::json params = nlohmann::json::object();
  if (!params_json.empty()) {
    params = nlohmann::json::parse(params_json, nullptr, false);
    if (!params.is_object()) throw std::invalid_argument("--params-json must hold a JSON object");
  }
  if (!params_file.empty()) {
    std::ifstream in(params_file);
    if (!in) throw std::invalid_argument("cannot open parameter file '" + params_file + "'");
    nlohmann::json file;
    try {
      file = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw std::invalid_argument("parameter file '" + params_file + "' is not valid JSON: " + e.what());
    }
    if (!file.is_object())
      throw std::invalid_argument("parameter file '" + params_file + "' must hold a JSON object");
    for (const auto& [k, v] : file.items())
      params[k] = v;
  }
  const nlohmann::json props = schema.value("properties", nlohmann::json::object());
  for (const std::string& s : sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--set '" + s + "': expected key=value");
    const std::string key = s.substr(0, eq), value = s.substr(eq + 1);
    const std::string type = props.contains(key) ? props[key].value("type", "") : "";
    // Values the schema says are numbers, booleans or arrays are parsed as JSON; anything that
    // does not parse is passed as a string so the engine's validator names the problem.
    if (type == "integer" || type == "number" || type == "boolean" || type == "array") {
      try {
        params[key] = nlohmann::json::parse(value);
        continue;
      } catch (const std::exception&) {
      }
    }
    params[key] = value;
  }
  return params;
}

std::string help_from_schema(const std::string& id, const std::string& title, const std::string& description,
                             const nlohmann::json& schema) {
  std::ostringstream o;
  o << id << " - " << title << "\n\n" << description << "\n\nParameters (--set key=value):\n";
  const nlohmann::json props = schema.value("properties", nlohmann::json::object());
  if (props.empty()) o << "  (none)\n";
  for (const auto& [key, p] : props.items()) {
    o << "  " << key << " (" << p.value("type", "?");
    if (p.contains("enum")) {
      o << ": ";
      bool first = true;
      for (const auto& e : p["enum"])
        o << (first ? "" : " | ") << (e.is_string() ? e.get<std::string>() : e.dump()), first = false;
    }
    if (p.contains("minimum") || p.contains("maximum"))
      o << ", range " << (p.contains("minimum") ? p["minimum"].dump() : "-inf") << " .. "
        << (p.contains("maximum") ? p["maximum"].dump() : "inf");
    if (p.contains("default")) o << ", default " << p["default"].dump();
    o << ")\n";
    if (p.contains("title")) o << "      " << p["title"].get<std::string>() << "\n";
    if (p.contains("description")) o << "      " << p["description"].get<std::string>() << "\n";
  }
  return o.str();
}

} // namespace delone::cli
