adsx_add_unit_test(adsx_render_tests SOURCES render_test.cpp conventions_test.cpp ray_lanes_test.cpp depth_hint_test.cpp float_lane_test.cpp LIBS adsx_render adsx_scene LABEL render)
