#pragma once
// Reading scene files (docs/scene-format.md). Every problem in a file is collected and
// reported at once, each with the JSON pointer of the value at fault:
//   scenes/x.json: /objects/0/minor_radius: must be > 0, got -1
// Unknown keys are errors. Nothing here ever crashes on bad input: every failure is a
// SceneError (an InputError), including unreadable files and malformed JSON.

#include "core/error.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace adsx {

struct SceneProblem {
  std::string pointer;  // JSON pointer, e.g. "/objects/0/minor_radius"; "" for the file
  std::string message;  // e.g. "must be > 0, got -1"
};

class SceneError : public InputError {
 public:
  SceneError(std::string file, std::vector<SceneProblem> problems);
  const std::string& file() const { return file_; }
  const std::vector<SceneProblem>& problems() const { return problems_; }
  // One line per problem: "<file>: <pointer>: <message>".
  std::vector<std::string> lines() const;

 private:
  std::string file_;
  std::vector<SceneProblem> problems_;
};

// Reads and validates a scene file. Throws SceneError.
Scene load_scene(const std::string& path);

// Same, from text; `file` names the source in messages.
Scene parse_scene(const std::string& text, const std::string& file);

}  // namespace adsx
