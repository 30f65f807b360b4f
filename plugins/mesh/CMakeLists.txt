delone_add_plugin(mesh
  src/mesh_plugin.cpp
  src/repair_operation.cpp
  src/repair_parameters.cpp)
