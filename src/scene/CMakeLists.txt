add_library(adsx_scene STATIC scene.cpp load.cpp camera.cpp)
target_link_libraries(adsx_scene PUBLIC adsx_core PRIVATE nlohmann_json::nlohmann_json)
# JSON pointers in nlohmann's own messages, should one ever escape the explicit reader.
target_compile_definitions(adsx_scene PRIVATE JSON_DIAGNOSTICS=1)
