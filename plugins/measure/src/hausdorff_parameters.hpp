// measure.hausdorff's parameters, one row each in hausdorff_parameters.cpp, from which its
// schema is written.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace delone::measure {

struct HausdorffParameters {
  std::string reference; // a path; empty: the second input
  size_t samples = 200000;
  size_t seed = 1;
};

nlohmann::json hausdorff_schema();
HausdorffParameters read_hausdorff_parameters(const nlohmann::json& values);

} // namespace delone::measure
