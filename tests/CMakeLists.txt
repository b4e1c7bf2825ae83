# Unit tests: one GoogleTest binary per module (tests/unit/<module>/).
foreach(module core geometry shading scene image render compare diagnosis povray blender opengl webgl command backends suite grade accuracy cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}/CMakeLists.txt)
    add_subdirectory(unit/${module})
  endif()
endforeach()
# The module arrows, enforced (tests/arrows/).
add_subdirectory(arrows)
# The negative controls of docs/numerics.md (tests/mutants/).
add_subdirectory(mutants)
foreach(dir integration stability sandbox grade)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(ADSX_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
