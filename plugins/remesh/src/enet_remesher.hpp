// remesh.enet's algorithm on plain data: curvature, metric, fine sampling, greedy
// farthest-point net, Voronoi dual and its repair. The operation (enet_operation.cpp) adds the
// engine: parameters, progress, the report, the Hausdorff measurement.
#pragma once

#include "angle_repair.hpp"
#include "vertex_fit.hpp"

#include <delone_common/farthest_point_sampling.hpp>
#include <delone_common/fine_surface.hpp>
#include <delone_common/limit_surface.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/surface_metric.hpp>
#include <delone_common/voronoi_dual.hpp>

#include <functional>
#include <optional>
#include <string>

namespace delone::remesh {

// The fine sampling's options (metric, target, resolution, kept curves) and the net's own.
struct EnetOptions : FineSurfaceOptions {
  uint64_t seed = 1;
  size_t repair_rounds = 60;
  bool adapt = true;         // error-driven insertion rounds after the greedy net
  double error_share = 0.05; // with adapt: the share of the vertex count they place
  size_t smoothing = 1;      // Lloyd steps on the greedy sites
  double flip_angle = 10;    // angle-improving flips between faces this close to coplanar (0: none)
  double min_angle = 20;     // triangles with a smaller angle are repaired by local operations (0: none)
  bool fit = true;           // vertices moved off the input to balance the error on both sides
};

struct EnetResult {
  SurfaceMesh mesh;            // the net's sites connected by the dual
  std::vector<float> epsilon;  // per output vertex: its Voronoi cell's circumradius
  std::vector<uint32_t> sites; // fine vertex of each output vertex
  FineSurface fine;
  MetricGraph graph;
  std::vector<uint32_t> owner;  // nearest site of each fine vertex
  std::vector<double> distance; // distance of each fine vertex to its site
  double estimated_epsilon = 0; // the epsilon the fine sampling was made for
  double covering_radius = 0;   // max over fine vertices of the distance to the net
  double greedy_radius = 0;     // distance of the last greedy site when inserted
  double packing_radius = 0;    // min distance between two sites
  size_t greedy_sites = 0, seed_sites = 0, repair_sites = 0, repair_rounds = 0, error_sites = 0;
  size_t orphans_repaired = 0, non_disk_repaired = 0, non_manifold_repaired = 0;
  size_t flips = 0;
  AngleRepairStats angle_repair;
  VertexFitStats fit;
  bool repaired = false; // the dual became a 2-manifold within the rounds
  double metric_area = 0;
};

// Greedy net, dual and repair on a fine surface.
EnetResult build_enet(FineSurface fine, const EnetOptions& options, double estimated_epsilon,
                      const StageFn& stage);

} // namespace delone::remesh
