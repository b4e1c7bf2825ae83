add_library(adsx_geometry STATIC torus.cpp torus_mesh.cpp mesh_accel.cpp)
target_link_libraries(adsx_geometry PUBLIC adsx_core)
