# Two binaries because CTest labels are per binary: the pure writer tests (label
# exporters) run everywhere; the tests that start Blender carry the label blender.
adsx_add_unit_test(adsx_blender_tests
  SOURCES blender_test_util.cpp blender_script_test.cpp blender_camera_test.cpp
  LIBS adsx_blender adsx_render adsx_scene adsx_geometry
  LABEL exporters)
# One CTest test: its tests share one batch of Blender renders (~7 s), which a process
# per test would repeat.
adsx_add_unit_test(adsx_blender_render_tests ONE_PROCESS
  SOURCES blender_test_util.cpp blender_render_test.cpp
  LIBS adsx_blender adsx_render adsx_scene adsx_geometry
  LABEL blender)
