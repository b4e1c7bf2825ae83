add_library(adsx_suite STATIC suite.cpp)
target_link_libraries(adsx_suite PUBLIC adsx_render adsx_compare adsx_povray adsx_blender adsx_scene
                      PRIVATE nlohmann_json::nlohmann_json)
