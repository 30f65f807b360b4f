# Expressions through muparser, NRRD images through teem, OpenVDB grids through OpenVDB (all
# Debian packages; scripts/install-deps.sh installs them).
find_package(muparser REQUIRED CONFIG)
find_library(DELONE_TEEM_LIBRARY teem PATHS /usr/lib REQUIRED)
find_library(DELONE_OPENVDB_LIBRARY openvdb REQUIRED)
find_package(Imath REQUIRED CONFIG) # OpenVDB's half floats

delone_add_plugin(surface
  src/surface_plugin.cpp
  src/implicit_domain.cpp
  src/named_surfaces.cpp
  src/expression_function.cpp
  src/image_function.cpp
  src/nrrd_image.cpp
  src/vdb_image.cpp
  src/point_set_functions.cpp
  src/mesh_domain.cpp
  src/mesh_operation.cpp
  src/mesh_parameters.cpp)
target_link_libraries(delone_surface PRIVATE muparser::muparser ${DELONE_TEEM_LIBRARY} ${DELONE_OPENVDB_LIBRARY} Imath::Imath TBB::tbb)
