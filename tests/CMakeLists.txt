find_package(GTest REQUIRED)

# Real meshes from Debian's libcgal-demo, unpacked once into the build tree.
set(DELONE_CGAL_DATA_ARCHIVE /usr/share/doc/libcgal-demo/data.tar.gz)
set(DELONE_TEST_DATA ${PROJECT_BINARY_DIR}/testdata)
if(NOT EXISTS ${DELONE_TEST_DATA}/data/meshes/armadillo.off)
  if(NOT EXISTS ${DELONE_CGAL_DATA_ARCHIVE})
    message(FATAL_ERROR "tests need ${DELONE_CGAL_DATA_ARCHIVE} (Debian package libcgal-demo)")
  endif()
  file(MAKE_DIRECTORY ${DELONE_TEST_DATA})
  execute_process(COMMAND ${CMAKE_COMMAND} -E tar xzf ${DELONE_CGAL_DATA_ARCHIVE}
                  WORKING_DIRECTORY ${DELONE_TEST_DATA} RESULT_VARIABLE untar)
  if(NOT untar EQUAL 0)
    message(FATAL_ERROR "cannot unpack ${DELONE_CGAL_DATA_ARCHIVE}")
  endif()
endif()
set(DELONE_MESHES ${DELONE_TEST_DATA}/data/meshes)
set(DELONE_ASSIMP_GLTF /usr/share/assimp/models/glTF2)
set(DELONE_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/plugins)

# Plugins that misbehave on purpose: another ABI major, a throwing operation, a slow one.
foreach(p wrong_abi misbehaving faulty)
  add_library(delone_test_${p} MODULE plugins/${p}_plugin.cpp)
  delone_strict(delone_test_${p})
  target_link_libraries(delone_test_${p} PRIVATE delone_headers)
  set_target_properties(delone_test_${p} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DELONE_TEST_PLUGIN_DIR}/${p})
endforeach()
add_library(delone_test_not_a_plugin MODULE plugins/not_a_plugin.c)
set_target_properties(delone_test_not_a_plugin PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DELONE_TEST_PLUGIN_DIR}/not_a_plugin)

add_library(delone_test_support STATIC support/analytic_shapes.cpp support/test_paths.cpp support/noisy_samples.cpp
  support/crease_angles.cpp)
