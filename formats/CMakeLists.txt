add_library(delone_formats STATIC
  src/mesh_data.cpp
  src/mesh_io.cpp
  src/atomic_file.cpp
  src/gltf_reader.cpp
  src/gltf_writer.cpp
  src/gltf_look.cpp
  src/obj_io.cpp
  src/off_io.cpp
  src/polygon_triangulation.cpp
  src/ply_io.cpp
  src/stl_io.cpp
  src/xyz_io.cpp)
delone_strict(delone_formats)
target_include_directories(delone_formats PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/../engine/include>)
target_link_libraries(delone_formats PUBLIC nlohmann_json::nlohmann_json
  PRIVATE TinyGLTF::TinyGLTF Eigen3::Eigen)
