adsx_add_unit_test(adsx_suite_tests
  SOURCES suite_file_test.cpp judge_test.cpp run_test.cpp merge_test.cpp diagnose_test.cpp
          report_test.cpp
  LIBS adsx_suite
  LABEL suite)
# The golden store (suite/golden.h), in its own binary: its tests render and rewrite
# files in scratch stores.
adsx_add_unit_test(adsx_golden_tests
  SOURCES golden_test.cpp
  LIBS adsx_suite
  LABEL golden)
