#pragma once
// A Scene as a scene file (docs/scene-format.md): what adsx hands a user's renderer as
// {scene}, and the scene copies of term isolation. Conventions:
// - Every key is written, defaults included, so a renderer need not know the format's
//   defaults; only keys that belong to a light's type are written.
// - Numbers are the shortest decimals that read back as the same doubles, so
//   parse_scene(write_scene_json(s)) is the same scene (tested on every golden scene:
//   the same render, bit for bit).
// - Materials are written by name under "materials", classic ones with their values.
// - The world_from_object matrices and the effect set are derived again on reading.
// - "conventions" is written only when the scene adopts some, as the list of catalogue
//   ids (a profile's name expanded), so that a renderer need not know the profiles.

#include "scene/scene.h"

#include <string>

namespace adsx {

std::string write_scene_json(const Scene& scene);

}  // namespace adsx
