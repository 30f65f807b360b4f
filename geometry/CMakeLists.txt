# The geometry kernel: header-only vectors, closest points and triangle measures, the one
# source the engine's oracle and the plugins both compute with.
add_library(delone_geometry INTERFACE)
target_include_directories(delone_geometry INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
