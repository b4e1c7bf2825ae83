# POV-Ray backend tests: pure ones (writer, mapping, expressibility)
# and those that run povray (runner, outcome classes, conformance; label "povray").
adsx_add_unit_test(adsx_povray_tests
  SOURCES povray_writer_test.cpp povray_test_util.cpp
  LIBS adsx_povray adsx_render adsx_scene
  LABEL povray)

adsx_add_unit_test(adsx_povray_render_tests
  SOURCES povray_run_test.cpp povray_conformance_test.cpp povray_test_util.cpp
  LIBS adsx_povray adsx_render adsx_scene
  LABEL povray)
