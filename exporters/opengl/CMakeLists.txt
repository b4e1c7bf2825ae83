# The OpenGL backend (backend.h): the adsx side (job files, runner, read-back) links no GL;
# the helper adsx-gl, the child process that owns every GL call, links libEGL only and is
# built when the EGL and GL headers are there (libegl-dev, libgl-dev).
add_library(adsx_opengl STATIC backend.cpp gl_job.cpp runner.cpp shaders.cpp)
adsx_module_headers(adsx_opengl exporters/opengl)
target_link_libraries(adsx_opengl PUBLIC adsx_exporters_common adsx_geometry adsx_image adsx_shading
                      PRIVATE adsx_json nlohmann_json::nlohmann_json)
set_property(GLOBAL APPEND PROPERTY ADSX_BACKEND_LIBRARIES adsx_opengl)

find_package(OpenGL COMPONENTS EGL)
find_path(ADSX_GL_HEADERS GL/glext.h)
if(OpenGL_EGL_FOUND AND ADSX_GL_HEADERS)
  add_executable(adsx-gl helper/main.cpp helper/egl.cpp helper/gl_api.cpp helper/job.cpp helper/draw.cpp)
  target_link_libraries(adsx-gl PRIVATE OpenGL::EGL nlohmann_json::nlohmann_json adsx_config)
  # Whatever uses the backend may run the helper: build it first.
  add_dependencies(adsx_opengl adsx-gl)
else()
  message(STATUS "adsx: no EGL/GL headers: the opengl backend will report its helper missing "
                 "(install libegl-dev libgl-dev libopengl-dev)")
endif()
