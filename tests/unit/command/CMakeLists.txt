# A user's renderer: backend files and the outcomes of outside commands (label
# "exporters"), and the examples of docs/own-renderer.md run through adsx (label
# "examples"; the shader ones need GL and skip without it).
adsx_add_unit_test(adsx_command_tests
  SOURCES backend_file_test.cpp
  LIBS adsx_backends adsx_command adsx_scene adsx_image
  LABEL exporters)

adsx_add_unit_test(adsx_examples_tests
  SOURCES examples_test.cpp
  LIBS adsx_backends adsx_suite adsx_render adsx_compare adsx_scene
  LABEL examples)
target_compile_definitions(adsx_examples_tests PRIVATE ADSX_EXAMPLE_TRACER="$<TARGET_FILE:adsx-tracer>")
add_dependencies(adsx_examples_tests adsx-tracer)
