# adsx grade end to end on a small class made by the script (docs/grading.md).
add_test(NAME grade.cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/grade_cli.sh $<TARGET_FILE:adsx> ${PROJECT_SOURCE_DIR}
                               $<TARGET_FILE:adsx-tracer>)
set_tests_properties(grade.cli PROPERTIES LABELS "grade;integration" TIMEOUT 300 SKIP_RETURN_CODE 77)

# Gradescope's results.json: the schema (gradescope-results.schema.json, from Gradescope's
# published specification) and its validator (validate_results.py), which adsx grade's
# outputs are checked with. Each example under schema/ must be judged as its name says,
# an invalid one at the JSON pointer given here.
find_package(Python3 COMPONENTS Interpreter QUIET)
set(grade_validate ${CMAKE_CURRENT_SOURCE_DIR}/validate_results.py)
set(grade_examples ${CMAKE_CURRENT_SOURCE_DIR}/schema)
set(grade_expect ${PROJECT_SOURCE_DIR}/tests/integration/expect.sh)
set(grade_has_jsonschema 1)
if(Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import jsonschema"
                  RESULT_VARIABLE grade_has_jsonschema OUTPUT_QUIET ERROR_QUIET)
endif()
# A test of the validator: it exits `code` and says `pattern` on the files given. Without
# jsonschema each is skipped (77), not passed: the validator cannot run here.
function(grade_schema_test name code pattern)
  if(grade_has_jsonschema EQUAL 0)
    add_test(NAME grade.schema.${name}
             COMMAND ${grade_expect} ${code} ${pattern} -- ${Python3_EXECUTABLE} ${grade_validate} ${ARGN})
  else()
    add_test(NAME grade.schema.${name}
             COMMAND sh -c "echo 'python3 jsonschema not found (apt-get install python3-jsonschema): skipped'; exit 77")
  endif()
  set_tests_properties(grade.schema.${name} PROPERTIES LABELS "grade" TIMEOUT 60 SKIP_RETURN_CODE 77)
endfunction()

foreach(example full tests-only score-only)
  grade_schema_test(valid.${example} 0 "valid-${example}.json: valid" ${grade_examples}/valid-${example}.json)
endforeach()
# name, then where the validator must say it fails.
set(grade_invalid
    status /tests/0/status
    visibility /tests/1/visibility
    score-string /score
    no-score /tests/1
    empty-tests /tests
    unknown-key "/: Additional properties"
    leaderboard-order /leaderboard/0/order
    tags-string /tests/0/tags)
list(LENGTH grade_invalid grade_n)
math(EXPR grade_last "${grade_n} - 1")
foreach(i RANGE 0 ${grade_last} 2)
  math(EXPR j "${i} + 1")
  list(GET grade_invalid ${i} example)
  list(GET grade_invalid ${j} pointer)
  grade_schema_test(invalid.${example} 1 "invalid-${example}.json: invalid: ${pointer}"
                    ${grade_examples}/invalid-${example}.json)
endforeach()
grade_schema_test(not-json 1 "not-json.json: not JSON" ${grade_examples}/not-json.json)
# Several files: one line each, and one invalid file makes the exit 1.
grade_schema_test(several 1 "invalid-status.json: invalid" ${grade_examples}/valid-full.json
                  ${grade_examples}/invalid-status.json)
grade_schema_test(usage 2 "usage: validate_results.py FILE")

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
