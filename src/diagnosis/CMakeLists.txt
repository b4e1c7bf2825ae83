# The diagnosis (docs/mistakes.md): the mistake catalogue, the model with mistakes, the
# ranking. Above render and compare, beside the suite; never in the renderer's hot path.
add_library(adsx_diagnosis STATIC catalogue.cpp variant.cpp diagnose.cpp)
adsx_module_headers(adsx_diagnosis diagnosis)
target_link_libraries(adsx_diagnosis PUBLIC adsx_render adsx_compare adsx_scene adsx_image adsx_shading
                      PRIVATE adsx_geometry nlohmann_json::nlohmann_json)
