# The module arrows of docs/architecture.md, enforced by the include paths
# (adsx_module_headers): a source of module M compiles only with the headers of the
# modules M links. Each probe is one #include compiled as a source of M: the forbidden
# ones must fail naming the header, the allowed ones (the controls) must compile, so a
# forbidden probe cannot pass for an unrelated reason.
set(forbidden
  "adsx_core|geometry/torus.h"
  "adsx_geometry|compare/compare.h"
  "adsx_shading|render/renderer.h"
  "adsx_scene|image/image.h"
  "adsx_compare|render/renderer.h"
  "adsx_povray|suite/suite.h"
  "adsx_diagnosis|suite/suite.h"
  "adsx_render|diagnosis/variant.h"
  "adsx_compare|diagnosis/diagnose.h"
  "adsx_suite|grade/grade.h")
set(allowed
  "adsx_geometry|core/vec.h"
  "adsx_compare|image/image.h"
  "adsx_render|scene/scene.h"
  "adsx_povray|exporters/common/backend.h"
  "adsx_diagnosis|render/renderer.h"
  "adsx_suite|diagnosis/diagnose.h"
  "adsx_grade|suite/suite.h")

function(arrow_probe kind entry)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 module)
  list(GET parts 1 header)
  string(MAKE_C_IDENTIFIER "${module}_${header}" id)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${kind}_${id}.cpp)
  file(WRITE ${source} "// ${module} including ${header}: ${kind}.\n#include \"${header}\"\n")
  add_library(arrow_${kind}_${id} OBJECT EXCLUDE_FROM_ALL ${source})
  target_link_libraries(arrow_${kind}_${id} PRIVATE ${module})
  add_test(NAME arrows.${kind}.${id}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=arrow_${kind}_${id}
                   -DKIND=${kind} -DHEADER=${header} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_probe.cmake)
  # One build at a time in the build tree.
  set_tests_properties(arrows.${kind}.${id} PROPERTIES LABELS "unit.arrows" RESOURCE_LOCK build_tree)
endfunction()

foreach(entry IN LISTS forbidden)
  arrow_probe(forbidden "${entry}")
endforeach()
foreach(entry IN LISTS allowed)
  arrow_probe(allowed "${entry}")
endforeach()
