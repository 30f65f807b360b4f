add_subdirectory(cli)
add_subdirectory(blender)
add_subdirectory(meshlab)
