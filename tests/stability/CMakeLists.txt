# Numerical-stability corpus: the solver against a __float128 oracle on families of
# hard rays (docs/numerics.md). Slow by design (~1e5 rays per family), labelled
# "stability" rather than "unit".
add_executable(adsx_stability_tests torus_stability_test.cpp)
target_link_libraries(adsx_stability_tests PRIVATE adsx_geometry quadmath GTest::gtest GTest::gtest_main adsx_config)
gtest_discover_tests(adsx_stability_tests PROPERTIES LABELS "stability" DISCOVERY_TIMEOUT 60)