delone_strict(delone_test_support)
target_include_directories(delone_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(delone_test_support PUBLIC delone_headers GTest::gtest)
target_compile_definitions(delone_test_support PRIVATE
  DELONE_MESHES="${DELONE_MESHES}" DELONE_ASSIMP_GLTF="${DELONE_ASSIMP_GLTF}"
  DELONE_TEST_PLUGIN_DIR="${DELONE_TEST_PLUGIN_DIR}" DELONE_PLUGIN_DIR="${DELONE_PLUGIN_OUTPUT_DIR}"
  DELONE_BINARY_DIR="${PROJECT_BINARY_DIR}")

include(GoogleTest)
# Tests of the public ABI link libdelone.so like any host.
add_executable(delone_abi_tests
  unit/mesh_api_test.cpp
  unit/abi_misuse_test.cpp
  unit/formats_roundtrip_test.cpp
  unit/assimp_gltf_test.cpp
  unit/bad_input_test.cpp
  unit/parameters_test.cpp
  unit/run_test.cpp
  unit/measure_test.cpp
  unit/normals_test.cpp
  unit/surface_mesh_test.cpp
  unit/surface_domains_test.cpp
  unit/remesh_enet_test.cpp
  unit/real_files_test.cpp
  unit/voronoi_diagram_test.cpp)
delone_strict(delone_abi_tests)
# OpenVDB writes the level-set fixture of the image tests (a host's library, not Delone's).
find_package(Imath REQUIRED CONFIG)
target_link_libraries(delone_abi_tests PRIVATE delone::delone delone_test_support GTest::gtest_main
  nlohmann_json::nlohmann_json ${DELONE_OPENVDB_LIBRARY} Imath::Imath TBB::tbb)
add_dependencies(delone_abi_tests delone_mesh delone_measure delone_normals delone_surface delone_remesh delone_voronoi delone_test_wrong_abi delone_test_misbehaving
  delone_test_not_a_plugin)
gtest_discover_tests(delone_abi_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Tests of engine internals (the oracle against brute force) and plugins/common.
add_executable(delone_internal_tests
  unit/surface_oracle_test.cpp
  unit/mesh_topology_test.cpp
  unit/mesh_repair_test.cpp
  unit/plugin_host_test.cpp
  unit/curvature_and_nets_test.cpp
  unit/seg_voronoi_test.cpp
  unit/embedding_fit_test.cpp
  unit/parameter_schema_test.cpp
  unit/normals_vs_cgal_test.cpp)
delone_strict(delone_internal_tests)
# CGAL's own estimators, as the reference the point-set normals are compared with.
include(CGAL_Eigen3_support)
target_link_libraries(delone_internal_tests PRIVATE delone_internal delone_plugin_common delone_remesh_core
  delone_test_support CGAL::CGAL CGAL::TBB_support CGAL::Eigen3_support
  GTest::gtest_main)
gtest_discover_tests(delone_internal_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The fast unit tier: one file per algorithm of plugins/common (and the remesher's angle
# repair) on cases of a few triangles whose answers are known; seconds in all
# (`ctest -L unit`).
add_executable(delone_unit_tests
  unit/common/radix_heap_test.cpp
  unit/common/morton_order_test.cpp
  unit/common/union_find_test.cpp
  unit/common/triangle_geometry_test.cpp
  unit/common/feature_edges_test.cpp
  unit/common/edge_flips_test.cpp
  unit/common/edge_table_test.cpp
  unit/common/triangle_fans_test.cpp
  unit/common/convex_cell_test.cpp
  unit/common/normal_scale_test.cpp
  unit/common/voronoi_dual_test.cpp
  unit/common/angle_repair_test.cpp
  unit/common/parameter_table_test.cpp)
delone_strict(delone_unit_tests)
target_link_libraries(delone_unit_tests PRIVATE delone_plugin_common delone_remesh_core GTest::gtest_main)
gtest_discover_tests(delone_unit_tests TEST_PREFIX unit. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS unit)

# A C99 translation unit that includes delone.h and drives the ABI.
add_executable(delone_c99_test unit/abi_c99_test.c)
set_target_properties(delone_c99_test PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(delone_c99_test PRIVATE -Wall -Wextra -Werror -pedantic)
target_link_libraries(delone_c99_test PRIVATE delone::delone)
add_test(NAME abi.c99 COMMAND delone_c99_test ${DELONE_MESHES}/fandisk.off)

# Versioned structs: a copy of the headers whose structs have grown by one field (a later ABI
# minor), a plugin and a host built against it with today's engine, and today's host against an
# engine built from it (tests/abi/versioned_structs_host.cpp).
set(DELONE_GROWN_INCLUDE ${PROJECT_BINARY_DIR}/grown_include)
add_custom_command(
  OUTPUT ${DELONE_GROWN_INCLUDE}/delone/delone.h ${DELONE_GROWN_INCLUDE}/delone/plugin.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DELONE_GROWN_INCLUDE}/delone
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/engine/include/delone -DOUT=${DELONE_GROWN_INCLUDE}/delone
          -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/grow_headers.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/engine/include/delone/delone.h ${PROJECT_SOURCE_DIR}/engine/include/delone/plugin.h
          ${CMAKE_CURRENT_SOURCE_DIR}/abi/grow_headers.cmake)
add_custom_target(delone_grown_headers DEPENDS ${DELONE_GROWN_INCLUDE}/delone/delone.h
                                               ${DELONE_GROWN_INCLUDE}/delone/plugin.h)
add_library(delone_test_grown MODULE abi/grown_plugin.cpp)
delone_strict(delone_test_grown)
target_include_directories(delone_test_grown BEFORE PRIVATE ${DELONE_GROWN_INCLUDE})
add_dependencies(delone_test_grown delone_grown_headers)
set_target_properties(delone_test_grown PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DELONE_TEST_PLUGIN_DIR}/grown)
get_target_property(delone_engine_sources delone_engine_objects SOURCES)
list(TRANSFORM delone_engine_sources PREPEND ${PROJECT_SOURCE_DIR}/engine/)
add_library(delone_grown SHARED ${delone_engine_sources})
delone_strict(delone_grown)
target_include_directories(delone_grown BEFORE PRIVATE ${DELONE_GROWN_INCLUDE} ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(delone_grown PRIVATE delone_geometry delone_formats embree TBB::tbb nlohmann_json::nlohmann_json
  ${CMAKE_DL_LIBS})
target_link_options(delone_grown PRIVATE -Wl,--version-script=${PROJECT_SOURCE_DIR}/engine/delone.map)
add_dependencies(delone_grown delone_grown_headers)
set_target_properties(delone_grown PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/grown_engine)
add_executable(delone_versioned_host_grown abi/versioned_structs_host.cpp)
delone_strict(delone_versioned_host_grown)
target_include_directories(delone_versioned_host_grown BEFORE PRIVATE ${DELONE_GROWN_INCLUDE})
target_compile_definitions(delone_versioned_host_grown PRIVATE DELONE_GROWN_HEADERS)
target_link_libraries(delone_versioned_host_grown PRIVATE delone::delone)
add_dependencies(delone_versioned_host_grown delone_grown_headers)
add_executable(delone_versioned_host_today abi/versioned_structs_host.cpp)
delone_strict(delone_versioned_host_today)
target_link_libraries(delone_versioned_host_today PRIVATE delone_headers delone_grown)
foreach(pair "grown_host_today_engine;delone_versioned_host_grown" "today_host_grown_engine;delone_versioned_host_today")
  list(GET pair 0 name)
  list(GET pair 1 exe)
  add_test(NAME abi.${name} COMMAND ${exe} ${DELONE_TEST_PLUGIN_DIR}/grown ${DELONE_TEST_PLUGIN_DIR}/misbehaving
           ${DELONE_MESHES}/fandisk.off ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# Exported symbols against the checked-in lists, and the ABI against the committed baseline.
get_property(delone_plugin_targets GLOBAL PROPERTY DELONE_PLUGIN_TARGETS)
set(delone_plugin_files "")
foreach(t ${delone_plugin_targets})
  list(APPEND delone_plugin_files "$<TARGET_FILE:${t}>")
endforeach()
list(JOIN delone_plugin_files "|" delone_plugin_files)
add_test(NAME abi.exported_symbols
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:delone> "-DPLUGIN=${delone_plugin_files}"
          -DEXPECTED_LIB=${CMAKE_CURRENT_SOURCE_DIR}/abi/libdelone.symbols
          -DEXPECTED_PLUGIN=${CMAKE_CURRENT_SOURCE_DIR}/abi/plugin.symbols
          -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_symbols.cmake)
add_test(NAME abi.abidiff
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_abidiff.sh $<TARGET_FILE:delone>
          ${CMAKE_CURRENT_SOURCE_DIR}/abi/libdelone.abi.gz ${PROJECT_SOURCE_DIR}/engine/include/delone)

# The CLI end to end: exit codes, messages, atomic outputs, progress lines, Ctrl-C.
add_test(NAME cli.end_to_end
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:delone_cli> ${DELONE_MESHES}
          ${DELONE_TEST_PLUGIN_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/validator)
set_tests_properties(cli.end_to_end PROPERTIES TIMEOUT 600)

# delone batch: folders, patterns, manifests; faulty jobs failing alone; kill -9 and --resume;
# shards, merge, the Slurm recipe, progress lines, usage errors.
add_test(NAME cli.batch
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/batch_test.sh $<TARGET_FILE:delone_cli> ${DELONE_MESHES}
          ${DELONE_TEST_PLUGIN_DIR})
set_tests_properties(cli.batch PROPERTIES TIMEOUT 600)

# delone batch --slurm on a single-node Slurm cluster the test starts and stops (slurm-wlm, munge).
add_test(NAME batch.slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:delone_cli> ${DELONE_MESHES})
set_tests_properties(batch.slurm PROPERTIES TIMEOUT 900)

# The bad-input corpus through convert, info and every operation: handled or refused with a
# clear message, never a crash, hang, internal error, exhausted memory or partial output.
add_test(NAME bad_input.corpus
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/bad_corpus.sh $<TARGET_FILE:delone_cli>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/bad)
set_tests_properties(bad_input.corpus PROPERTIES TIMEOUT 900)

# Every glTF Delone writes passes the Khronos validator with no errors and no warnings.
add_test(NAME gltf.khronos_validator
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validator/validate_outputs.sh $<TARGET_FILE:delone_cli>
          ${DELONE_MESHES} ${CMAKE_CURRENT_SOURCE_DIR}/validator ${DELONE_ASSIMP_GLTF})
set_tests_properties(gltf.khronos_validator PROPERTIES TIMEOUT 600)

# Every readable file of assimp's test models and CGAL's demo data through info, convert,
# mesh.repair and every geometry operation with its defaults: no crash, no hang, every refusal
# named, every exit 0 checked independently. Alone, since it runs two files at a time itself.
add_test(NAME sweep.real_files
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/run_sweep.sh $<TARGET_FILE:delone_cli> ${DELONE_TEST_DATA}/data)
set_tests_properties(sweep.real_files PROPERTIES TIMEOUT 2400 RUN_SERIAL TRUE)

# surface.mesh on every closed CGAL demo mesh at angle 30, size 0.01, distance 0.001: each
# certified and checked independently, or refused (issue 18).
add_test(NAME sweep.surface_closed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep/surface_closed_sweep.sh $<TARGET_FILE:delone_cli> ${DELONE_TEST_DATA}/data 88)
set_tests_properties(sweep.surface_closed PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)

# Install into a scratch prefix; a third-party CMake project and a pkg-config build use it.
add_test(NAME install.consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/consumer_test.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${DELONE_MESHES}/fandisk.off)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 600)

# The Blender add-on in Debian's Blender (background mode), installed from its zip.
add_test(NAME blender.addon
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_blender_tests.sh
          ${PROJECT_BINARY_DIR}/share/delone/blender/delone.zip $<TARGET_FILE:delone_cli> ${DELONE_MESHES}
          ${DELONE_TEST_PLUGIN_DIR}/misbehaving)
set_tests_properties(blender.addon PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "FAIL - ")

# The MeshLab plugins, installed with cmake --install into a fresh prefix and linked into a private
# MeshLab prefix, run by Debian's meshlabserver on armadillo and fandisk (hosts/meshlab/tests).
if(DELONE_BUILD_MESHLAB)
  add_test(NAME meshlab.plugins
    COMMAND python3 ${PROJECT_SOURCE_DIR}/hosts/meshlab/tests/run_meshlab_tests.py
            --install-from ${PROJECT_BINARY_DIR} --completer $<TARGET_FILE:delone_meshlab_complete_script>
            --meshes ${DELONE_MESHES} --points ${DELONE_TEST_DATA}/data/points_3
            --test-plugins ${DELONE_TEST_PLUGIN_DIR} --validator ${CMAKE_CURRENT_SOURCE_DIR}/validator)
  set_tests_properties(meshlab.plugins PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "FAIL - ")
  add_test(NAME meshlab.document
    COMMAND $<TARGET_FILE:delone_meshlab_document_test> $<TARGET_FILE:delone_meshlab_filter>
            ${DELONE_MESHES}/fandisk.off ${DELONE_TEST_PLUGIN_DIR}/misbehaving)
  set_tests_properties(meshlab.document PROPERTIES TIMEOUT 300 FAIL_REGULAR_EXPRESSION "FAIL - ")
endif()
