add_library(adsx_core STATIC transform.cpp files.cpp)
adsx_module_headers(adsx_core core)
target_link_libraries(adsx_core PUBLIC glm::glm adsx_config)
