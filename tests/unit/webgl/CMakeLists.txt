# WebGL backend tests: those that need no browser (the page, its results, the DevTools
# session against a stand-in browser; label
# "exporters") and those that run headless Chromium (conformance, negative controls,
# determinism, broken environments; label "webgl", skipped without Chromium unless
# ADSX_REQUIRE_RENDERERS=1). The opengl tests' scene helpers are shared.
adsx_add_unit_test(adsx_webgl_tests
  SOURCES page_test.cpp runner_test.cpp ../opengl/gl_test_util.cpp
  LIBS adsx_backends adsx_webgl adsx_opengl adsx_compare adsx_scene nlohmann_json::nlohmann_json
  LABEL exporters)

adsx_add_unit_test(adsx_webgl_render_tests
  SOURCES webgl_render_test.cpp ../opengl/gl_test_util.cpp
  LIBS adsx_backends adsx_webgl adsx_opengl adsx_render adsx_compare adsx_scene nlohmann_json::nlohmann_json
  LABEL webgl)
target_include_directories(adsx_webgl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../opengl)
if(TARGET adsx_webgl_tests)
  target_compile_definitions(adsx_webgl_tests PRIVATE ADSX_FAKE_CHROMIUM="${CMAKE_CURRENT_SOURCE_DIR}/fake_chromium.py")
endif()
target_include_directories(adsx_webgl_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../opengl)
