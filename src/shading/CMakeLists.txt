add_library(adsx_shading STATIC ads.cpp)
adsx_module_headers(adsx_shading shading)
target_link_libraries(adsx_shading PUBLIC adsx_core)
