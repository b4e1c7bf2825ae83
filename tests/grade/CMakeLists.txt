# adsx grade end to end on a small class made by the script (docs/grading.md).
add_test(NAME grade.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/grade_cli.sh $<TARGET_FILE:adsx> ${PROJECT_SOURCE_DIR}
                               $<TARGET_FILE:adsx-tracer>)
set_tests_properties(grade.cli PROPERTIES LABELS "grade;integration" TIMEOUT 300 SKIP_RETURN_CODE 77)

# --- the course template and the synthetic class (tools/make_class.py) ---
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  # make_class.py copies the example tracer from the build folder: BUILD/examples/adsx-tracer.
  add_test(NAME grade.course_template
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/course_test.py ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(grade.course_template PROPERTIES LABELS "grade" TIMEOUT 120)
  # A class of 19 (every form and hard case, two planted mistakes) graded against the
  # course template, renders timing out after 5 s so that the hanging one costs 20 s.
  add_test(NAME grade.class
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/class_test.py $<TARGET_FILE:adsx> ${PROJECT_BINARY_DIR}
                   --size 19 --case-timeout 5)
  set_tests_properties(grade.class PROPERTIES LABELS "grade;integration" TIMEOUT 300 SKIP_RETURN_CODE 77)
  # Gradescope's run with adsx installed over /usr (tools/gradescope_sim.sh: root, unshare,
  # overlayfs), where a submission can look for adsx's own files: samples, copier, borrowers.
  add_test(NAME grade.installed
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/installed_test.py ${PROJECT_BINARY_DIR})
  set_tests_properties(grade.installed PROPERTIES LABELS "grade;integration" TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
# --- end of the course template and the synthetic class ---
