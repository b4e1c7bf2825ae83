# Hostile renderers behind backend files (issue 32, docs/security.md): hostile.sh CASE
# runs one of renderers/ through adsx and checks what adsx did about it. Label
# "sandbox"; cases that need bubblewrap exit 77 without it (unless ADSX_REQUIRE_RENDERERS=1).
set(hostile_cases chatty segfault daemon stubborn suite_sigint grade_sigterm page_snoop memhog forkbomb diskfill cpuhog symlink strict_keys
                  copier network tracer no_bwrap stale)
foreach(c IN LISTS hostile_cases)
  add_test(NAME sandbox.${c}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile.sh $<TARGET_FILE:adsx> ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:adsx-tracer> ${c})
  set_tests_properties(sandbox.${c} PROPERTIES LABELS "sandbox;integration" TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
