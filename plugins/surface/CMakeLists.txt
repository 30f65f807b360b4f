delone_add_plugin(surface
  src/surface_plugin.cpp
  src/implicit_domain.cpp
  src/mesh_domain.cpp
  src/mesh_operation.cpp)
