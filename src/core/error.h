#pragma once
// Error types shared by all modules. Library code throws; only cli/ turns an exception
// into a message and an exit code (docs/cli.md): InputError → 3, ExternalError → 4,
// anything else → 5.

#include <stdexcept>
#include <string>

namespace adsx {

// Bad input from the user: a scene, an image, a path, a flag value. The message is one
// line and names the file and what is wrong.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An external renderer (povray, blender) could not produce a usable result.
class ExternalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace adsx
