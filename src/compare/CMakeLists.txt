add_library(adsx_compare STATIC
  attribution.cpp
  compare.cpp
  grid_html.cpp
  half_ulp.cpp
  report.cpp
  report_html.cpp
  report_images.cpp
  tolerances.cpp
  verdict.cpp)
adsx_module_headers(adsx_compare compare)
target_link_libraries(adsx_compare PUBLIC adsx_core adsx_image Threads::Threads
                      PRIVATE adsx_json nlohmann_json::nlohmann_json)
