# Shared by every backend: the Backend interface (backend.h), exact number text,
# running an external renderer with a timeout.
add_library(adsx_exporters_common STATIC format.cpp process.cpp backend.cpp mesh_obj.cpp)
adsx_module_headers(adsx_exporters_common exporters/common)
target_link_libraries(adsx_exporters_common PUBLIC adsx_core adsx_scene adsx_image adsx_geometry adsx_config
                      PRIVATE nlohmann_json::nlohmann_json)
