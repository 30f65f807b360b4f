# Geometry shared by plugins: plain data in, plain data out, testable without the engine.
add_library(delone_plugin_common STATIC
  src/plugin_host.cpp
  src/mesh_topology.cpp
  src/mesh_repair.cpp
  src/mesh_invariants.cpp
  src/input_repair.cpp
  src/attribute_transfer.cpp
  src/triangle_quality.cpp
  src/surface_sampling.cpp
  src/point_neighbors.cpp
  src/morton_order.cpp
  src/normal_estimation.cpp
  src/normal_scale.cpp
  src/voronoi_poles.cpp
  src/convex_cell.cpp
  src/voronoi_covariance.cpp
  src/normal_orientation.cpp
  src/vertex_normals.cpp
  src/restricted_delaunay.cpp
  src/consistent_orientation.cpp
  src/curvature.cpp
  src/surface_metric.cpp
  src/metric_refinement.cpp
  src/farthest_point_sampling.cpp
  src/voronoi_dual.cpp
  src/feature_curves.cpp
  src/feature_edges.cpp
  src/hausdorff_distance.cpp
  src/edge_flips.cpp
  src/edge_sort.cpp
  src/edge_table.cpp
  src/triangle_fans.cpp
  src/limit_surface.cpp
  src/seg_metric.cpp
  src/voronoi_cells.cpp
  src/fine_surface.cpp
  src/seg_parameters.cpp
  src/region_colours.cpp
  src/embedding_fit.cpp)
delone_strict(delone_plugin_common)
target_include_directories(delone_plugin_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(delone_plugin_common PUBLIC delone_headers delone_geometry nlohmann_json::nlohmann_json TBB::tbb Eigen3::Eigen
  PRIVATE CGAL::CGAL CGAL::TBB_support)

# OpenSubdiv: Debian's CMake config references a libosdCPU.a it does not ship, so the shared
# library is found directly.
find_library(OSD_CPU_LIBRARY osdCPU REQUIRED)
find_path(OSD_INCLUDE_DIR opensubdiv/far/patchTable.h REQUIRED)
target_include_directories(delone_plugin_common SYSTEM PRIVATE ${OSD_INCLUDE_DIR})
target_link_libraries(delone_plugin_common PRIVATE ${OSD_CPU_LIBRARY})
