adsx_add_unit_test(adsx_scene_tests
  SOURCES scene_load_test.cpp scene_rules_test.cpp scene_broken_files_test.cpp scene_effects_test.cpp scene_conventions_test.cpp
  LIBS adsx_scene
  LABEL scene)
