add_library(adsx_grade STATIC score.cpp submission.cpp grade.cpp grade_json.cpp pages.cpp)
adsx_module_headers(adsx_grade grade)
target_link_libraries(adsx_grade PUBLIC adsx_suite PRIVATE adsx_command adsx_json adsx_config)
