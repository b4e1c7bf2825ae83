add_library(adsx_scene STATIC scene.cpp load.cpp camera.cpp write.cpp conventions.cpp)
adsx_module_headers(adsx_scene scene)
target_link_libraries(adsx_scene PUBLIC adsx_core adsx_json)
