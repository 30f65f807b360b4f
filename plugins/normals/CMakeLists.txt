delone_add_plugin(normals
  src/normals_plugin.cpp
  src/estimate_operation.cpp
  src/estimate_parameters.cpp)
