# adsx grade end to end on a small class made by the script (docs/grading.md).
add_test(NAME grade.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/grade_cli.sh $<TARGET_FILE:adsx> ${PROJECT_SOURCE_DIR}
                               $<TARGET_FILE:adsx-tracer>)
set_tests_properties(grade.cli PROPERTIES LABELS "grade;integration" TIMEOUT 300 SKIP_RETURN_CODE 77)
