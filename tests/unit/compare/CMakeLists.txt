adsx_add_unit_test(adsx_compare_tests
  SOURCES classes_test.cpp half_ulp_test.cpp input_files_test.cpp metrics_test.cpp
          negative_controls_test.cpp report_test.cpp verdict_test.cpp domain_test.cpp
          attribution_test.cpp grid_test.cpp
  LIBS adsx_compare adsx_image nlohmann_json::nlohmann_json
  LABEL compare)
