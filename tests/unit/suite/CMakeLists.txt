adsx_add_unit_test(adsx_suite_tests
  SOURCES suite_file_test.cpp judge_test.cpp run_test.cpp merge_test.cpp
  LIBS adsx_suite
  LABEL suite)
