# Benchmarks: Delone and its peers on the same input in one run (see bench/README.md).
find_package(CGAL REQUIRED)

add_executable(delone_bench_oracle oracle_bench.cpp)
target_link_libraries(delone_bench_oracle PRIVATE delone_internal CGAL::CGAL TBB::tbb)
delone_strict(delone_bench_oracle)

add_executable(delone_bench_gltf gltf_io_bench.cpp)
target_link_libraries(delone_bench_gltf PRIVATE delone::delone)
delone_strict(delone_bench_gltf)

if(TARGET delone_test_support)
  add_executable(delone_bench_make_points make_point_set.cpp)
  target_link_libraries(delone_bench_make_points PRIVATE delone::delone delone_test_support)
  delone_strict(delone_bench_make_points)
endif()

find_package(TBB REQUIRED CONFIG)
include(CGAL_TBB_support)
include(CGAL_Eigen3_support)
add_executable(delone_bench_normals_cgal normals_peer_cgal.cpp)
target_link_libraries(delone_bench_normals_cgal PRIVATE CGAL::CGAL CGAL::TBB_support CGAL::Eigen3_support)

add_executable(delone_bench_surface_cgal surface_peer_cgal.cpp)
target_link_libraries(delone_bench_surface_cgal PRIVATE CGAL::CGAL CGAL::TBB_support)
target_compile_definitions(delone_bench_surface_cgal PRIVATE CGAL_CONCURRENT_MESH_3)

add_executable(delone_bench_remesh_cgal remesh_peers_cgal.cpp)
target_link_libraries(delone_bench_remesh_cgal PRIVATE CGAL::CGAL CGAL::TBB_support)
target_compile_definitions(delone_bench_remesh_cgal PRIVATE CGAL_CONCURRENT_MESH_3)

add_executable(delone_bench_split split_mesh.cpp)
target_link_libraries(delone_bench_split PRIVATE delone::delone)
delone_strict(delone_bench_split)

add_executable(delone_bench_surface_implicit_cgal surface_implicit_peer_cgal.cpp)
target_link_libraries(delone_bench_surface_implicit_cgal PRIVATE CGAL::CGAL)

add_executable(delone_bench_loop_refine loop_refine.cpp)
target_link_libraries(delone_bench_loop_refine PRIVATE CGAL::CGAL)

add_executable(delone_bench_repair_cgal repair_peer_cgal.cpp)
target_link_libraries(delone_bench_repair_cgal PRIVATE delone::delone delone_plugin_common CGAL::CGAL)

# The MeshLab host's exchange: direct buffers against a glTF round trip (hosts/meshlab).
if(TARGET delone_meshlab_exchange)
  find_package(Qt5 REQUIRED COMPONENTS Core Widgets OpenGL Xml)
  find_package(GLEW REQUIRED)
  add_executable(delone_bench_meshlab_exchange meshlab_exchange_bench.cpp)
  delone_strict(delone_bench_meshlab_exchange)
  set_target_properties(delone_bench_meshlab_exchange PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS ON
    BUILD_RPATH "${DELONE_MESHLAB_LIBDIR}")
  target_compile_definitions(delone_bench_meshlab_exchange PRIVATE MESHLAB_SCALAR=float)
  target_include_directories(delone_bench_meshlab_exchange SYSTEM PRIVATE ${DELONE_MESHLAB_SOURCE}/src
    ${DELONE_MESHLAB_SOURCE}/vcglib)
  target_link_libraries(delone_bench_meshlab_exchange PRIVATE delone_meshlab_exchange delone::delone
    ${MESHLAB_COMMON_LIBRARY} Eigen3::Eigen Qt5::Core Qt5::Widgets Qt5::OpenGL Qt5::Xml GLEW::GLEW)
endif()

add_executable(delone_bench_cancellation cancellation_bench.cpp)
target_link_libraries(delone_bench_cancellation PRIVATE delone::delone)
delone_strict(delone_bench_cancellation)
