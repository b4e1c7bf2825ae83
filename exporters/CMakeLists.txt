add_subdirectory(common)
add_subdirectory(povray)
add_subdirectory(blender)
