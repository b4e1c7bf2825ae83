adsx_add_unit_test(adsx_grade_tests
  SOURCES course_test.cpp score_test.cpp pages_test.cpp
  LIBS adsx_grade nlohmann_json::nlohmann_json
  LABEL grade)
