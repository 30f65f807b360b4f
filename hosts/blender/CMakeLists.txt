# The Blender add-on as a zip that Preferences > Add-ons > Install accepts, with the engine
# (CLI, libdelone, plugins) inside: build/share/delone/blender/delone.zip, installed to
# P/share/delone/blender/delone.zip.
set(stage ${PROJECT_BINARY_DIR}/share/delone/blender/stage)
set(zip ${PROJECT_BINARY_DIR}/share/delone/blender/delone.zip)
file(GLOB addon_sources ${CMAKE_CURRENT_SOURCE_DIR}/delone_addon/*.py)
get_property(plugin_targets GLOBAL PROPERTY DELONE_PLUGIN_TARGETS)
set(copy_plugins "")
foreach(p ${plugin_targets})
  list(APPEND copy_plugins COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:${p}> ${stage}/delone_addon/lib/delone/plugins/)
endforeach()
add_custom_command(OUTPUT ${zip}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/delone_addon/bin ${stage}/delone_addon/lib/delone/plugins
  COMMAND ${CMAKE_COMMAND} -E copy ${addon_sources} ${stage}/delone_addon/
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:delone_cli> ${stage}/delone_addon/bin/delone
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:delone> ${stage}/delone_addon/lib/$<TARGET_SONAME_FILE_NAME:delone>
  COMMAND ${CMAKE_STRIP} --strip-debug ${stage}/delone_addon/lib/$<TARGET_SONAME_FILE_NAME:delone>
  ${copy_plugins}
  COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${zip} --format=zip delone_addon
  DEPENDS ${addon_sources} delone_cli delone ${plugin_targets}
  COMMENT "Packaging the Blender add-on (delone.zip)")
add_custom_target(delone_blender_addon ALL DEPENDS ${zip})
install(FILES ${zip} DESTINATION ${CMAKE_INSTALL_DATADIR}/delone/blender)
