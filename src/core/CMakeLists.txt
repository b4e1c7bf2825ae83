add_library(adsx_core STATIC transform.cpp)
target_include_directories(adsx_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(adsx_core PUBLIC glm::glm adsx_config)
