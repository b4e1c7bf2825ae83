#pragma once
// Reading scene files (docs/scene-format.md). Every problem in a file is collected and
// reported at once, each with the JSON pointer of the value at fault:
//   scenes/x.json: /objects/0/minor_radius: must be > 0, got -1
// Unknown keys are errors. Nothing here ever crashes on bad input: every failure is a
// SceneError (an InputError), including unreadable files and malformed JSON.

#include "core/error.h"
#include "json/strict.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace adsx {

// A scene file's problems, each with its pointer (json/strict.h).
using SceneProblem = JsonProblem;
using SceneError = JsonError;

// Reads and validates a scene file. Throws SceneError.
Scene load_scene(const std::string& path);

// Same, from text; `file` names the source in messages.
Scene parse_scene(const std::string& text, const std::string& file);

}  // namespace adsx
