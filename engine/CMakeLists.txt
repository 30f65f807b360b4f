# Headers only, for plugins (which call the engine through its service table, not by linking).
add_library(delone_headers INTERFACE)
target_include_directories(delone_headers INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

set(DELONE_ENGINE_SOURCES
  src/error_state.cpp
  src/mesh_api.cpp
  src/parameter_schema.cpp
  src/plugin_loader.cpp
  src/progress_pump.cpp
  src/engine_api.cpp
  src/services.cpp
  src/run.cpp
  src/surface_oracle.cpp)

# The engine's objects, shared by libdelone.so and the static library the unit tests link
# (to reach internals such as the oracle directly).
add_library(delone_engine_objects OBJECT ${DELONE_ENGINE_SOURCES})
delone_strict(delone_engine_objects)
# Debug info lets abidiff compare the types of the ABI (struct layouts, enums), not only names.
target_compile_options(delone_engine_objects PRIVATE -g)
target_include_directories(delone_engine_objects PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(delone_engine_objects PUBLIC delone_formats embree TBB::tbb
  nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} PRIVATE delone_geometry)

add_library(delone SHARED $<TARGET_OBJECTS:delone_engine_objects>)
add_library(delone::delone ALIAS delone)
target_link_libraries(delone PRIVATE delone_formats embree TBB::tbb ${CMAKE_DL_LIBS}
  PUBLIC delone_headers)
set_target_properties(delone PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION 1  # the ABI major (DELONE_ABI_MAJOR)
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/delone.map)
target_link_options(delone PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/delone.map
  -Wl,--no-undefined)

add_library(delone_internal STATIC $<TARGET_OBJECTS:delone_engine_objects>)
target_link_libraries(delone_internal PUBLIC delone_engine_objects)

include(CMakePackageConfigHelpers)
install(TARGETS delone delone_headers EXPORT deloneTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/delone/delone.h include/delone/plugin.h include/delone/delone.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/delone)
install(EXPORT deloneTargets NAMESPACE delone:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delone)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/deloneConfig.cmake.in
  ${PROJECT_BINARY_DIR}/deloneConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delone)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/deloneConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/deloneConfig.cmake ${PROJECT_BINARY_DIR}/deloneConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/delone)
configure_file(${PROJECT_SOURCE_DIR}/cmake/delone.pc.in ${PROJECT_BINARY_DIR}/delone.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/delone.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
