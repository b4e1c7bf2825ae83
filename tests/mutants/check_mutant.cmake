# Builds one mutant (tests/mutants/CMakeLists.txt) and runs the tests it must fail:
# passes only when the build succeeds and at least one of those tests fails.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${TARGET}
                RESULT_VARIABLE built OUTPUT_VARIABLE build_log ERROR_VARIABLE build_log)
if(NOT built EQUAL 0)
  string(REGEX MATCH "mutant [^\n]*" reason "${build_log}")
  message(FATAL_ERROR "${TARGET} did not build: ${reason}\n${build_log}")
endif()
execute_process(COMMAND ${BINARY} --gtest_filter=${FAILS} --gtest_brief=1
                RESULT_VARIABLE ran OUTPUT_VARIABLE log ERROR_VARIABLE log)
string(REGEX MATCHALL "\\[  FAILED  \\] [A-Za-z0-9_./]+" failed "${log}")
if(ran EQUAL 0 OR NOT failed)
  message(FATAL_ERROR "${TARGET}: the planted break was not caught: ${FAILS} passed\n${log}")
endif()
list(REMOVE_DUPLICATES failed)
message(STATUS "${TARGET}: caught by ${failed}")
