# The POV-Ray backend: writer (scene → .pov/.ini), expressibility, runner and the
# normaliser that turns its half EXRs into one canonical image.
add_library(adsx_povray STATIC writer.cpp mapping.cpp runner.cpp backend.cpp trace.cpp)
adsx_module_headers(adsx_povray exporters/povray)
target_link_libraries(adsx_povray PUBLIC adsx_exporters_common adsx_geometry adsx_image)
set_property(GLOBAL APPEND PROPERTY ADSX_BACKEND_LIBRARIES adsx_povray)
