// remesh.enet's parameters: the options of the remesher plus the keys only the operation reads,
// one row each in enet_parameters.cpp, from which its schema is written.
#pragma once

#include "enet_remesher.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace delone::remesh {

struct EnetParameters : EnetOptions {
  std::string metric_name = "curvature"; // the key "metric"; anisotropic and seg included
  std::string subdivision = "none";
  size_t hausdorff_samples = 200000;
};

// The operation's own properties (the SEG and input-repair ones are added by the operation).
nlohmann::json enet_schema();
EnetParameters read_enet_parameters(const nlohmann::json& values);

} // namespace delone::remesh
