# OpenGL backend tests: those that need no GL driver (the job, expressibility, the
# output format, the runner with fake helpers; label "exporters") and those that run
# llvmpipe (conformance, negative controls, determinism, broken environments; label
# "opengl", skipped without a working GL unless ADSX_REQUIRE_RENDERERS=1).
adsx_add_unit_test(adsx_opengl_tests
  SOURCES gl_job_test.cpp gl_test_util.cpp
  LIBS adsx_backends adsx_opengl adsx_compare adsx_scene nlohmann_json::nlohmann_json
  LABEL exporters)

adsx_add_unit_test(adsx_opengl_render_tests
  SOURCES gl_render_test.cpp gl_test_util.cpp
  LIBS adsx_backends adsx_opengl adsx_render adsx_compare adsx_scene nlohmann_json::nlohmann_json
  LABEL opengl)
