add_library(adsx_shading STATIC ads.cpp)
target_link_libraries(adsx_shading PUBLIC adsx_core)
