add_library(adsx_render STATIC camera.cpp renderer.cpp)
target_link_libraries(adsx_render PUBLIC adsx_core adsx_geometry adsx_shading adsx_scene adsx_image
                      PRIVATE Threads::Threads)
