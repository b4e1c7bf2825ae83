add_library(adsx_geometry STATIC torus.cpp torus_float.cpp torus_mesh.cpp mesh_accel.cpp
  torus_packet.cpp torus_packet_sse2.cpp)
adsx_module_headers(adsx_geometry geometry)
target_link_libraries(adsx_geometry PUBLIC adsx_core)
# The torus packet in wider instruction sets, each in its own file with its own flags;
# torus_packet.cpp picks one at run time from what the CPU reports. No -mfma: the
# variants must round exactly as the scalar solver does.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(adsx_geometry PRIVATE torus_packet_avx2.cpp torus_packet_avx512.cpp)
  set_source_files_properties(torus_packet_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(torus_packet_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
endif()
