// Turning `--set key=value` and `--params file.json` into an operation's parameter object,
// typed by the operation's JSON Schema.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace delone::cli {

// --params-json, then --params (a file), then each --set, later ones overriding. Throws
// std::invalid_argument with a message naming the offending key or file.
nlohmann::json parameters_from_cli(const nlohmann::json& schema, const std::string& params_file,
                                   const std::vector<std::string>& sets, const std::string& params_json = "");

// A help page generated from the schema.
std::string help_from_schema(const std::string& id, const std::string& title, const std::string& description,
                             const nlohmann::json& schema);

} // namespace delone::cli
