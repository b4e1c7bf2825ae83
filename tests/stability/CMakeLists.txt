# Numerical-stability corpus: the solver against a __float128 oracle on families of
# hard rays (docs/numerics.md). Slow by design (~1e5 rays per family), labelled
# "stability" rather than "unit".
# The oracle is GCC's libquadmath: a compiler without its header (clang, as the sanitizer
# build uses) builds everything else.
include(CheckIncludeFileCXX)
check_include_file_cxx(quadmath.h ADSX_HAVE_QUADMATH)
if(NOT ADSX_HAVE_QUADMATH)
  message(STATUS "adsx: no quadmath.h for ${CMAKE_CXX_COMPILER_ID}: the stability corpus is not built")
  return()
endif()
add_executable(adsx_stability_tests torus_stability_test.cpp)
target_link_libraries(adsx_stability_tests PRIVATE adsx_geometry quadmath GTest::gtest GTest::gtest_main adsx_config)
gtest_discover_tests(adsx_stability_tests PROPERTIES LABELS "stability" DISCOVERY_TIMEOUT 60)
