// surface.mesh's parameters, one row each in mesh_parameters.cpp, from which its schema is
// written (the shared input-repair and time-limit keys are added by the operation).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace delone::surface {

struct SurfaceParameters {
  std::string domain = "mesh";
  std::string surface = "sphere";
  std::string expression;
  std::vector<double> bounding_centre = {0, 0, 0};
  double bounding_radius = 2;
  std::string image;
  std::string grid;
  double iso = 0;
  std::string inside = "auto";
  std::string method = "implicit";
  size_t k = 12;
  double mass = 0.001;
  double level = 0;
  double angle = 30;
  double size = 0.05;
  std::string size_attribute;
  std::string size_expression;
  double distance = 0.005;
  size_t max_vertices = 1000000;
  size_t hausdorff_samples = 100000;
  double feature_angle = 0;
  nlohmann::json feature_polylines = nlohmann::json::array(); // lists of [x, y, z]
  bool manifold = true;
};

nlohmann::json surface_schema();
SurfaceParameters read_surface_parameters(const nlohmann::json& values);

} // namespace delone::surface
