# A user's renderer declared in a backend file (backend_file.h, backend.h).
add_library(adsx_command STATIC backend_file.cpp backend.cpp sandbox.cpp)
adsx_module_headers(adsx_command exporters/command)
target_link_libraries(adsx_command PUBLIC adsx_exporters_common adsx_scene adsx_image adsx_json)
set_property(GLOBAL APPEND PROPERTY ADSX_BACKEND_LIBRARIES adsx_command)
