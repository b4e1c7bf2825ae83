#pragma once
// A headless OpenGL context: EGL's surfaceless platform (Mesa), no configuration and no
// surface; rendering goes to framebuffer objects. Throws SetupError with one line naming
// the EGL call and its error when the platform, display or context is refused.

#include <stdexcept>
#include <string>

namespace adsx_gl {

// The GL environment cannot give what is asked (no EGL platform, no display, the
// context refused): the backend reports "renderer missing" with this message.
struct SetupError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Profile { core, compatibility };

class Context {
 public:
  // OpenGL major.minor of the profile, current on this thread.
  Context(Profile profile, int major, int minor);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace adsx_gl
