add_library(adsx_render STATIC camera.cpp renderer.cpp ray_lanes.cpp shade_lanes.cpp)
target_link_libraries(adsx_render PUBLIC adsx_core adsx_geometry adsx_shading adsx_scene adsx_image
                      PRIVATE Threads::Threads)
# -fno-math-errno lets the lanes' std::sqrt vectorise; it changes no value, only drops
# errno. -Wno-psabi: the file's vector helpers are internal and inlined, so the note
# that 64-byte vectors pass differently without AVX-512 does not apply.
set_source_files_properties(ray_lanes.cpp shade_lanes.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-Wno-psabi")
