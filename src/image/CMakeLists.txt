# Canonical images through OpenEXR, previews through libpng, linked directly.
add_library(adsx_image STATIC image_io.cpp components.cpp oiio_plugin_loader.cpp)
adsx_module_headers(adsx_image image)
target_link_libraries(adsx_image PUBLIC adsx_core
                      PRIVATE OpenEXR::OpenEXR PNG::PNG ${CMAKE_DL_LIBS})
# OpenImageIO as a plugin, loaded on first use (oiio_plugin.h), next to the adsx binary
# (installed: PREFIX/lib/adsx).
add_library(adsx_oiio MODULE oiio_plugin.cpp)
target_include_directories(adsx_oiio PRIVATE ${CMAKE_BINARY_DIR}/include/adsx_image)
target_link_libraries(adsx_oiio PRIVATE adsx_config OpenImageIO::OpenImageIO)
set_target_properties(adsx_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden)
# Whatever links adsx_image may load the plugin: build it first.
add_dependencies(adsx_image adsx_oiio)
# The ASan build only: OpenImageIO and its ~100 dependencies load at start-up, as a
# dependency of every binary, instead of with the plugin. Loaded by dlopen, their
# thread-local storage made glibc resize the main thread's DTV (_dl_resize_dtv), and
# LeakSanitizer (GCC 12) then read a stale dynamic-TLS entry at exit: "Tracer caught
# signal 11", a fatal error of the sanitizer after the tests had passed, every time in
# GoldenStore.CheckReportsMissingThenStaleAfterSceneChange. Loaded at start-up their TLS
# is static and the DTV is sized for them. The plugin itself is still what is used.
if(ADSX_SANITIZE)
  target_link_libraries(adsx_image PUBLIC OpenImageIO::OpenImageIO)
  target_link_options(adsx_image INTERFACE "LINKER:--no-as-needed")
endif()
