# CLI tests through CTest: exit codes and one-line messages (README.md, "Exit codes").
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(adsx $<TARGET_FILE:adsx>)
set(src ${PROJECT_SOURCE_DIR})

function(adsx_cli_test name code pattern)
  add_test(NAME cli.${name} COMMAND ${expect} ${code} "${pattern}" -- ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS "integration;cli" TIMEOUT 120)
endfunction()

# Every broken scene exits 3 and names the JSON pointer listed in expected.txt.
file(STRINGS ${src}/tests/scenes/broken/expected.txt expectations REGEX "^[^#]")
foreach(line IN LISTS expectations)
  string(REGEX MATCH "^([^ ]+) (.+)$" _ "${line}")
  set(file ${CMAKE_MATCH_1})
  set(pointer ${CMAKE_MATCH_2})
  if(pointer STREQUAL "-")
    set(pointer "${file}")
  else()
    set(pointer "${pointer}:")
  endif()
  string(MAKE_C_IDENTIFIER "${file}_${pointer}" id)
  adsx_cli_test(validate_broken.${id} 3 "${pointer}" ${adsx} validate ${src}/tests/scenes/broken/${file})
endforeach()

file(GLOB golden_scenes ${src}/golden/scenes/*.json)
adsx_cli_test(validate_golden 0 "ok" ${adsx} validate ${golden_scenes})
adsx_cli_test(validate_missing_file 3 "no-such.json" ${adsx} validate /nonexistent/no-such.json)
adsx_cli_test(validate_directory 3 "directory" ${adsx} validate ${src}/golden)
adsx_cli_test(render_missing_output 3 "-o" ${adsx} render ${src}/golden/scenes/blinn-phong.json)
adsx_cli_test(render_unwritable 3 "does not exist" ${adsx} render ${src}/golden/scenes/blinn-phong.json -o /nonexistent/dir/out.exr)
adsx_cli_test(render_output_is_directory 3 "is a directory" ${adsx} render ${src}/golden/scenes/blinn-phong.json -o ${CMAKE_CURRENT_BINARY_DIR})
adsx_cli_test(render_bad_spp 3 "--spp" ${adsx} render ${src}/golden/scenes/blinn-phong.json -o x.exr --spp 5)
adsx_cli_test(render_broken_scene 3 "minor_radius" ${adsx} render ${src}/tests/scenes/broken/negative-minor-radius.json -o x.exr)
adsx_cli_test(render_bad_precision 3 "--precision: expected one of double, float, got 'half'"
              ${adsx} render ${src}/golden/scenes/blinn-phong.json -o x.exr --precision half)
adsx_cli_test(render_bad_compression 3 "--compression: expected one of rle, zip, zip-fast, piz, none, got 'lzw'"
              ${adsx} render ${src}/golden/scenes/blinn-phong.json -o x.exr --compression lzw)
adsx_cli_test(trace_bad_solver 3 "--solver: expected one of robust, closed_form, closed_form_newton, got 'fast'"
              ${adsx} trace --solver fast)
adsx_cli_test(usage_unknown_flag 2 "" ${adsx} render --no-such-flag)
adsx_cli_test(usage_unknown_verb 2 "" ${adsx} frobnicate)
adsx_cli_test(version 0 "OpenImageIO" ${adsx} version)

# Backends by name (docs/exporters.md): an unknown one is named, a term a backend cannot
# express is left out with one line, a scene with no expressible term is exit 3.
set(export_out ${CMAKE_CURRENT_BINARY_DIR}/export-cli)
adsx_cli_test(run_unknown_backend 3 "--backend: unknown backend 'mitsuba' (expected one of reference, povray, blender, opengl, webgl)"
              ${adsx} run --backend mitsuba ${src}/golden/scenes/blinn-phong.json -o ${export_out}/x.exr)
adsx_cli_test(run_unknown_mode 3 "unknown mode 'fast'"
              ${adsx} run --backend opengl:fast ${src}/golden/scenes/blinn-phong.json -o ${export_out}/x.exr)
set(shaders ${src}/examples/shaders)
adsx_cli_test(run_shaders_not_opengl 3 "--backend: povray: runs no user shaders (only the opengl and webgl backends do)"
              ${adsx} run --backend povray --shaders ${shaders}/textbook.vert ${shaders}/phong.frag
              ${src}/golden/scenes/blinn-phong.json -o ${export_out}/x.exr)
adsx_cli_test(run_shaders_fixed_function 3 "the fixed-function mode runs no shaders"
              ${adsx} run --backend opengl:fixed-function --shaders ${shaders}/textbook.vert ${shaders}/phong.frag
              ${src}/golden/scenes/blinn-phong.json -o ${export_out}/x.exr)
adsx_cli_test(run_shaders_missing_file 3 "--shaders: /nonexistent/phong.frag: no such file"
              ${adsx} run --backend opengl --shaders ${shaders}/textbook.vert /nonexistent/phong.frag
              ${src}/golden/scenes/blinn-phong.json -o ${export_out}/x.exr)
adsx_cli_test(export_povray_partial 0 "classic-materials: specular not expressible, left out: materials 'gold' and 'silver'"
              ${adsx} export --to povray ${src}/golden/scenes/classic-materials.json -o ${export_out}/povray)
adsx_cli_test(export_opengl 0 "blinn-phong.frag"
              ${adsx} export --to opengl ${src}/golden/scenes/blinn-phong.json -o ${export_out}/opengl)
adsx_cli_test(export_opengl_fixed_function_partial 0 "gouraud-phong: specular not expressible, left out: fixed-function highlights are Blinn-Phong only"
              ${adsx} export --to opengl:fixed-function ${src}/golden/scenes/gouraud-phong.json -o ${export_out}/ff)
adsx_cli_test(export_blender_nothing_expressible 3 "aa-grid-centre: not expressible for blender"
              ${adsx} export --to blender ${src}/golden/scenes/aa-grid-centre.json -o ${export_out}/blender)

# Conformance suite (docs/suite.md): one test per case x backend of a suite file,
# named PREFIX.<scene>.<backend>: golden/suite.json (the main job's) as suite.*, and
# golden/examples.json (the examples as a user runs them) as examples.*.
# `adsx suite` exits 77 when every selected unit was skipped for a missing renderer;
# with ADSX_REQUIRE_RENDERERS=1 in the environment it exits 1 instead, and the test fails.
# adsx_json_strings(JSON ARRAY KEY OUT_VAR): the string KEY of every element of the
# top-level array ARRAY of the JSON text, in order.
function(adsx_json_strings json array key out_var)
  string(JSON count LENGTH "${json}" ${array})
  math(EXPR last "${count} - 1")
  set(values "")
  foreach(i RANGE ${last})
    string(JSON value GET "${json}" ${array} ${i} ${key})
    list(APPEND values ${value})
  endforeach()
  set(${out_var} "${values}" PARENT_SCOPE)
endfunction()

# adsx_suite_cases(FILE JSON_VAR NAMES_VAR): a suite file's text, and its cases' scene
# names in case order (a re-configure follows every edit of the file).
function(adsx_suite_cases suite_file json_var names_var)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${suite_file})
  file(READ ${suite_file} suite_json)
  adsx_json_strings("${suite_json}" cases scene scenes)
  set(names "")
  foreach(scene ${scenes})
    get_filename_component(scene ${scene} NAME_WE)
    list(APPEND names ${scene})
  endforeach()
  set(${json_var} "${suite_json}" PARENT_SCOPE)
  set(${names_var} "${names}" PARENT_SCOPE)
endfunction()

function(adsx_suite_tests suite_file prefix)
  adsx_suite_cases(${suite_file} suite_json suite_names)
  get_filename_component(suite_dir ${suite_file} DIRECTORY)
  list(LENGTH suite_names suite_case_count)
  math(EXPR suite_last "${suite_case_count} - 1")
  foreach(i RANGE ${suite_last})
    list(GET suite_names ${i} suite_name)
    # Every backend the case names (a registry spec, "name" or "name:mode"): no backend
    # is named here.
    string(JSON backend_count LENGTH "${suite_json}" cases ${i} backends)
    math(EXPR backend_last "${backend_count} - 1")
    foreach(k RANGE ${backend_last})
      string(JSON backend MEMBER "${suite_json}" cases ${i} backends ${k})
      string(REGEX REPLACE ":.*" "" backend_name "${backend}")
      set(backend_arg ${backend})
      if(backend MATCHES "\\.json$")  # a backend file, relative to the suite file
        set(backend_arg ${suite_dir}/${backend})
        string(REGEX REPLACE "^(\\.\\./)+" "" backend "${backend}")
        string(REGEX REPLACE "\\.json$" "" backend "${backend}")
        string(REPLACE "/" "-" backend "${backend}")
        set(backend_name command)
      endif()
      add_test(NAME ${prefix}.${suite_name}.${backend}
               COMMAND ${adsx} suite --suite ${suite_file} --filter ${suite_name} --backends ${backend_arg}
                       --out ${CMAKE_CURRENT_BINARY_DIR}/${prefix}/${suite_name}.${backend})
      # Blender's start-up is ~1.3 s and POV-Ray's term renders a few seconds: 300 s is
      # a hung renderer, not a slow one.
      set_tests_properties(${prefix}.${suite_name}.${backend} PROPERTIES
                           LABELS "suite;${backend_name}" TIMEOUT 300 SKIP_RETURN_CODE 77)
    endforeach()
  endforeach()
endfunction()
adsx_suite_tests(${src}/golden/suite.json suite)
adsx_suite_tests(${src}/golden/examples.json examples)

# `adsx suite` input errors exit 3 and name what is wrong (docs/suite.md, "Exit codes").
set(suite_out ${CMAKE_CURRENT_BINARY_DIR}/suite-cli)
adsx_cli_test(suite_bad_shard 3 "--shard" ${adsx} suite --suite builtin --shard 3/2 --out ${suite_out})
adsx_cli_test(suite_bad_backend 3 "unknown backend" ${adsx} suite --suite builtin --backends reference,mitsuba --out ${suite_out})
adsx_cli_test(suite_no_match 3 "no case" ${adsx} suite --suite ${src}/golden/suite.json --filter no-such-scene --out ${suite_out})
adsx_cli_test(suite_builtin_named 0 "suite: ${src}/golden/suite.json (builtin)"
              ${adsx} suite --suite builtin --backends reference --filter blinn-phong --out ${suite_out})
adsx_cli_test(init_into_file 3 "exists and is not a folder" ${adsx} init ${src}/README.md)
adsx_cli_test(version_flag 0 "adsx ${PROJECT_VERSION}" ${adsx} --version)
adsx_cli_test(completion_unknown_shell 2 "" ${adsx} completion fish)
adsx_cli_test(suite_missing_file 3 "cannot read" ${adsx} suite --suite /nonexistent/suite.json --out ${suite_out})
adsx_cli_test(suite_missing_reason 3 "/tolerance_sets/loose/default/fail/reason: missing reason"
              ${adsx} suite --suite ${src}/tests/unit/suite/data/missing-reason.json --out ${suite_out})

# N shards merged equal one run (docs/ci.md): the reference backend, three shards.
add_test(NAME cli.suite_shards_merged COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shard_merge.sh ${adsx} 3)
set_tests_properties(cli.suite_shards_merged PROPERTIES LABELS "integration;cli;suite" TIMEOUT 300)

# adsx trace (docs/numerics.md, "adsx trace"): analytic answers on the R = 1, r = 0.25
# torus. The ring-plane ray from (5,0,0) along -x crosses the tube at x = 1.25, 0.75,
# -0.75, -1.25, i.e. t = 3.75, 4.25, 5.75, 6.25, with outward normal +x at the first.
set(trace_rays ${CMAKE_CURRENT_SOURCE_DIR}/trace)
adsx_cli_test(trace_ring_plane 0 "hit 3.75 1 0 0" ${adsx} trace ${trace_rays}/ring-plane.txt)
adsx_cli_test(trace_miss 0 "miss" ${adsx} trace ${trace_rays}/miss.txt)
adsx_cli_test(trace_all_four_roots 0 "roots 4 3.75 4.25 5.75 6.25" ${adsx} trace --all ${trace_rays}/ring-plane.txt)
adsx_cli_test(trace_all_closed_form 0 "roots 4 3.75 4.25 5.75 6.25" ${adsx} trace --all --solver closed_form ${trace_rays}/ring-plane.txt)
adsx_cli_test(trace_malformed_line 3 "malformed.txt:3: expected 8 or 9 numbers" ${adsx} trace ${trace_rays}/malformed.txt)
adsx_cli_test(trace_missing_file 3 "no-such-rays.txt" ${adsx} trace /nonexistent/no-such-rays.txt)
adsx_cli_test(trace_povray_all_refused 3 "--all" ${adsx} trace --all --backend povray ${trace_rays}/ring-plane.txt)
# Both backends on the same 20 rays; 77 (skipped) without povray.
add_test(NAME cli.trace_povray_agrees
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/trace_povray.sh ${adsx} ${trace_rays}/rays20.txt)
add_test(NAME cli.trace_povray_sturm_agrees
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/trace_povray.sh ${adsx} ${trace_rays}/rays20.txt --povray-sturm)
set_tests_properties(cli.trace_povray_agrees cli.trace_povray_sturm_agrees PROPERTIES
                     LABELS "integration;cli;povray" TIMEOUT 120 SKIP_RETURN_CODE 77)

# adsx golden check needs no external renderer (docs/golden.md): PATH names nothing.
add_test(NAME cli.golden_check_without_renderers
         COMMAND env PATH=/nonexistent $<TARGET_FILE:adsx> golden check --suite builtin)
set_tests_properties(cli.golden_check_without_renderers PROPERTIES LABELS "integration;cli;golden" TIMEOUT 300)
add_test(NAME cli.golden_check_examples_without_renderers
         COMMAND env PATH=/nonexistent $<TARGET_FILE:adsx> golden check --suite ${src}/golden/examples.json)
set_tests_properties(cli.golden_check_examples_without_renderers PROPERTIES LABELS "integration;cli;golden"
                     PASS_REGULAR_EXPRESSION "golden check: pass \\(21 goldens" TIMEOUT 300)
# golden check --rerender: the same bits, other bits within the tolerance, a wrong golden.
add_test(NAME cli.golden_rerender
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden_rerender.sh $<TARGET_FILE:adsx> ${src})
set_tests_properties(cli.golden_rerender PROPERTIES LABELS "integration;cli;golden;opengl" TIMEOUT 300
                     SKIP_RETURN_CODE 77)
# The suite's HTML report in headless chromium: not blank, matrix and images present.
add_test(NAME cli.report_screenshot
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_screenshot.sh $<TARGET_FILE:adsx>)
set_tests_properties(cli.report_screenshot PROPERTIES LABELS "integration;cli;report" TIMEOUT 300
                     SKIP_RETURN_CODE 77)
# tools/screenshot.sh refuses in one line (its shots: cli.report_screenshot above).
set(screenshot ${src}/tools/screenshot.sh)
adsx_cli_test(screenshot_usage 2 "usage: screenshot.sh PAGE.html OUT.png" ${screenshot} page.html)
adsx_cli_test(screenshot_size 2 "size \"800\": expected WIDTHxHEIGHT" ${screenshot}
              ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt ${CMAKE_CURRENT_BINARY_DIR}/never.png 800)
adsx_cli_test(screenshot_no_page 2 "no-such.html: no such file" ${screenshot} /nonexistent/no-such.html
              ${CMAKE_CURRENT_BINARY_DIR}/never.png)
adsx_cli_test(screenshot_no_chromium 1 "chromium not found" env PATH=/nonexistent /bin/sh ${screenshot}
              ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt ${CMAKE_CURRENT_BINARY_DIR}/never.png)
# docs/own-renderer.md's steps as a user types them: the example tracer and shaders pass,
# planted mistakes fail on the right term. The shader half needs OpenGL (77 without it).
add_test(NAME cli.own_renderer_steps
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/own_renderer.sh ${adsx} ${src} $<TARGET_FILE:adsx-tracer>)
set_tests_properties(cli.own_renderer_steps PROPERTIES LABELS "integration;cli;examples" TIMEOUT 300
                     SKIP_RETURN_CODE 77)

# adsx bench accuracy on a scene no golden scene resembles (docs/accuracy.md): every
# knob and every installed peer has rows with a time, an error and a front.
add_test(NAME cli.accuracy_unseen_scene COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_unseen_scene.sh ${adsx})
set_tests_properties(cli.accuracy_unseen_scene PROPERTIES LABELS "integration;cli;accuracy" TIMEOUT 600)

# Suite files follow the current folder; golden commands write only in theirs.
add_test(NAME cli.suite_folders COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite_folders.sh ${adsx} ${src})
set_tests_properties(cli.suite_folders PROPERTIES LABELS "integration;cli;golden" TIMEOUT 300)
# adsx init --conventions: a project whose scenes adopt a course's conventions passes its
# own suite (the book's shader step skips, 77, without OpenGL).
add_test(NAME cli.init_conventions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/init_conventions.sh ${adsx} ${src})
set_tests_properties(cli.init_conventions PROPERTIES LABELS "integration;cli;conventions" TIMEOUT 300
                     SKIP_RETURN_CODE 77)
# cmake --install and the Debian package work without the build tree (docs/install.md).
add_test(NAME package.install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_BINARY_DIR})
set_tests_properties(package.install PROPERTIES LABELS "integration;package" TIMEOUT 600 RESOURCE_LOCK build_tree)

# The diagnosis (docs/mistakes.md): bad input, and a mistake rendered then named.
adsx_cli_test(render_unknown_mistake 3 "unknown mistake 'no-such'" ${adsx} render ${src}/golden/scenes/blinn-phong.json
              -o x.exr --mistake no-such)
adsx_cli_test(render_mistake_not_applicable 3 "no object of the scene is a mesh" ${adsx} render
              ${src}/golden/scenes/blinn-phong.json -o x.exr --mistake no-renormalise)
adsx_cli_test(render_mistake_conflict 3 "change the same thing" ${adsx} render ${src}/golden/scenes/phong-positional.json
              -o x.exr --mistake gamma-twice --mistake gamma-never)
adsx_cli_test(diagnose_needs_scene 2 "--scene-file" ${adsx} diagnose a.exr b.exr)
adsx_cli_test(mistakes_lists_catalogue 0 "no-renormalise" ${adsx} mistakes)
add_test(NAME cli.diagnose_names_mistakes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/diagnose.sh ${adsx} ${src})
set_tests_properties(cli.diagnose_names_mistakes PROPERTIES LABELS "integration;cli;diagnosis" TIMEOUT 300)

# The planted mistakes of examples/planted.json (docs/own-renderer.md, "Planted
# mistakes"; docs/mistakes.md): golden/planted.json (tools/planted_suite.py) runs every
# planted tracer and shader on its exposing scenes, and each unit meets its expectation
# only when it fails and the diagnosis names exactly its mistakes: one test per scene.
# And one test per correct example: it passes on every scene its planted copies fail
# (planted.py). Shader units are skipped without OpenGL unless ADSX_REQUIRE_RENDERERS=1.
set(planted_manifest ${src}/examples/planted.json)
set(planted_suite ${src}/golden/planted.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${planted_manifest})
adsx_suite_cases(${planted_suite} planted_suite_json planted_scenes)
foreach(planted_scene ${planted_scenes})
  add_test(NAME planted.diagnosed.${planted_scene}
           COMMAND ${adsx} suite --suite ${planted_suite} --filter ${planted_scene}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/planted/${planted_scene})
  set_tests_properties(planted.diagnosed.${planted_scene} PROPERTIES LABELS "planted;examples;diagnosis"
                       TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  file(READ ${planted_manifest} planted_json)
  adsx_json_strings("${planted_json}" entries correct planted_correct)
  # The other half: each correct example passes on every scene its planted copies fail.
  list(REMOVE_DUPLICATES planted_correct)
  foreach(planted_example IN LISTS planted_correct)
    string(REGEX REPLACE "^examples/" "" planted_name "${planted_example}")
    string(REGEX REPLACE "\\.json$" "" planted_name "${planted_name}")
    string(REPLACE "/" "." planted_name "${planted_name}")
    set(planted_labels "planted;examples")
    if(planted_example MATCHES "^examples/shaders/")
      list(APPEND planted_labels opengl)
    endif()
    add_test(NAME planted.correct.${planted_name}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/planted.py $<TARGET_FILE:adsx> ${src}
                     $<TARGET_FILE:adsx-tracer> --correct ${planted_example})
    set_tests_properties(planted.correct.${planted_name} PROPERTIES LABELS "${planted_labels}" TIMEOUT 600
                         SKIP_RETURN_CODE 77)
  endforeach()
endif()
# The webgl backend draws a scene's conventions as the reference does (one-sided, inside the tube).
add_test(NAME cli.webgl_conventions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/webgl_conventions.sh ${adsx} ${src})
set_tests_properties(cli.webgl_conventions PROPERTIES LABELS "integration;cli;webgl" TIMEOUT 120 SKIP_RETURN_CODE 77)
