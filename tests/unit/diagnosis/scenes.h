#pragma once
// The scenes the diagnosis tests draw on: adsx's golden scenes, diagnostic ones among
// them, made small (the tests render each many times).

#include "scene/load.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace adsx::testing {

inline std::vector<Scene> small_golden_scenes(int size) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(ADSX_SOURCE_DIR) + "/golden/scenes"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<Scene> scenes;
  for (const auto& f : files) {
    Scene s = load_scene(f.string());
    // Keep the aspect ratio, so that the camera sees what the scene's author framed.
    const double aspect = static_cast<double>(s.image.width) / s.image.height;
    s.image.height = size;
    s.image.width = std::max(8, static_cast<int>(size * aspect + 0.5));
    scenes.push_back(std::move(s));
  }
  return scenes;
}

}  // namespace adsx::testing
