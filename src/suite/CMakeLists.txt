add_library(adsx_suite STATIC suite_file.cpp course.cpp suite_run.cpp suite_report.cpp diagnose.cpp)
adsx_module_headers(adsx_suite suite)
target_link_libraries(adsx_suite PUBLIC adsx_render adsx_compare adsx_diagnosis adsx_backends adsx_scene
                      PRIVATE adsx_json nlohmann_json::nlohmann_json Threads::Threads)
# The golden-image store (golden.h): adsx golden check/update.
target_sources(adsx_suite PRIVATE golden.cpp)
# Joining shard results (suite_merge.h): adsx suite merge.
target_sources(adsx_suite PRIVATE suite_merge.cpp)
