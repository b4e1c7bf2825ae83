#pragma once
// The one list of backends (docs/architecture.md). Everything that
// runs backends — the suite, the golden store, the CLI verbs, the accuracy study, the
// CTest registration (through suite.json) — iterates this list or creates backends by
// name through it, and names no backend itself. Adding a backend is one folder under
// exporters/ and one line in registry.cpp.
// Conventions: a backend spec is "name" or "name:mode" (e.g. "opengl:fixed-function");
// the mode is the backend's (BackendSettings::mode). A spec ending in ".json" is a backend
// file (exporters/command/backend_file.h): a user's renderer, or a built-in backend with
// the file's settings (the opengl backend with the user's shaders); the backend is then
// named by the file's "name". Unknown names, modes and faults throw InputError naming
// what was expected; a bad backend file throws JsonError naming every problem.

#include "exporters/common/backend.h"

#include <memory>
#include <string>
#include <vector>

namespace adsx {

struct BackendEntry {
  const char* name;     // e.g. "povray"
  const char* summary;  // one line, for help texts
  std::unique_ptr<Backend> (*create)(const BackendSettings& settings);
};

// In registry order: reference first, then the external renderers.
const std::vector<BackendEntry>& backend_registry();
std::vector<std::string> backend_names();
// "reference, povray, blender, ..." for help texts and messages.
std::string backend_name_list();

// The backend of `spec` with `settings` (a mode in the spec overrides settings.mode).
// `context` names the flag or file in messages, e.g. "--backends".
std::unique_ptr<Backend> create_backend(const std::string& spec, BackendSettings settings = {},
                                        const std::string& context = "backend");

// Whether spec is a backend file's path (it ends in ".json").
bool is_backend_file_spec(const std::string& spec);

// Whether spec names a registered backend or a backend file (not checked further).
bool is_backend_spec(const std::string& spec);

// Registry order of a spec's name (for sorting); registry size when unknown.
std::size_t backend_order(const std::string& spec);

// "a,b:mode,c" → the specs, each checked by creating it; InputError naming `context`
// for an empty list, an unknown name or a duplicate.
std::vector<std::string> parse_backend_list(const std::string& list, const std::string& context);

}  // namespace adsx
