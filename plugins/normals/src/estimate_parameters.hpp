// normals.estimate's parameters, one row each in estimate_parameters.cpp, from which its
// schema is written.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace delone::normals {

struct EstimateParameters {
  std::string method = "auto"; // faces for meshes, adaptive for point sets
  size_t k = 17;    // neighbours besides the point: the 18-point neighbourhoods of earlier versions
  size_t max_k = 0; // method adaptive; 0: automatic
  double radius = 0;
  int jet_degree = 2;
  int iterations = 3;
  double vcm_offset = 3;      // average spacings
  double vcm_convolution = 2; // average spacings
  size_t dtm_k = 0;
  std::string orientation = "auto"; // outward for closed meshes, the winding for open ones, mst for points
  std::vector<double> viewpoint = {0, 0, 0};
  std::string weighting = "angle";
  double feature_angle = 0;
  std::string reference = "NORMAL";
};

nlohmann::json estimate_schema();
EstimateParameters read_estimate_parameters(const nlohmann::json& values);

} // namespace delone::normals
