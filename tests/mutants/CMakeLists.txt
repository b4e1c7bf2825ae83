# The negative controls of docs/numerics.md as tests. A mutant is the geometry library
# built with one deliberate break planted in one of its headers (a copy with one
# string replaced, found before the original on the include path), linked to the
# geometry tests; the tests it names must fail. A mutant whose pattern is no longer in
# the source does not compile (#error naming it), so a refactor cannot silently turn a
# control into a test that passes.
set(geometry_dir ${PROJECT_SOURCE_DIR}/src/geometry)
set(geometry_sources torus.cpp torus_mesh.cpp mesh_accel.cpp torus_packet.cpp
  torus_packet_sse2.cpp)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND geometry_sources torus_packet_avx2.cpp torus_packet_avx512.cpp)
  set_source_files_properties(${geometry_dir}/torus_packet_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(${geometry_dir}/torus_packet_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
endif()
list(TRANSFORM geometry_sources PREPEND ${geometry_dir}/)

# The geometry tests, compiled once for every mutant.
add_library(mutant_geometry_tests OBJECT EXCLUDE_FROM_ALL
  ${PROJECT_SOURCE_DIR}/tests/unit/geometry/torus_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/geometry/torus_packet_test.cpp)
target_link_libraries(mutant_geometry_tests PRIVATE adsx_geometry GTest::gtest)
target_include_directories(mutant_geometry_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)

# adsx_mutant(NAME n HEADER geometry/x.h FROM "..." TO "..." FAILS gtest-filter)
function(adsx_mutant)
  cmake_parse_arguments(ARG "" "NAME;HEADER;FROM;TO;FAILS" "" ${ARGN})
  set(root ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME})
  file(READ ${PROJECT_SOURCE_DIR}/src/${ARG_HEADER} text)
  string(FIND "${text}" "${ARG_FROM}" at)
  if(at EQUAL -1)
    set(text "#error \"mutant ${ARG_NAME}: '${ARG_FROM}' is no longer in src/${ARG_HEADER}; update tests/mutants/CMakeLists.txt\"\n")
  else()
    string(REPLACE "${ARG_FROM}" "${ARG_TO}" text "${text}")
  endif()
  file(CONFIGURE OUTPUT ${root}/${ARG_HEADER} CONTENT "${text}" @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${ARG_HEADER})

  add_library(mutant_${ARG_NAME}_geometry STATIC EXCLUDE_FROM_ALL ${geometry_sources})
  target_include_directories(mutant_${ARG_NAME}_geometry BEFORE PUBLIC ${root})
  target_include_directories(mutant_${ARG_NAME}_geometry PUBLIC
    $<TARGET_PROPERTY:adsx_geometry,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(mutant_${ARG_NAME}_geometry PUBLIC adsx_core)
  # A break may leave a helper unused.
  target_compile_options(mutant_${ARG_NAME}_geometry PRIVATE -Wno-unused-function
                         -Wno-unused-variable -Wno-unused-but-set-variable)
  add_executable(mutant_${ARG_NAME} EXCLUDE_FROM_ALL
    $<TARGET_OBJECTS:mutant_geometry_tests>)
  target_link_libraries(mutant_${ARG_NAME} PRIVATE mutant_${ARG_NAME}_geometry GTest::gtest
    GTest::gtest_main adsx_config)
  add_test(NAME mutants.${ARG_NAME}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=mutant_${ARG_NAME}
                   -DBINARY=$<TARGET_FILE:mutant_${ARG_NAME}> -DFAILS=${ARG_FAILS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_mutant.cmake)
  set_tests_properties(mutants.${ARG_NAME} PROPERTIES LABELS "mutants" RESOURCE_LOCK build_tree
                       TIMEOUT 900)
endfunction()

# The packet's own code: the bit-for-bit comparison with the scalar query must catch a
# change at the level of one rounding.
adsx_mutant(NAME packet_t_rounding HEADER geometry/torus_packet_impl.h
  FROM "v.t = fr.t_c + v.s * fr.t_per_s;" TO "v.t = fr.t_c + v.s / (1.0 / fr.t_per_s);"
  FAILS "TorusPacket.EveryVariantAnswersBitForBitAsTheScalarQuery")
adsx_mutant(NAME packet_first_root_unchecked HEADER geometry/torus_packet_impl.h
  FROM "if (any(certified)) certified &= first_root_certified(fr, v.s);" TO ""
  FAILS "TorusPacket.EveryVariantAnswersBitForBitAsTheScalarQuery")
adsx_mutant(NAME packet_undecided_as_miss HEADER geometry/torus_packet_impl.h
  FROM "if (any(undecided)) undecided &= ~certified_miss(v.fr);" TO "undecided = vmask{};"
  FAILS "TorusPacket.EveryVariantAnswersBitForBitAsTheScalarQuery")

# The frame and the certificates shared by the scalar solver and the packets
# (geometry/torus_detail.h): the comparison with the scalar query cannot see these, the
# solver's own tests must.
adsx_mutant(NAME frame_hole_too_wide HEADER geometry/torus_detail.h
  FROM "k.hole2 = (k.R - k.r) * (k.R - k.r) - bound_pad;"
  TO "k.hole2 = (k.R - k.r) * (k.R - k.r) + 0.05;"
  FAILS "Torus.*")
adsx_mutant(NAME miss_margin_negative HEADER geometry/torus_detail.h
  FROM "constexpr double miss_margin = 1e-12;" TO "constexpr double miss_margin = -1e-3;"
  FAILS "Torus.MissCertificateNeverHidesARoot")
adsx_mutant(NAME hit_samples_past_the_end HEADER geometry/torus_detail.h
  FROM "const T s = k + 1 == hit_samples ? b : a + double(k) * step;"
  TO "const T s = k + 1 == hit_samples ? b + 1e-3 : a + double(k) * step;"
  FAILS "Torus.HitCertificateNeverInventsARoot")

# The control of the controls: a "mutant" that changes nothing must not pass.
adsx_mutant(NAME unchanged HEADER geometry/torus_packet_impl.h
  FROM "fr.p = 2.0 * (m - k.R2 - k.r2)" TO "fr.p = 2.0 * (m - k.R2 - k.r2)"
  FAILS "TorusPacket.EveryVariantAnswersBitForBitAsTheScalarQuery")
set_tests_properties(mutants.unchanged PROPERTIES WILL_FAIL TRUE)
