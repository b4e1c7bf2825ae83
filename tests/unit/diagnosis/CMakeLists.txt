adsx_add_unit_test(adsx_diagnosis_tests
  SOURCES variant_test.cpp diagnose_test.cpp conventions_test.cpp
  LIBS adsx_diagnosis adsx_render adsx_compare adsx_scene adsx_image
  LABEL diagnosis)
