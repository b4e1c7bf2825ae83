#pragma once
// A backend file: a JSON file that declares an outside renderer, or a pair of GLSL
// shaders for the opengl backend (docs/own-renderer.md). Read by the strict JSON reader
// (json/strict.h): every problem with its pointer, unknown and duplicate keys refused.
//   { "adsx_backend": 1, "name": "my-tracer",
//     "command": ["./build/mytracer", "{scene}", "{out}"],
//     "input": "adsx-json" | "obj",     "output": "exr" | "png" | "tiff" | "pfm" | "hdr",
//     "encoding": "srgb" | "linear",    (png only; default srgb)
//     "terms": "combined" | "canonical", "isolate_terms": true | false,
//     "tessellation": {"rings": 96, "sides": 48}, "timeout_s": 60,
//     "limits": {"memory_mib": 2048, "cpu_s": 600, "file_mib": 1024, "processes": 256,
//                "open_files": 1024},    (each optional; these are the defaults)
//     "sandbox": true | false }          (run it under bubblewrap, docs/security.md)
//   { "adsx_backend": 1, "name": "my-shaders", "backend": "opengl",
//     "shaders": {"vertex": "phong.vert", "fragment": "phong.frag"} }
// Placeholders in the command: {scene} {mesh} {out} {width} {height} {name}. Relative
// paths (argv[0] with a '/', arguments starting with ./ or ../, an argument after the
// program that names an existing file next to the backend file, the shaders) are
// resolved against the backend file's folder. Throws JsonError (exit 3) naming every problem.

#include "exporters/common/process.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace adsx {

// A backend file's limits when it names none (docs/security.md).
ProcessLimits default_command_limits();

struct CommandSpec {
  std::string file;           // the backend file, absolute
  std::string name;           // [A-Za-z0-9._-]+, not a registered backend's name
  std::string backend;        // "" (an outside command), "opengl" or "webgl" (user shaders)
  // An outside command:
  std::vector<std::string> command;  // argv, paths resolved, placeholders kept
  bool obj_input = false;            // "input": "obj": {mesh} is written and the mesh compared
  std::string output = "exr";        // the file type the renderer writes
  bool srgb = true;                  // png: the 8-bit values are sRGB-encoded
  bool canonical_terms = false;      // "terms": "canonical": it writes adsx's term channels
  bool isolate_terms = false;        // run once per term on zeroed copies of the scene
  Tessellation tessellation{96, 48}; // for "obj" input, for analytic tori
  double timeout_seconds = 60.0;
  ProcessLimits limits = default_command_limits();
  bool sandbox = false;              // "sandbox": true: always under bubblewrap
  // User shaders (backend "opengl"):
  std::string vertex_shader, fragment_shader;  // absolute
  // Backend "webgl": the uniform names the shaders use, "desktop" (the opengl backend's)
  // or "webgl-textbook" (ambientProduct, …; docs/own-renderer.md).
  std::string uniforms = "desktop";
  // Backend "webgl" with "page" instead of "shaders": the user's own page (absolute).
  std::string page;
};

// True when `spec` names a backend file rather than a registered backend.
bool is_backend_file(const std::string& spec);

// Reads and checks a backend file; `is_registered` tells whether a name is taken.
CommandSpec read_backend_file(const std::string& path, bool (*is_registered)(const std::string& name));

// The placeholders a command may use.
const std::vector<std::string>& command_placeholders();

}  // namespace adsx
