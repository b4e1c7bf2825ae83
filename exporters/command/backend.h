#pragma once
// A user's renderer as a backend (exporters/common/backend.h), declared in a backend
// file (backend_file.h; docs/own-renderer.md). adsx writes the scene (and, for "obj"
// input, the tessellated mesh) into a scratch directory, runs the command there without
// a shell (the timeout kills its process group), reads the image it writes through
// OpenImageIO and turns it into the canonical image:
// - "terms": "combined": R, G, B from its RGB, A from its alpha (no alpha: coverage is
//   not expressible, and compare takes the reference's); the term channels are absent
//   unless "isolate_terms" renders each term of the effect set on a copy of the scene
//   with the other terms zeroed (ambient: the lights' diffuse and specular 0; diffuse:
//   global and light ambient and the lights' specular 0; specular: the ambient and the
//   lights' diffuse 0).
// - "terms": "canonical": the renderer writes adsx's channel names itself (an EXR).
// - An 8-bit PNG keeps its code values (code/255) and records its quantisation
//   ("srgb8", "linear8"), so compare judges it in code values.
// A run whose output has a line starting "adsx: not expressible:" refused the scene
// (docs/own-renderer.md): with "isolate_terms" that run's term (the scene as it is: the
// combined term) is not expressible with the line's reason and the other runs' terms are
// kept; when every run refuses, the outcome is not expressible, whatever the exit status.
// Every failure is a named outcome with one line: renderer missing (the program is not
// there or not executable), timeout, crash (a signal or a non-zero exit without a
// refusal, with the last
// line of its output), no output, bad output (empty, unreadable, wrong size, missing
// channels, not 8-bit for "png").

#include "exporters/command/backend_file.h"
#include "exporters/common/backend.h"

#include <memory>

namespace adsx {

std::unique_ptr<Backend> make_command_backend(const CommandSpec& spec, const BackendSettings& settings);

// The scene copy that renders `term` alone (ambient, diffuse or specular; see above).
Scene isolated_term_scene(const Scene& scene, Component term);

}  // namespace adsx
