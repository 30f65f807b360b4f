// Validation of an operation's parameters against its JSON Schema (the subset Delone's
// schemas use: an object of typed properties with default, minimum/maximum,
// exclusiveMinimum/exclusiveMaximum, enum, required; unknown keys are rejected).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace delone {

// Checks that a plugin's schema is one the engine can validate against; throws
// Error(INVALID_ARGUMENT) naming the property otherwise.
void check_schema(const nlohmann::json& schema, const std::string& op_id);

// Returns `params` with defaults filled in; throws Error(INVALID_ARGUMENT) naming the key.
nlohmann::json validate_params(const nlohmann::json& schema, const nlohmann::json& params,
                               const std::string& op_id);

} // namespace delone
