adsx_add_unit_test(adsx_geometry_tests
  SOURCES torus_test.cpp torus_float_test.cpp torus_packet_test.cpp torus_mesh_test.cpp mesh_accel_test.cpp
  LIBS adsx_geometry
  LABEL geometry)
