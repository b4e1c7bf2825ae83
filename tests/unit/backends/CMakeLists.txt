adsx_add_unit_test(adsx_backends_tests
  SOURCES registry_test.cpp
  LIBS adsx_backends adsx_render adsx_scene
  LABEL backends)
