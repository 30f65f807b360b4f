delone_add_plugin(voronoi
  src/voronoi_plugin.cpp
  src/diagram_operation.cpp
  src/fit_operation.cpp)
