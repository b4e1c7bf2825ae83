add_library(adsx_render STATIC renderer.cpp prepare.cpp sample_path.cpp lane_path.cpp film.cpp
  lane_variants.cpp lanes_baseline.cpp)
adsx_module_headers(adsx_render render)
target_link_libraries(adsx_render PUBLIC adsx_core adsx_geometry adsx_shading adsx_scene adsx_image
                      PRIVATE Threads::Threads)
# The render lanes once per instruction set of core/isa.h, each file with its own flags
# and its set's native width (core/simd.h); lane_variants.cpp picks one at run time. No
# -mfma: the lanes round as the scalar code. -fno-math-errno lets a lane-wise std::sqrt
# vectorise; it changes no value, only drops errno.
set(lane_flags "-fno-math-errno")
set_source_files_properties(lanes_baseline.cpp PROPERTIES COMPILE_OPTIONS "${lane_flags}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(adsx_render PRIVATE lanes_avx2.cpp lanes_avx512.cpp)
  set_source_files_properties(lanes_avx2.cpp PROPERTIES COMPILE_OPTIONS "${lane_flags};-mavx2")
  set_source_files_properties(lanes_avx512.cpp PROPERTIES COMPILE_OPTIONS "${lane_flags};-mavx512f")
endif()
