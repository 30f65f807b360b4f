// voronoi.diagram's parameters, one row each in diagram_parameters.cpp, from which its schema
// is written (the SEG, input-repair and time-limit keys are added by the operation).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace delone::voronoi {

struct DiagramParameters {
  std::string metric = "euclidean";
  nlohmann::json sites = nlohmann::json::array(); // vertex ids
  size_t site_count = 100;
  std::string sampling = "enet";
  size_t seed = 1;
  bool repair_orphans = false;
  size_t repair_rounds = 20;
  double resolution = 4;
  size_t max_samples = 4000000;
  double delta = 1;
  double isophotic_scale = 0.02;
  double max_anisotropy = 0; // 10 for riemannian and labelle_shewchuk, 2 for curvature and isophotic
  int boundary_refinement = 3;
  size_t curvature_neighbors = 24;
};

nlohmann::json diagram_schema();
DiagramParameters read_diagram_parameters(const nlohmann::json& values);

} // namespace delone::voronoi
