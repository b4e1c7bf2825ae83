adsx_add_unit_test(adsx_golden_tests
  SOURCES golden_test.cpp
  LIBS adsx_suite
  LABEL golden)
