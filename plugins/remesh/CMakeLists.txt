# The algorithm as a static library (tests check its guarantees on plain data), the plugin
# around it.
add_library(delone_remesh_core STATIC src/enet_remesher.cpp src/angle_repair.cpp src/vertex_fit.cpp src/enet_parameters.cpp)
delone_strict(delone_remesh_core)
set_target_properties(delone_remesh_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(delone_remesh_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(delone_remesh_core PUBLIC delone_headers delone_plugin_common)

delone_add_plugin(remesh
  src/remesh_plugin.cpp
  src/enet_operation.cpp)
target_link_libraries(delone_remesh PRIVATE delone_remesh_core)
