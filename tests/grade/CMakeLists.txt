# adsx grade's tests (docs/grading.md). Label "grade".

# --- the course template and the synthetic class (tools/make_class.py) ---
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  # make_class.py copies the example tracer from the build folder: BUILD/examples/adsx-tracer.
  add_test(NAME grade.course_template
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/course_test.py ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(grade.course_template PROPERTIES LABELS "grade" TIMEOUT 120)
endif()
# --- end of the course template and the synthetic class ---
