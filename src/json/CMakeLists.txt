# The strict JSON reader (strict.h): every adsx input file goes through it.
add_library(adsx_json STATIC strict.cpp)
adsx_module_headers(adsx_json json)
target_link_libraries(adsx_json PUBLIC adsx_core nlohmann_json::nlohmann_json adsx_config)
