# MeshLab 2020.09 host plugins (Debian's meshlab): a filter plugin giving every engine operation
# as a MeshLab filter, and an IO plugin reading and writing glTF 2.0 through Delone's formats.
# They build against the exact source of the installed package (scripts/fetch-meshlab-source.sh
# puts it in .deps/meshlab-source) and link the installed libmeshlab-common.so. MeshLab itself
# is built as gnu++14 with MESHLAB_SCALAR=float; these plugins follow it.
option(DELONE_BUILD_MESHLAB "Build the MeshLab host plugins" ON)
if(NOT DELONE_BUILD_MESHLAB)
  return()
endif()

set(DELONE_MESHLAB_SOURCE ${PROJECT_SOURCE_DIR}/.deps/meshlab-source CACHE PATH
    "MeshLab's source (src/ and vcglib/) matching the installed MeshLab")
if(NOT EXISTS ${DELONE_MESHLAB_SOURCE}/src/common/interfaces.h)
  message(FATAL_ERROR "hosts/meshlab needs MeshLab's source in ${DELONE_MESHLAB_SOURCE}: run "
                      "scripts/install-deps.sh (or -DDELONE_BUILD_MESHLAB=OFF to leave MeshLab out)")
endif()
find_package(Qt5 REQUIRED COMPONENTS Core Widgets OpenGL Xml)
find_package(GLEW REQUIRED)
find_library(MESHLAB_COMMON_LIBRARY meshlab-common
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/meshlab NO_DEFAULT_PATH)
if(NOT MESHLAB_COMMON_LIBRARY)
  message(FATAL_ERROR "libmeshlab-common.so not found: apt-get install meshlab")
endif()
get_filename_component(DELONE_MESHLAB_LIBDIR ${MESHLAB_COMMON_LIBRARY} DIRECTORY)
set(DELONE_MESHLAB_LIBDIR ${DELONE_MESHLAB_LIBDIR} PARENT_SCOPE)

set(DELONE_MESHLAB_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/delone/meshlab)
set(DELONE_MESHLAB_OUTPUT_DIR ${DELONE_MESHLAB_OUTPUT_DIR} PARENT_SCOPE)

# Code shared by both plugins: the document's mesh to and from a Delone mesh.
# The region palette is the engine's own (a plain function, no engine code): hosts and plugins
# colour regions alike.
add_library(delone_meshlab_exchange STATIC src/mesh_exchange.cpp
  ${PROJECT_SOURCE_DIR}/plugins/common/src/region_colours.cpp)
target_include_directories(delone_meshlab_exchange PRIVATE ${PROJECT_SOURCE_DIR}/plugins/common/include)
set(meshlab_targets delone_meshlab_exchange)

add_library(delone_meshlab_filter MODULE src/filter_plugin.cpp src/schema_parameters.cpp
 )
add_library(delone_meshlab_gltf MODULE src/gltf_io_plugin.cpp)
list(APPEND meshlab_targets delone_meshlab_filter delone_meshlab_gltf)

foreach(t ${meshlab_targets})
  delone_strict(${t})
  set_target_properties(${t} PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS ON AUTOMOC ON
    CXX_VISIBILITY_PRESET hidden)
  target_compile_definitions(${t} PRIVATE MESHLAB_SCALAR=float)
  # MeshLab's and vcglib's headers are not ours to warn about.
  target_include_directories(${t} SYSTEM PRIVATE ${DELONE_MESHLAB_SOURCE}/src ${DELONE_MESHLAB_SOURCE}/vcglib)
  target_link_libraries(${t} PRIVATE delone::delone nlohmann_json::nlohmann_json Eigen3::Eigen
    Qt5::Core Qt5::Widgets Qt5::OpenGL Qt5::Xml GLEW::GLEW)
endforeach()

foreach(t delone_meshlab_filter delone_meshlab_gltf)
  target_link_libraries(${t} PRIVATE delone_meshlab_exchange ${MESHLAB_COMMON_LIBRARY})
  # MeshLab finds a plugin by Qt's two entry points; nothing else is exported. The engine is
  # found next to the real file (P/lib from P/lib/delone/meshlab), also through a symlink in
  # MeshLab's plugin folder, where $ORIGIN names the link's folder: hence the install prefix too.
  set_target_properties(${t} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${DELONE_MESHLAB_OUTPUT_DIR}
    PREFIX "lib"
    BUILD_RPATH "$ORIGIN/../..;${PROJECT_BINARY_DIR}/lib"
    INSTALL_RPATH "$ORIGIN/../..;${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")
  target_link_options(${t} PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/meshlab_plugin.map
    -Wl,--no-undefined)
  install(TARGETS ${t} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/delone/meshlab)
endforeach()

install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/install-into-meshlab.sh
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/delone/meshlab)

if(DELONE_BUILD_TESTS)
  # Test programs that load the filter plugin as MeshLab does (QPluginLoader).
  foreach(t complete_script document_test)
    add_executable(delone_meshlab_${t} tests/${t}.cpp)
    delone_strict(delone_meshlab_${t})
    set_target_properties(delone_meshlab_${t} PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS ON AUTOMOC ON
      BUILD_RPATH "${DELONE_MESHLAB_LIBDIR}")
    target_compile_definitions(delone_meshlab_${t} PRIVATE MESHLAB_SCALAR=float)
    target_include_directories(delone_meshlab_${t} SYSTEM PRIVATE ${DELONE_MESHLAB_SOURCE}/src
      ${DELONE_MESHLAB_SOURCE}/vcglib)
    target_link_libraries(delone_meshlab_${t} PRIVATE delone_meshlab_exchange delone::delone
      ${MESHLAB_COMMON_LIBRARY} Eigen3::Eigen Qt5::Core Qt5::Widgets Qt5::OpenGL Qt5::Xml GLEW::GLEW)
  endforeach()
endif()
