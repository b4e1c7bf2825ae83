# Builds one arrow probe (tests/arrows/CMakeLists.txt): KIND "allowed" must compile,
# KIND "forbidden" must fail because HEADER is not on the module's include path.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${TARGET}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(KIND STREQUAL "allowed")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${TARGET}: an allowed include did not compile:\n${out}")
  endif()
else()
  if(rc EQUAL 0)
    message(FATAL_ERROR "${TARGET}: a forbidden include of ${HEADER} compiled")
  endif()
  string(FIND "${out}" "${HEADER}: No such file or directory" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${TARGET}: failed, but not for want of ${HEADER}:\n${out}")
  endif()
  message(STATUS "${TARGET}: refused, as it should be: ${HEADER} is not on its include path")
endif()
