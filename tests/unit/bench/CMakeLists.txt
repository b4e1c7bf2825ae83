adsx_add_unit_test(adsx_bench_tests SOURCES bench_test.cpp
                   LIBS adsx_bench adsx_scene nlohmann_json::nlohmann_json LABEL bench)
