# The driver script is compiled into the library so that a written script never
# depends on where the source tree is; editing driver.py re-runs the configure step.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/driver.py ADSX_BLENDER_DRIVER)
configure_file(driver_source.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/driver_source.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/driver.py)

add_library(adsx_blender STATIC
  blender.cpp script_value.cpp runner.cpp normalise.cpp backend.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/driver_source.cpp)
adsx_module_headers(adsx_blender exporters/blender)
target_link_libraries(adsx_blender PUBLIC adsx_exporters_common adsx_geometry adsx_image adsx_shading)
set_property(GLOBAL APPEND PROPERTY ADSX_BACKEND_LIBRARIES adsx_blender)
