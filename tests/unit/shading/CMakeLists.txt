adsx_add_unit_test(adsx_shading_tests SOURCES ads_test.cpp LIBS adsx_shading LABEL shading)
