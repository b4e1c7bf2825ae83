// libFuzzer target: arbitrary bytes as a scene file. parse_scene promises that every
// failure is a SceneError (scene/load.h); any other exception, a crash or a sanitizer
// report is a finding.

#include "scene/load.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    adsx::parse_scene(text, "fuzz.json");
  } catch (const adsx::SceneError&) {
    // The documented outcome for bad input.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_scene_loader: not a SceneError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz_scene_loader: unknown exception\n");
    std::abort();
  }
  return 0;
}
