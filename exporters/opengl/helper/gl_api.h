#pragma once
// The GL entry points the helper uses, loaded through eglGetProcAddress (EGL 1.5 with
// EGL_KHR_client_get_all_proc_addresses returns core and legacy functions alike), so
// the helper links libEGL only and a missing libOpenGL/libGL cannot stop it loading.
// Functions after GL 1.1 come with their glext.h types; the GL 1.0/1.1 ones, which
// glext.h does not type, with the signatures of the GL 2.1 specification.

#include <GL/gl.h>
#include <GL/glext.h>

#include <string>

namespace adsx_gl {

// A pointer to a function of signature F (GL 1.x functions have no glext.h type).
template <class F>
using Fn = F*;

// X(name, type): every function, as a member `name` of type `type`.
#define ADSX_GL_FUNCTIONS(X)                                              \
  X(GetString, Fn<const GLubyte*(GLenum)>)                                       \
  X(GetError, Fn<GLenum()>)                                         \
  X(GetIntegerv, Fn<void(GLenum, GLint*)>)                                   \
  X(Viewport, Fn<void(GLint, GLint, GLsizei, GLsizei)>)                                         \
  X(Enable, Fn<void(GLenum)>)                                             \
  X(Disable, Fn<void(GLenum)>)                                           \
  X(DepthFunc, Fn<void(GLenum)>)                                       \
  X(ColorMask, Fn<void(GLboolean, GLboolean, GLboolean, GLboolean)>)   \
  X(ClipControl, PFNGLCLIPCONTROLPROC)                                   \
  X(ClampColor, PFNGLCLAMPCOLORPROC)                                     \
  X(GenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                           \
  X(BindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                           \
  X(DeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)                     \
  X(GenRenderbuffers, PFNGLGENRENDERBUFFERSPROC)                         \
  X(BindRenderbuffer, PFNGLBINDRENDERBUFFERPROC)                         \
  X(DeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)                   \
  X(RenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC)                   \
  X(FramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC)           \
  X(CheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)             \
  X(DrawBuffers, PFNGLDRAWBUFFERSPROC)                                   \
  X(ReadBuffer, Fn<void(GLenum)>)                                     \
  X(ReadPixels, Fn<void(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*)>)                                     \
  X(PixelStorei, Fn<void(GLenum, GLint)>)                                   \
  X(ClearBufferfv, PFNGLCLEARBUFFERFVPROC)                               \
  X(CreateShader, PFNGLCREATESHADERPROC)                                 \
  X(ShaderSource, PFNGLSHADERSOURCEPROC)                                 \
  X(CompileShader, PFNGLCOMPILESHADERPROC)                               \
  X(GetShaderiv, PFNGLGETSHADERIVPROC)                                   \
  X(GetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)                         \
  X(DeleteShader, PFNGLDELETESHADERPROC)                                 \
  X(CreateProgram, PFNGLCREATEPROGRAMPROC)                               \
  X(AttachShader, PFNGLATTACHSHADERPROC)                                 \
  X(BindAttribLocation, PFNGLBINDATTRIBLOCATIONPROC)                     \
  X(BindFragDataLocation, PFNGLBINDFRAGDATALOCATIONPROC)                 \
  X(LinkProgram, PFNGLLINKPROGRAMPROC)                                   \
  X(GetProgramiv, PFNGLGETPROGRAMIVPROC)                                 \
  X(GetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)                       \
  X(DeleteProgram, PFNGLDELETEPROGRAMPROC)                               \
  X(UseProgram, PFNGLUSEPROGRAMPROC)                                     \
  X(GetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)                     \
  X(Uniform1i, PFNGLUNIFORM1IPROC)                                       \
  X(Uniform1f, PFNGLUNIFORM1FPROC)                                       \
  X(Uniform3fv, PFNGLUNIFORM3FVPROC)                                     \
  X(Uniform4fv, PFNGLUNIFORM4FVPROC)                                     \
  X(UniformMatrix4fv, PFNGLUNIFORMMATRIX4FVPROC)                         \
  X(GenVertexArrays, PFNGLGENVERTEXARRAYSPROC)                           \
  X(BindVertexArray, PFNGLBINDVERTEXARRAYPROC)                           \
  X(DeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC)                     \
  X(GenBuffers, PFNGLGENBUFFERSPROC)                                     \
  X(BindBuffer, PFNGLBINDBUFFERPROC)                                     \
  X(BufferData, PFNGLBUFFERDATAPROC)                                     \
  X(DeleteBuffers, PFNGLDELETEBUFFERSPROC)                               \
  X(VertexAttribPointer, PFNGLVERTEXATTRIBPOINTERPROC)                   \
  X(EnableVertexAttribArray, PFNGLENABLEVERTEXATTRIBARRAYPROC)           \
  X(DrawArrays, Fn<void(GLenum, GLint, GLsizei)>)                                     \
  X(Finish, Fn<void()>)                                             \
  X(MatrixMode, Fn<void(GLenum)>)                                 \
  X(LoadMatrixf, Fn<void(const GLfloat*)>)                        \
  X(Lightfv, Fn<void(GLenum, GLenum, const GLfloat*)>)            \
  X(Lightf, Fn<void(GLenum, GLenum, GLfloat)>)                    \
  X(LightModelfv, Fn<void(GLenum, const GLfloat*)>)               \
  X(LightModeli, Fn<void(GLenum, GLint)>)                         \
  X(Materialfv, Fn<void(GLenum, GLenum, const GLfloat*)>)         \
  X(Materialf, Fn<void(GLenum, GLenum, GLfloat)>)                 \
  X(ShadeModel, Fn<void(GLenum)>)                                 \
  X(EnableClientState, Fn<void(GLenum)>)                          \
  X(DisableClientState, Fn<void(GLenum)>)                         \
  X(VertexPointer, Fn<void(GLint, GLenum, GLsizei, const void*)>) \
  X(NormalPointer, Fn<void(GLenum, GLsizei, const void*)>)

struct Api {
#define ADSX_GL_MEMBER(name, type) type name = nullptr;
  ADSX_GL_FUNCTIONS(ADSX_GL_MEMBER)
#undef ADSX_GL_MEMBER
};

// The functions, loaded once a context is current; load() returns the name of the first
// one missing, "" when all are there.
extern Api gl;
std::string load_gl_api();

}  // namespace adsx_gl
