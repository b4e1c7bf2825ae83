add_library(adsx_scene STATIC scene.cpp load.cpp camera.cpp write.cpp)
target_link_libraries(adsx_scene PUBLIC adsx_core adsx_json)
