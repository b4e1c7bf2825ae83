# The WebGL backend (backend.h): a self-contained page drawn by headless Chromium (WebGL 2
# on SwiftShader). The page's script lives in page.js and is compiled into the library.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/page.js ADSX_WEBGL_PAGE_JS)
configure_file(page_script.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/page_script.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS page.js)
add_library(adsx_webgl STATIC backend.cpp devtools.cpp page.cpp runner.cpp shaders.cpp textbook.cpp ${CMAKE_CURRENT_BINARY_DIR}/page_script.cpp)
adsx_module_headers(adsx_webgl exporters/webgl)
target_link_libraries(adsx_webgl PUBLIC adsx_exporters_common adsx_image adsx_opengl adsx_command adsx_scene
                      PRIVATE adsx_json nlohmann_json::nlohmann_json)
set_property(GLOBAL APPEND PROPERTY ADSX_BACKEND_LIBRARIES adsx_webgl)
