adsx_add_unit_test(adsx_image_tests SOURCES image_test.cpp LIBS adsx_image LABEL image)
