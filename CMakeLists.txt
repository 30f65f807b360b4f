cmake_minimum_required(VERSION 3.20)
project(delone VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DELONE_BUILD_TESTS "Build the tests" ON)
option(DELONE_BUILD_BENCH "Build the benchmarks" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

# The installed layout is P/bin, P/lib, P/lib/delone/plugins; the build tree mirrors it so
# the engine finds its plugins the same way in both.
set(CMAKE_INSTALL_LIBDIR lib)
include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/static)
set(DELONE_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/delone/plugins)
set(DELONE_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/delone/plugins)

find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(TBB REQUIRED CONFIG)
# CGAL_LINKED_WITH_TBB for every target that includes CGAL (the concurrent triangulations of
# the VCM; one setting across translation units, so their CGAL templates agree).
include(CGAL_TBB_support)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings as errors on our code only (targets call delone_strict()).
# GCC 12 reports -Wrestrict false positives inside std::string at -O3 (GCC bug 105329).
function(delone_strict target)
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Werror>
                                           $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Werror>
                                           $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endfunction()

# A plugin: a MODULE exporting only delone_plugin_entry (version script).
function(delone_add_plugin name)
  add_library(delone_${name} MODULE ${ARGN})
  delone_strict(delone_${name})
  target_link_libraries(delone_${name} PRIVATE delone_headers delone_plugin_common)
  set_target_properties(delone_${name} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${DELONE_PLUGIN_OUTPUT_DIR}
    OUTPUT_NAME delone_${name})
  target_link_options(delone_${name} PRIVATE
    -Wl,--version-script=${PROJECT_SOURCE_DIR}/plugins/plugin.map -Wl,--no-undefined)
  install(TARGETS delone_${name} LIBRARY DESTINATION ${DELONE_PLUGIN_INSTALL_DIR})
  # Hosts that bundle the engine (the Blender add-on) take every plugin from this list.
  set_property(GLOBAL APPEND PROPERTY DELONE_PLUGIN_TARGETS delone_${name})
endfunction()

add_subdirectory(geometry)
add_subdirectory(formats)
add_subdirectory(engine)
add_subdirectory(plugins)
add_subdirectory(hosts)

if(DELONE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DELONE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
