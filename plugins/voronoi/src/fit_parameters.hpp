// voronoi.fit_embedding's parameters: the square fit's options and the keys of the graph, the
// output square and the surface fit, one row each in fit_parameters.cpp, from which its schema
// is written.
#pragma once

#include <delone_common/embedding_fit.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace delone::voronoi {

struct FitParameters : EmbeddingFitOptions {
  nlohmann::json graph = nlohmann::json::array();        // edges [a, b, L]
  nlohmann::json graph_points = nlohmann::json::array(); // points [u, v]
  std::string graph_file;
  size_t resolution = 64;
  std::string length_attribute;
  double position_scale = 1;
};

nlohmann::json fit_schema();
FitParameters read_fit_parameters(const nlohmann::json& values);

} // namespace delone::voronoi
