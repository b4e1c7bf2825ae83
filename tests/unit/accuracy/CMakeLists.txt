adsx_add_unit_test(adsx_accuracy_tests SOURCES accuracy_test.cpp
                   LIBS adsx_accuracy adsx_scene nlohmann_json::nlohmann_json LABEL accuracy)
