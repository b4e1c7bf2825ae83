# Canonical images through OpenEXR, previews through libpng, linked directly.
add_library(adsx_image STATIC image_io.cpp oiio_plugin_loader.cpp)
target_link_libraries(adsx_image PUBLIC adsx_core
                      PRIVATE OpenEXR::OpenEXR PNG::PNG ${CMAKE_DL_LIBS})
# OpenImageIO as a plugin, loaded on first use (oiio_plugin.h), next to the adsx binary.
add_library(adsx_oiio MODULE oiio_plugin.cpp)
target_include_directories(adsx_oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(adsx_oiio PRIVATE adsx_config OpenImageIO::OpenImageIO)
set_target_properties(adsx_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden)
target_compile_definitions(adsx_image PRIVATE ADSX_OIIO_PLUGIN_PATH="$<TARGET_FILE:adsx_oiio>")
# Whatever links adsx_image may load the plugin: build it first.
add_dependencies(adsx_image adsx_oiio)
