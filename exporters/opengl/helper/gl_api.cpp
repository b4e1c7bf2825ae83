#include "gl_api.h"

#include <EGL/egl.h>

namespace adsx_gl {

Api gl;

std::string load_gl_api() {
#define ADSX_GL_LOAD(name, type)                                                   \
  gl.name = reinterpret_cast<type>(eglGetProcAddress("gl" #name));                 \
  if (!gl.name) return "gl" #name;
  ADSX_GL_FUNCTIONS(ADSX_GL_LOAD)
#undef ADSX_GL_LOAD
  return "";
}

}  // namespace adsx_gl
