add_subdirectory(common)
add_subdirectory(measure)
add_subdirectory(normals)
add_subdirectory(surface)
