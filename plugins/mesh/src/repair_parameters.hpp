// mesh.repair's parameters: the repair's options and the seam choice, one row each in
// repair_parameters.cpp, from which its schema is written.
#pragma once

#include <delone_common/mesh_repair.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace delone::mesh {

struct RepairParameters : RepairOptions {
  std::string seams = "keep";
};

nlohmann::json repair_schema();
RepairParameters read_repair_parameters(const nlohmann::json& values);

} // namespace delone::mesh
