delone_add_plugin(voronoi
  src/voronoi_plugin.cpp
  src/diagram_operation.cpp
  src/diagram_parameters.cpp
  src/fit_operation.cpp
  src/fit_parameters.cpp)
