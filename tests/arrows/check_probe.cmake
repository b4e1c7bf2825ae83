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
  # GCC's words, then clang's (the sanitizer build's compiler).
  string(FIND "${out}" "${HEADER}: No such file or directory" at_gcc)
  string(FIND "${out}" "'${HEADER}' file not found" at_clang)
  if(at_gcc EQUAL -1 AND at_clang EQUAL -1)
    message(FATAL_ERROR "${TARGET}: failed, but not for want of ${HEADER}:\n${out}")
  endif()
  message(STATUS "${TARGET}: refused, as it should be: ${HEADER} is not on its include path")
endif()
